// The head's rotation from 2-D points (fapkit/analysis/head_pose.h): known poses of known
// 3-D points come back, and the depth under a point is the mesh's.
#include "fapkit/analysis/head_pose.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "fapkit/base/error.h"

namespace fapkit {
namespace {

// Eye corners and a nose in front of them, in pixels (y down, z towards the camera).
Vertices face_points() {
  Vertices x(7, 3);
  x << 100, 100, 0, 130, 102, 5, 170, 101, 5, 200, 99, 0,  // eye corners
      150, 140, 40, 140, 160, 22, 160, 161, 22;            // nose tip, nostrils
  return x;
}

// The points as a scaled orthographic camera sees them turned by (pitch, yaw, roll) in
// MPEG-4's sense, i.e. R_z(−roll) R_y(yaw) R_x(−pitch) in the image frame.
Points2 seen(const Vertices& x, double pitch, double yaw, double roll, double scale,
             Eigen::Vector2d shift) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(-roll, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::RowVector3d c = x.colwise().mean();
  Points2 p(x.rows(), 2);
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    p.row(i) =
        (shift + c.head<2>().transpose() + scale * (R * (x.row(i) - c).transpose()).head<2>())
            .transpose();
  return p;
}

TEST(HeadPose, KnownTurnsOfKnownPointsComeBack) {
  const Vertices x = face_points();
  HeadPose pose(x);
  EXPECT_LT(pose(x.leftCols<2>()).norm(), 1e-9);  // the neutral itself: no turn
  // A ramp, as a video turns, each frame starting from the last.
  for (int f = 1; f <= 10; ++f) {
    const double a = f / 10.0;
    const Eigen::Vector3d want(0.2 * a, -0.35 * a, 0.15 * a);
    const Eigen::Vector3d got =
        pose(seen(x, want(0), want(1), want(2), 1 + 0.3 * a, {20 * a, -8 * a}));
    EXPECT_LT((got - want).norm(), 1e-6) << "frame " << f << ": " << got.transpose();
  }
  // A cold start at a turned pose.
  HeadPose cold(x);
  EXPECT_LT(
      (cold(seen(x, -0.1, 0.25, -0.05, 0.8, {3, 4})) - Eigen::Vector3d(-0.1, 0.25, -0.05)).norm(),
      1e-6);
}

TEST(HeadPose, TooFewOrMismatchedPointsAreRefused) {
  EXPECT_THROW(HeadPose(face_points().topRows(2)), Error);
  HeadPose pose(face_points());
  EXPECT_THROW(pose(Points2::Zero(3, 2)), Error);
}

TEST(PointsOnMesh, DepthIsBarycentricInsideAndTheNearestVertexOutside) {
  Vertices mesh(4, 3);
  mesh << 0, 0, 0, 10, 0, 10, 0, 10, 20, 10, 10, 30;
  const std::vector<Triangle> triangles = {{0, 1, 2}, {1, 3, 2}};
  Points2 p(3, 2);
  p << 2, 3, 8, 9, 25, 11;
  const Vertices z = points_on_mesh(p, mesh, triangles);
  EXPECT_NEAR(z(0, 2), 0.2 * 10 + 0.3 * 20, 1e-12);  // z = x + 2y on the first triangle
  EXPECT_NEAR(z(1, 2), 8 + 2 * 9, 1e-12);            // and on the second
  EXPECT_EQ(z(2, 2), 30);                            // outside: vertex 3, the nearest
  EXPECT_EQ(z(1, 0), 8);
  EXPECT_EQ(z(1, 1), 9);
}

}  // namespace
}  // namespace fapkit
