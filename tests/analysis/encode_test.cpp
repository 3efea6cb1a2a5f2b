// encode of tracked (pixel) dynamic models: expression FAPs read in the head's frame,
// every value bounded by the FAP's human range.
#include "fapkit/analysis/encode.h"

#include <gtest/gtest.h>

#include <cmath>

#include "fapkit/face/animate.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/human_range.h"
#include "fapkit/vision/synth.h"

namespace fapkit {
namespace {

// The synthetic population's prototypes, at their largest intensity (1.2×), lie inside
// what a face can do: the bound never cuts a performance the demo asks for.
TEST(HumanRange, HoldsTheSixPrototypesAtFullIntensity) {
  ASSERT_EQ(expression_profiles().size(), basic_expressions().size());
  for (const ExpressionProfile& e : expression_profiles())
    for (const auto& [fap, value] : e.faps) {
      const HumanRange r = human_range(fap);
      EXPECT_TRUE(r.contains(1.2 * value)) << e.name << ": FAP " << fap << " " << 1.2 * value;
    }
  for (int fap = 3; fap <= kNumFaps; ++fap) {
    const HumanRange r = human_range(fap);
    EXPECT_LT(r.lo, r.hi) << fap;
    EXPECT_LE(r.lo, 0) << fap;
    EXPECT_GE(r.hi, 0) << fap;
  }
  EXPECT_DOUBLE_EQ(human_range(19).hi, 1100);  // an upper lid closes by one IRISD0
  EXPECT_DOUBLE_EQ(human_range(19).clamp(7364), 1100);
}

// A track made from the model itself: each frame the neutral deformed by `faps`, turned by
// `head` (radians: pitch, yaw, roll — FAPs 48–50), scaled, shifted and seen by an
// orthographic camera, in pixels (y down).
struct Performance {
  std::vector<std::pair<int, double>> faps;
  Eigen::Vector3d head;
};
DynamicModel posed_track(const std::vector<Performance>& frames, bool with_angles) {
  const FaceAnimator animator(builtin_face());
  DynamicModel m;
  m.fps = 25;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    FapFrame frame;
    for (const auto& [fap, v] : frames[f].faps) frame.set(fap, static_cast<float>(v));
    for (int i = 0; i < 3; ++i) frame.set(48 + i, static_cast<float>(frames[f].head(i) * 1e5));
    const Vertices v = animator.shape(frame);
    const double scale = 180 * (1 + 0.1 * static_cast<double>(f)),  // the head comes closer
        x0 = 320 + 7.0 * static_cast<double>(f), y0 = 240 - 3.0 * static_cast<double>(f);
    Points2 p(v.rows(), 2);
    p.col(0) = (x0 + scale * v.col(0).array()).matrix();
    p.col(1) = (y0 - scale * v.col(1).array()).matrix();
    m.frames.push_back(p);
    if (with_angles) m.head.push_back(frames[f].head);
  }
  return m;
}

// Head motion is not expression: a smile seen through yaw, pitch, roll, a shift and a
// zoom comes back as the smile, within a unit, and the head as the track's angles.
TEST(EncodeHeadFrame, HeadMotionDoesNotReadAsExpression) {
  const std::vector<std::pair<int, double>> smile = {{12, 200}, {13, 200}, {3, 120}, {31, 80}};
  const DynamicModel m = posed_track({{{}, {0, 0, 0}},
                                      {smile, {0.15, 0, 0}},
                                      {smile, {0, -0.15, 0}},
                                      {smile, {0, 0, 0.15}},
                                      {smile, {-0.12, 0.15, -0.1}},
                                      {{}, {0.1, 0.2, 0.1}}},
                                     true);
  const FapStream s = encode_dynamic_model(m, builtin_face());
  ASSERT_EQ(s.frames.size(), 6u);
  for (std::size_t f = 1; f < s.frames.size(); ++f) {
    const bool smiling = f < 5;
    for (int fap : observable_faps(builtin_face())) {
      double want = 0;
      for (const auto& [g, v] : smile)
        if (smiling && g == fap) want = v;
      EXPECT_NEAR(s.frames[f].get(fap), want, 1.0) << "frame " << f << " " << fap_info(fap).name;
    }
  }
  EXPECT_FLOAT_EQ(s.frames[4].get(48), -12000.f);
  EXPECT_FLOAT_EQ(s.frames[4].get(49), 15000.f);
  EXPECT_FLOAT_EQ(s.frames[4].get(50), -10000.f);
}

// A track without angles (KLT, or another tool that gives none): the head's shift, zoom
// and roll are still not expression.
TEST(EncodeHeadFrame, ShiftZoomAndRollWithoutAnglesAreNotExpression) {
  const std::vector<std::pair<int, double>> brows = {{31, 150}, {32, 150}, {19, -120}};
  const DynamicModel m =
      posed_track({{{}, {0, 0, 0}}, {brows, {0, 0, 0.2}}, {{}, {0, 0, -0.1}}}, false);
  const FapStream s = encode_dynamic_model(m, builtin_face());
  for (int fap : observable_faps(builtin_face())) {
    double want = 0;
    for (const auto& [g, v] : brows)
      if (g == fap) want = v;
    EXPECT_NEAR(s.frames[1].get(fap), want, 1.0) << fap_info(fap).name;
    EXPECT_NEAR(s.frames[2].get(fap), 0, 1.0) << fap_info(fap).name;
  }
}

// An impossible estimate (an upper lid closing by seven iris diameters) is bounded to the
// human range, and the report says which FAP, on how many frames, from which, how far.
TEST(EncodeHeadFrame, BoundsImpossibleValuesAndSaysWhere) {
  const DynamicModel m = posed_track({{{}, {0, 0, 0}},
                                      {{{19, 500}}, {0, 0, 0}},
                                      {{{19, 7000}}, {0, 0, 0}},
                                      {{{19, 7364}}, {0, 0, 0}}},
                                     true);
  EncodeReport report;
  const FapStream s = encode_dynamic_model(m, builtin_face(), {}, &report);
  EXPECT_NEAR(s.frames[1].get(19), 500, 1);
  EXPECT_EQ(s.frames[2].get(19), 1100);
  EXPECT_EQ(s.frames[3].get(19), 1100);
  ASSERT_EQ(report.bound.size(), 1u);
  EXPECT_EQ(report.bound[0].fap, 19);
  EXPECT_EQ(report.bound[0].frames, 2);
  EXPECT_EQ(report.bound[0].first, 2);
  EXPECT_NEAR(report.bound[0].extreme, 7364, 2);
}

// A bound holds the FAP that crosses it while the others are solved again: a jaw read
// closing past the neutral (open_jaw −60, which cannot be: it is held at 0) leaves the
// chin's and the lower lip's rise to the FAPs that can make it. Clamped only after the
// solve, the others would keep the balance they struck with −60: the smile, and a chin
// that does not move.
TEST(EncodeHeadFrame, ABoundFapIsHeldAndTheOthersSolvedWithoutIt) {
  const std::vector<std::pair<int, double>> smile = {{12, 200}, {13, 200}};
  std::vector<std::pair<int, double>> closing = smile;
  closing.push_back({3, -60});
  const DynamicModel m = posed_track({{{}, {0, 0, 0}}, {closing, {0, 0, 0}}}, true);
  const FapStream s = encode_dynamic_model(m, builtin_face());
  EXPECT_EQ(s.frames[1].get(3), 0);  // unidirectional
  EXPECT_NEAR(s.frames[1].get(12), 200, 20);
  EXPECT_NEAR(s.frames[1].get(13), 200, 20);
  // Played back through the frame's own scale and shift (posed_track), against the
  // track's nodes, and against what clamping afterwards gives (the smile alone).
  // Over the vertices the jaw moves.
  const FaceAnimator animator(builtin_face());
  const Vertices& jaw = animator.field(3);
  const auto error = [&](const FapFrame& frame) {
    const Vertices v = animator.shape(frame);
    const double scale = 180 * 1.1, x0 = 327, y0 = 237;
    double e2 = 0;
    int count = 0;
    for (Eigen::Index i = 0; i < v.rows(); ++i)
      if (jaw.row(i).norm() > 1e-3 * jaw.cwiseAbs().maxCoeff()) {
        e2 += (Eigen::Vector2d(x0 + scale * v(i, 0), y0 - scale * v(i, 1)) -
               m.frames[1].row(i).transpose())
                  .squaredNorm();
        ++count;
      }
    return std::sqrt(e2 / count);
  };
  FapFrame smile_alone;
  for (const auto& [fap, v] : smile) smile_alone.set(fap, static_cast<float>(v));
  EXPECT_GT(s.frames[1].get(5), 20);  // raise_b_midlip: the lower lip rises with the chin
  EXPECT_LT(error(s.frames[1]), 0.85 * error(smile_alone))
      << error(s.frames[1]) << " px against " << error(smile_alone);
}

}  // namespace
}  // namespace fapkit
