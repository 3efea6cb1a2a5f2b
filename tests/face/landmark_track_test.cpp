#include "fapkit/face/landmark_track.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fapkit {
namespace {

// A face whose eye line is turned by `tilt` radians: outer eye corners 100 px apart, and
// the three facing inner-lip pairs `gaps` inter-ocular distances apart along the face's
// down direction, each pair about its own point on the mouth line.
struct Face {
  Landmarks68 points;
  Eigen::Vector2d across, down;
};

Face face(double tilt, const std::array<double, 3>& gaps) {
  Face f;
  f.across = {std::cos(tilt), std::sin(tilt)};
  f.down = {-f.across.y(), f.across.x()};
  const Eigen::Vector2d centre(200, 150);
  for (int i = 0; i < 68; ++i) f.points[static_cast<std::size_t>(i)] = centre + i * f.across;
  f.points[36] = centre - 50 * f.across;
  f.points[45] = centre + 50 * f.across;
  const std::array<std::array<int, 2>, 3> pairs = {{{61, 67}, {62, 66}, {63, 65}}};
  for (std::size_t k = 0; k < 3; ++k) {
    const Eigen::Vector2d on_mouth =
        centre + 60 * f.down + (static_cast<double>(k) - 1) * 12 * f.across;
    f.points[static_cast<std::size_t>(pairs[k][0])] = on_mouth - gaps[k] * 50 * f.down;
    f.points[static_cast<std::size_t>(pairs[k][1])] = on_mouth + gaps[k] * 50 * f.down;
  }
  return f;
}

double gap(const Face& f, const Landmarks68& p, int upper, int lower) {
  return (p[static_cast<std::size_t>(lower)] - p[static_cast<std::size_t>(upper)]).dot(f.down) /
         100;
}

TEST(LipRest, ShutLipsAsADetectorReadsThemMeetAtTheirMidline) {
  const Face neutral = face(0.5, {0.02, 0.03, 0.025});
  const LipRest rest = lip_rest(neutral.points);
  EXPECT_NEAR(rest.gap[0], 0.02, 1e-12);
  EXPECT_NEAR(rest.gap[1], 0.03, 1e-12);
  EXPECT_NEAR(rest.gap[2], 0.025, 1e-12);
  const Landmarks68 read = lips_at_rest(neutral.points, rest);
  for (const auto [u, l] : {std::pair{61, 67}, {62, 66}, {63, 65}}) {
    EXPECT_NEAR((read[u] - read[l]).norm(), 0, 1e-9) << u;
    EXPECT_NEAR((read[u] - (neutral.points[u] + neutral.points[l]) / 2).norm(), 0, 1e-9) << u;
  }
  for (int i : {36, 45, 48, 54, 60, 64, 8}) EXPECT_EQ(read[i], neutral.points[i]) << i;
}

TEST(LipRest, OtherFramesAreReadAgainstTheNeutralsGap) {
  const LipRest rest = lip_rest(face(0.5, {0.03, 0.03, 0.03}).points);
  // Open by 0.13: reads 0.10; shut at 0.01 (under the rest): reads 0; pressed past each
  // other (−0.02, a synthetic face's): stays pressed.
  for (const auto [detected, want] :
       {std::pair{0.13, 0.10}, {0.01, 0.0}, {0.03, 0.0}, {-0.02, -0.02}}) {
    const Face f = face(0.5, {detected, detected, detected});
    const Landmarks68 read = lips_at_rest(f.points, rest);
    EXPECT_NEAR(gap(f, read, 62, 66), want, 1e-9) << detected;
    EXPECT_NEAR(((read[62] + read[66]) / 2 - (f.points[62] + f.points[66]) / 2).norm(), 0, 1e-9);
  }
}

TEST(LipRest, AnOpenNeutralOrATruthfulOneIsReadAsDetected) {
  EXPECT_EQ(lip_rest(face(0, {0.03, 0.08, 0.03}).points).gap, (std::array<double, 3>{}))
      << "one pair past kShutLipsGap: an open mouth";
  const Face open = face(0.2, {0.12, 0.2, 0.1});
  const Landmarks68 read = lips_at_rest(open.points, lip_rest(open.points));
  for (int i = 0; i < 68; ++i) EXPECT_EQ(read[i], open.points[i]) << i;
  const Face truth = face(0.2, {0, 0, 0});  // a model's shut lips: the points coincide
  const Landmarks68 same =
      lips_at_rest(face(0.2, {0.05, 0.06, 0.04}).points, lip_rest(truth.points));
  EXPECT_NEAR(gap(truth, same, 62, 66), 0.06, 1e-9);
}

}  // namespace
}  // namespace fapkit
