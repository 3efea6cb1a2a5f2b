// The paper's eqs. (2)–(8) on small hand-computed cases, and the pipeline's properties.
#include "fapkit/analysis/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fapkit/analysis/encode.h"
#include "fapkit/analysis/synthesis.h"
#include "fapkit/face/animate.h"
#include "fapkit/face/model_io.h"
#include "fapkit/base/error.h"

namespace fapkit {
namespace {

// A 2-node model whose 5 frames move node 0 by `step` each frame; node 1 still.
NormalizedModel walker(Eigen::Vector2d step, const std::string& id = "m") {
  NormalizedModel m;
  m.id = id;
  m.expression = "x";
  for (int f = 0; f < 5; ++f) {
    Points2 p(2, 2);
    p << f * step.x(), f * step.y(), 1, 1;
    m.frames.push_back(p);
  }
  return m;
}

TEST(Distances, HandComputedEquations2To5) {
  const NormalizedModel a = walker({1, 0}), b = walker({0, 0});
  ASSERT_EQ(displacements(a).size(), 4u);  // eq. (2): N − 1 sets
  EXPECT_DOUBLE_EQ(displacements(a)[2](0, 0), 1);
  // eq. (3) node 0: ‖(1,0) − (0,0)‖ = 1; node 1: 0 → eq. (4) d_f = (1 + 0) / 2.
  EXPECT_DOUBLE_EQ(frame_distance(a, b, 0), 0.5);
  EXPECT_DOUBLE_EQ(model_distance(a, b), 0.5);  // eq. (5): mean over the 4 sets
  const NormalizedModel c = walker({3, 4});
  EXPECT_DOUBLE_EQ(model_distance(a, c), std::hypot(2, 4) / 2);  // ‖(1,0) − (3,4)‖ / 2
  NormalizedModel d = b;
  d.frames[4](0, 0) = 8;  // only the last set differs
  EXPECT_DOUBLE_EQ(model_distance(b, d), (8.0 / 2) / 4);
}

TEST(GeometricMedian, KnownAnswers) {
  // Three collinear points: the middle one. A square's corners: its centre.
  EXPECT_TRUE(geometric_median({{0, 0}, {1, 0}, {5, 0}}).isApprox(Eigen::Vector2d(1, 0), 1e-6));
  EXPECT_TRUE(
      geometric_median({{0, 0}, {2, 0}, {2, 2}, {0, 2}}).isApprox(Eigen::Vector2d(1, 1), 1e-9));
  // An equilateral triangle's Fermat point is its centroid.
  const Eigen::Vector2d g = geometric_median({{0, 0}, {2, 0}, {1, std::sqrt(3.0)}});
  EXPECT_TRUE(g.isApprox(Eigen::Vector2d(1, std::sqrt(3.0) / 3), 1e-6));
  // A far outlier does not drag it: median of {0, 0.1, 0.2, 100} on a line stays in [0.1, 0.2].
  const Eigen::Vector2d r = geometric_median({{0, 0}, {0.1, 0}, {0.2, 0}, {100, 0}});
  EXPECT_GE(r.x(), 0.1 - 1e-6);
  EXPECT_LE(r.x(), 0.2 + 1e-6);
}

TEST(AnalyzeClass, TrimsThePlantedOutlierAndTheExactMedianIsNeverWorse) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.02);
  std::vector<NormalizedModel> models;
  for (int i = 0; i < 10; ++i)
    models.push_back(walker({1 + noise(rng), noise(rng)}, "m" + std::to_string(i)));
  models[6] = walker({-3, 2}, "outlier");
  AnalysisOptions o;
  o.alpha = 0.1;
  const ClassAnalysis a = analyze_class(models, o);
  ASSERT_EQ(a.trimmed_models.size(), 1u);  // eq. (6): 10 % of 10
  EXPECT_EQ(a.trimmed_models[0], 6);
  for (int m = 0; m < 4; ++m) EXPECT_FALSE(a.kept[m][6]);
  EXPECT_LE(a.objective_exact, a.objective_greedy + 1e-12);  // eq. (7): exact ≤ greedy ≤ set median
  EXPECT_LE(a.objective_greedy, a.objective_set_median + 1e-12);
  EXPECT_NEAR(a.median.frames[4](0, 0), 4, 0.1);   // 4 steps of ≈ 1
  EXPECT_NEAR(a.median.frames[4](1, 1), 1, 1e-9);  // the still node stays
  EXPECT_GT(model_distance(models[6], a.median),
            10 * a.mad);  // the outlier is far outside the dispersion
  // Eq. (8) by hand on the result: median of the kept models' distances to the median.
  std::vector<double> d;
  for (int i = 0; i < 10; ++i)
    if (i != 6) d.push_back(model_distance(models[i], a.median));
  std::sort(d.begin(), d.end());
  EXPECT_NEAR(a.mad, d[4], 1e-12);  // 9 values: the 5th
}

TEST(Normalize, RemovesRotationScaleAndPosition) {
  const FaceModel& m = builtin_face();
  // The same face at two placements: rotated 20°, scaled 80 vs 140 px, shifted.
  auto place = [&](double s, double deg, Eigen::Vector2d t) {
    DynamicModel d;
    const double a = deg * M_PI / 180;
    Points2 p(m.vertex_count(), 2);
    for (int v = 0; v < m.vertex_count(); ++v) {
      const Eigen::Vector2d q(m.vertices(v, 0), -m.vertices(v, 1));
      p.row(v) = (s * Eigen::Vector2d(std::cos(a) * q.x() - std::sin(a) * q.y(),
                                      std::sin(a) * q.x() + std::cos(a) * q.y()) +
                  t)
                     .transpose();
    }
    d.frames = {p, p, p};
    return normalize(d, m);
  };
  const NormalizedModel a = place(80, 0, {300, 200}), b = place(140, 20, {100, 400});
  ASSERT_EQ(a.frames.size(), 5u);
  EXPECT_TRUE(a.frames[0].isApprox(b.frames[0], 1e-9));
  const Eigen::Vector2d pupil = a.frames[0].row(m.fdp.at("3.5")[0]).transpose();
  EXPECT_NEAR(pupil.x(), 0.5, 1e-9);  // ES0 = 1: pupils at ±0.5
  EXPECT_NEAR(pupil.y(), 0, 1e-9);
}

TEST(Encode, InvertsApplyOnTheSameFace) {
  // FAPs → mesh (apply) → FAPs (encode) returns the values, jaw and lower lip together.
  const FaceModel& m = builtin_face();
  const FaceAnimator animator(m);
  FapFrame f;
  for (auto [fap, v] : std::vector<std::pair<int, float>>{
           {3, 300}, {5, -80}, {12, 150}, {59, 180}, {31, 120}, {19, 200}, {53, 90}, {63, 50}})
    f.set(fap, v);
  std::vector<Points2> frames;
  for (const FapFrame& g : {FapFrame{}, f}) frames.push_back(animator.shape(g).leftCols(2));
  const FapStream s = encode_faps(frames, m, 25);
  ASSERT_EQ(s.frames.size(), 2u);
  // Every FAP that was applied comes back, masked and with its value; every other
  // masked FAP stays at rest.
  for (int fap = 3; fap <= kNumFaps; ++fap) {
    if (f.has(fap)) {
      ASSERT_TRUE(s.frames[1].has(fap)) << fap_info(fap).name << " was applied but not encoded";
      EXPECT_NEAR(s.frames[1].get(fap), f.get(fap), 1.0) << fap_info(fap).name;
    } else if (s.frames[1].has(fap)) {
      EXPECT_NEAR(s.frames[1].get(fap), 0, 1.0) << fap_info(fap).name;
    }
  }
  EXPECT_FALSE(s.frames[1].has(14));  // depth: not observable in frontal 2-D
  EXPECT_FALSE(s.frames[1].has(48));  // head rotation
}

// Through the anisotropic normalisation (x per ES0, y per ENS0 + MNS0) and back, every
// FAP keeps its unit — the x-axis FAPs measured in ENS (61, 62, 64) too.
TEST(Encode, NormalizedModelsKeepEveryFapsUnit) {
  const FaceModel& m = builtin_face();
  const FaceAnimator animator(m);
  FapFrame f;
  for (auto [fap, v] : std::vector<std::pair<int, float>>{
           {3, 300}, {53, 90}, {61, 150}, {62, 150}, {64, 100}, {31, 120}, {37, 100}})
    f.set(fap, v);
  DynamicModel d;
  d.fps = 25;
  for (const FapFrame& g : {FapFrame{}, f}) {
    const Vertices v = animator.shape(g);
    Points2 p(v.rows(), 2);
    p.col(0) = 100 * v.col(0).array() + 320;  // 100 px per unit, y down
    p.col(1) = -100 * v.col(1).array() + 240;
    d.frames.push_back(p);
  }
  const NormalizedModel n = normalize(d, m);
  EXPECT_GT(n.aspect, 1.0);  // the built-in face: ENS0 + MNS0 > ES0
  const FapStream s = encode_normalized(n, m, {});
  ASSERT_EQ(s.frames.size(), 5u);
  for (int fap : {61, 62, 64}) ASSERT_TRUE(s.frames.back().has(fap)) << fap;
  for (int fap = 3; fap <= kNumFaps; ++fap)
    if (f.has(fap) && s.frames.back().has(fap))
      EXPECT_NEAR(s.frames.back().get(fap), f.get(fap), 1.0) << fap_info(fap).name;
  // A representative carries its class's median aspect.
  AnalysisOptions o;
  o.alpha = 0;
  NormalizedModel wide = n;
  wide.aspect = 2;
  EXPECT_DOUBLE_EQ(analyze_class({n, n, wide}, o).median.aspect, n.aspect);
}

// When every model is trimmed in some displacement set, the trimmed MAD cannot be
// measured: it is NaN with a note saying why, not a silent 0.
TEST(AnalyzeClass, AnUnmeasurableTrimmedMadSaysSo) {
  std::vector<NormalizedModel> models;
  for (int i = 0; i < 4; ++i) {
    NormalizedModel mdl;
    mdl.id = std::to_string(i);
    for (int k = 0; k < kNormalizedFrames; ++k) {
      Points2 p = Points2::Zero(1, 2);
      // Model i is the odd one out in displacement set i: trimmed there, kept elsewhere.
      p(0, 0) = k + (k > i ? 5.0 : 0.0);
      mdl.frames.push_back(p);
    }
    models.push_back(mdl);
  }
  AnalysisOptions o;
  o.alpha = 0.25;
  const ClassAnalysis a = analyze_class(models, o);
  EXPECT_EQ(a.trimmed_models.size(), 4u);
  EXPECT_TRUE(std::isnan(a.mad));
  EXPECT_NE(a.note.find("every model was trimmed"), std::string::npos) << a.note;
  EXPECT_FALSE(std::isnan(a.mad_untrimmed));
  o.alpha = 0;
  EXPECT_EQ(analyze_class(models, o).note, "");
}

TEST(Clone, CarriesDisplacementsAcrossScales) {
  const FaceModel& m = builtin_face();
  const FaceAnimator animator(m);
  FapFrame open;
  open.set(3, 400);
  DynamicModel src;
  for (const FapFrame& g : {FapFrame{}, open}) {
    const Vertices v = animator.shape(g);
    Points2 p(v.rows(), 2);
    p.col(0) = 100 * v.col(0).array() + 320;  // 100 px per unit, y down
    p.col(1) = -100 * v.col(1).array() + 240;
    src.frames.push_back(p);
  }
  FittedFace target;
  target.image_width = 800;
  target.image_height = 800;
  target.scale = 200;
  target.positions.resize(m.vertex_count(), 3);
  target.positions.col(0) = 200 * m.vertices.col(0).array() + 400;
  target.positions.col(1) = -200 * m.vertices.col(1).array() + 400;
  target.positions.col(2) = 200 * m.vertices.col(2);
  const Animation a = clone_expression(src, m, target);
  ASSERT_EQ(a.frames.size(), 2u);
  const int chin = m.fdp.at("2.1")[0];
  const double moved = a.frames[1](chin, 1) - a.frames[0](chin, 1);
  EXPECT_NEAR(moved, 200 * 400 * m.fapu().mns0 / 1024, 1e-6);  // twice the source's pixels
}

}  // namespace
}  // namespace fapkit
