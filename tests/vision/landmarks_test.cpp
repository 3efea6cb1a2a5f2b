// inner_landmark_error: the 51 inner points compared with head pose aligned out, over all
// and by face part.
#include "fapkit/vision/landmarks.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace fapkit {
namespace {

// A face's layout in its parts: the jaw line, brows in a row, the nose down the middle,
// eyes and mouth as rings (inter-ocular distance, 36 to 45: 100 pixels).
Landmarks68 face_layout() {
  Landmarks68 p;
  const auto ring = [&](int first, int count, Eigen::Vector2d centre, double rx, double ry) {
    for (int i = 0; i < count; ++i) {
      const double a = M_PI - 2 * M_PI * i / count;
      p[static_cast<std::size_t>(first + i)] =
          centre + Eigen::Vector2d(rx * std::cos(a), ry * std::sin(a));
    }
  };
  for (int i = 0; i < 17; ++i)
    p[static_cast<std::size_t>(i)] = {100 + 12.5 * i, 230 + 60 * std::sin(M_PI * i / 16)};
  for (int i = 0; i < 10; ++i)
    p[static_cast<std::size_t>(17 + i)] = {140 + 13 * i + (i > 4 ? 10 : 0),
                                           190 - 5 * std::sin(M_PI * (i % 5) / 4)};
  for (int i = 0; i < 4; ++i) p[static_cast<std::size_t>(27 + i)] = {200, 215 + 15 * i};
  for (int i = 0; i < 5; ++i) p[static_cast<std::size_t>(31 + i)] = {184 + 8 * i, 275};
  ring(36, 6, {165, 220}, 15, 6);
  ring(42, 6, {235, 220}, 15, 6);
  ring(48, 12, {200, 315}, 30, 10);
  ring(60, 8, {200, 315}, 20, 4);
  return p;
}

TEST(InnerLandmarkError, HeadPoseSizeAndPlaceDoNotCount) {
  const Landmarks68 real = face_layout();
  Landmarks68 played;
  const Eigen::Rotation2Dd turn(0.3);
  for (std::size_t i = 0; i < 68; ++i)
    played[i] = 1.4 * (turn * real[i]) + Eigen::Vector2d(-35, 80);
  const InnerLandmarkError e = inner_landmark_error(played, real);
  EXPECT_LT(e.all, 1e-9);
  for (const double part : e.part) EXPECT_LT(part, 1e-9);
}

// The lips parted (the inner ones 5 pixels each way, the outer middles 3), the rest as it
// was: the mouth's error is its median point's shift, 0.03 of the inter-ocular distance,
// the other parts' none — and the median over all 51, with 12 points moved, none either:
// what the parts are for.
TEST(InnerLandmarkError, SaysWhichPartMoved) {
  const Landmarks68 real = face_layout();
  ASSERT_NEAR(interocular(real), 100, 1e-9);
  Landmarks68 played = real;
  for (const int i : {61, 62, 63}) played[static_cast<std::size_t>(i)].y() -= 5;
  for (const int i : {65, 66, 67}) played[static_cast<std::size_t>(i)].y() += 5;
  for (const int i : {50, 51, 52}) played[static_cast<std::size_t>(i)].y() -= 3;
  for (const int i : {56, 57, 58}) played[static_cast<std::size_t>(i)].y() += 3;
  const InnerLandmarkError e = inner_landmark_error(played, real);
  EXPECT_NEAR(e.part[3], 0.03, 0.002) << "mouth";
  for (std::size_t k = 0; k < 3; ++k) EXPECT_LT(e.part[k], 0.001) << kFacePartNames[k];
  EXPECT_LT(e.all, 0.001);
}

}  // namespace
}  // namespace fapkit
