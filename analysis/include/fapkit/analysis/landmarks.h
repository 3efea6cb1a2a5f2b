// 68-point face landmarks from a real library: dlib's HOG frontal face detector and its
// 68-point shape predictor (Debian libdlib-dev; the model file comes with libdlib-data).
//
// The 68 points are in the iBUG order (0–16 jaw from the image's left, 17–21 and 22–26
// the brows, 27–35 the nose, 36–41 and 42–47 the eyes, 48–59 the outer lips, 60–67 the
// inner lips). `landmark_fdp_map` maps them onto MPEG-4 FDP points (the face's own left
// is the image's right):
//   3.12 ← 36, 3.8 ← 39, 3.11 ← 42, 3.7 ← 45 (eye corners); 3.6 ← mean 36–41, 3.5 ←
//   mean 42–47 (pupils); 4.6 ← 17, 4.4 ← 19, 4.2 ← 21, 4.1 ← 22, 4.3 ← 24, 4.5 ← 26
//   (brows); 9.3 ← 30, 9.2 ← 31, 9.15 ← 33, 9.1 ← 35 (nose); 8.4 ← 48, 8.1 ← 51, 8.3 ←
//   54, 8.2 ← 57 (outer lips); 2.5 ← 60, 2.2 ← 62, 2.4 ← 64, 2.3 ← 66 (inner lips);
//   2.1 ← 8 (chin), 2.12 ← 6, 2.11 ← 10 (chin corners).
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fapkit/analysis/fit.h"
#include "fapkit/analysis/track_options.h"

namespace fapkit {

class FrameSource;    // fapkit/analysis/track.h
struct DynamicModel;  // fapkit/analysis/dynamic_model.h

using Landmarks68 = std::array<Eigen::Vector2d, 68>;

class LandmarkDetector {
 public:
  // Loads the shape predictor (about a second); throws fapkit::Error naming the file.
  explicit LandmarkDetector(const std::string& predictor = kDefaultLandmarkModel);
  ~LandmarkDetector();
  LandmarkDetector(const LandmarkDetector&) = delete;
  LandmarkDetector& operator=(const LandmarkDetector&) = delete;

  // The largest face in an 8-bit BGR image, or nothing when the detector finds none.
  std::optional<Landmarks68> detect(const cv::Mat& bgr) const;
  // The landmarks of the face in `box` (pixels), without the detector (a tracker's box).
  Landmarks68 fit_in(const cv::Mat& bgr, const cv::Rect& box) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// (FDP point, the iBUG indices whose mean it is), the mapping above.
const std::vector<std::pair<std::string, std::vector<int>>>& landmark_fdp_map();

// The mapping applied: one correspondence per FDP point the model has.
std::vector<Correspondence> landmarks_to_correspondences(const Landmarks68& points,
                                                         const FaceModel& model);

// How far a track lies from the landmarks an independent detector finds, per frame: the
// mean distance of the FDP points compared (eye corners 3.7, 3.11, 3.8, 3.12, mouth
// corners 8.3, 8.4, nose 9.15) to their landmarks, over the inter-ocular distance.

// Every `every`-th frame of `frames` (the video `track` was made from), skipping the
// track's anchored frames.
LandmarkAgreement compare_with_landmarks(FrameSource& frames, const DynamicModel& track,
                                         const FaceModel& model, const LandmarkDetector& detector,
                                         int every = 1, int block = 600);

// The inter-ocular distance (outer eye corners 36–45), the unit landmark errors are given in.
double interocular(const Landmarks68& points);

}  // namespace fapkit
