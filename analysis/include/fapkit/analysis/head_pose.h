// A head's rotation from 2-D points whose place on the 3-D neutral face is known: what
// `import` writes to a track's `head` when the other tool gives landmarks but no pose, so
// that `encode` reads a head turn as FAPs 48–50 and not as expression.
//
// The points of a frame are modelled as the neutral's posed by a scaled orthographic
// camera, the model-based tracker's (fapkit/vision/track.h):
//   p_i ≈ t + s Π R_z(roll) R_y(yaw) R_x(pitch) (X_i − X̄),
// in the image frame (y down, z the depth towards the camera), solved by Gauss–Newton on
// the six parameters from the previous frame's answer. With the nose in front of the eye
// corners, a turn moves the points each by its own depth; that is what tells yaw and pitch
// from a shift or a change of scale.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "fapkit/face/model.h"

namespace fapkit {

// The depth under each 2-D point of a mesh (x, y in pixels, z the depth): barycentric
// inside the triangle that holds it, the nearest vertex's outside the mesh.
Vertices points_on_mesh(const Points2& points, const Vertices& mesh,
                        const std::vector<Triangle>& triangles);

// The FDP points a head turn moves as one, that the pose is read from: the eye corners and
// the nose's tip and base (in front of the eyes: their depth tells a turn from a shift).
// The nose bridge was left out: detectors place it anywhere along the ridge (franck through
// import, encode and resynth: 0.0212 with the bridge's landmarks 27–29, 0.0210 without).
inline constexpr std::array<const char*, 8> kHeadPosePoints = {"3.12", "3.8", "3.11", "3.7",
                                                               "9.3",  "9.2", "9.15", "9.1"};

class HeadPose {
 public:
  // `neutral`: the points in the neutral frame, x, y in pixels and z the depth (≥ 3 points
  // with some depth between them).
  explicit HeadPose(const Vertices& neutral);

  // The head's rotation in a frame given the same points there (pixels, y down): pitch, yaw
  // and roll in radians as FAPs 48–50 take them (MPEG-4's sense, as ModelTracker::head()).
  // The neutral's own points give 0. Each call starts from the previous call's pose.
  Eigen::Vector3d operator()(const Points2& points);

 private:
  Eigen::Matrix<double, Eigen::Dynamic, 3> centred_;  // X_i − X̄
  Eigen::Matrix<double, 6, 1> theta_;                 // tx, ty, s, roll, yaw, pitch
};

// The head's rotation (as HeadPose gives it) per frame of a track of `model`'s nodes
// (pixels, frame 0 the neutral), read from the kHeadPosePoints the model has, their depth
// the fitted neutral's (`neutral`: N × 3). For trackers that follow points, not a pose
// (KLT). Empty when the model has fewer than 3 of the points.
std::vector<Eigen::Vector3d> head_from_nodes(const std::vector<Points2>& frames,
                                             const Vertices& neutral, const FaceModel& model);

}  // namespace fapkit
