// FAP → mesh: the face's shape for a FAP frame.
//
// Deformation mode (every model): each masked FAP moves its driven vertices by
// value × FAPU-unit × direction (its FDP point, plus the model's drivers); all other
// control vertices (FDP points, driven vertices, skull anchors) stay; the spring mesh
// places the rest. Because the engine is linear, each FAP has one displacement field
// per unit value and a frame's shape is the neutral plus the sum of value × field:
// those fields are exact morph targets (glTF export uses them).
//
// Animation-unit mode (Candide-3): the model's own units, applied directly
// (α = value × FAPU / 1024 per unit vector), no springs.
//
// Head rotation (FAPs 48–50) turns the whole deformed face about FDP 7.1 (or the
// centroid), pitch about x, yaw about y, roll about z, in that order, angles in AU.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "fapkit/face/deform.h"
#include "fapkit/face/model.h"
#include "fapkit/fap/stream.h"

namespace fapkit {

enum class AnimationMode { Deformation, AnimationUnits };

class FaceAnimator {
 public:
  // Throws fapkit::Error if the model cannot be animated (no FAPU points), or if
  // AnimationUnits is asked of a model without them.
  explicit FaceAnimator(const FaceModel& model, AnimationMode mode = AnimationMode::Deformation);

  const FaceModel& model() const { return model_; }
  const Fapu& fapu() const { return fapu_; }

  // Displacement of every vertex (N × 3) for FAP `fap` = 1 (one FAP unit). Throws
  // fapkit::Error for FAPs the model cannot show (check has_field): FAP 1, 2, head
  // rotations 48–50 (see head_rotation), and FAPs whose FDP point the model lacks.
  const Vertices& field(int fap) const;
  // Whether FAP `fap` moves this model through a field.
  bool has_field(int fap) const;

  // The local deformation (no head rotation) for a frame: neutral + Σ value × field.
  Vertices deform(const FapFrame& frame) const;
  // The head rotation of a frame (identity without FAPs 48–50).
  Eigen::Matrix3d head_rotation(const FapFrame& frame) const;
  Eigen::Vector3d pivot() const { return pivot_; }
  // The full shape: deform, then rotate about the pivot.
  Vertices shape(const FapFrame& frame) const;

 private:
  FaceModel model_;
  AnimationMode mode_;
  Fapu fapu_;
  Eigen::Vector3d pivot_;
  std::vector<Vertices> fields_;  // index fap - 1
  std::vector<bool> has_field_;
};

}  // namespace fapkit
