// The model-based tracker's per-frame engine (track_model.cpp), used by track().
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <optional>

#include "fapkit/analysis/fitted_face.h"
#include "fapkit/vision/track.h"

namespace fapkit {

class ModelTracker {
 public:
  // `first_grey`: the 8-bit grey neutral frame the face was fitted on: the appearance
  // every later frame is aligned with.
  ModelTracker(const FaceModel& model, const FittedFace& init, const cv::Mat& first_grey,
               const TrackOptions& options);
  ~ModelTracker();
  // Aligns the next frame (8-bit grey) starting from the last frame's parameters; returns
  // every vertex's position (pixels), in `residual` the robust RMS intensity residual, and
  // in `lost` whether the face was not found (then it is held where it was).
  // `anchors`: vertex → pixel targets (detected landmarks) to pull the face to in this frame.
  // `landmarks`: vertex → pixel positions a landmark detector found in this frame, pulled
  // robustly (TrackOptions::landmark_weight × `trust`); `noise_px` their noise. When the
  // face is not seen under those pulls, the frame is solved again on its appearance alone
  // and kept (`overruled`) if that sees it: a detection elsewhere cannot take the face with
  // it. Given `alone`, the appearance-alone solution is also made and returned there, for the
  // caller to measure its landmarks against; a source it distrusts
  // (`trust` < ½) is also overruled where its pull lifts the residual well above the usual
  // and the appearance alone matches the image twice as well.
  Points2 update(const cv::Mat& grey, double* residual = nullptr, bool* lost = nullptr,
                 const std::vector<std::pair<int, Eigen::Vector2d>>* anchors = nullptr,
                 const std::vector<std::pair<int, Eigen::Vector2d>>* landmarks = nullptr,
                 double noise_px = 0, double trust = 1, bool* overruled = nullptr,
                 std::optional<Points2>* alone = nullptr);
  // Starts again from a similarity placing the neutral's `anchors` vertices on their
  // targets, FAPs at rest (after the face was lost).
  void reset(const std::vector<std::pair<int, Eigen::Vector2d>>& anchors);
  // The head's rotation after the last update, in MPEG-4's sense (radians): pitch (+ down),
  // yaw (+ to the face's own left), roll (+ to its own right) — DynamicModel::head.
  Eigen::Vector3d head() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fapkit
