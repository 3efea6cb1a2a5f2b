// 68-point face landmarks from a real library: dlib's HOG frontal face detector and its
// 68-point shape predictor (Debian libdlib-dev; the model file comes with libdlib-data).
//
// The 68 points and their mapping onto FDP points: fapkit/face/landmark_track.h.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fapkit/analysis/track_options.h"
#include "fapkit/face/landmark_track.h"
#include "fapkit/vision/fit.h"

namespace fapkit {

class FrameSource;    // fapkit/vision/track.h
struct DynamicModel;  // fapkit/analysis/dynamic_model.h

class LandmarkDetector {
 public:
  // Loads the shape predictor (about a second); throws fapkit::Error naming the file.
  explicit LandmarkDetector(const std::string& predictor = kDefaultLandmarkModel);
  ~LandmarkDetector();
  LandmarkDetector(const LandmarkDetector&) = delete;
  LandmarkDetector& operator=(const LandmarkDetector&) = delete;

  // The largest face in an 8-bit BGR image, or nothing when the detector finds none;
  // `box`, when given, receives the detector's box.
  std::optional<Landmarks68> detect(const cv::Mat& bgr, cv::Rect* box = nullptr) const;
  // The landmarks of the face in `box` (pixels), without the detector (a tracker's box).
  Landmarks68 fit_in(const cv::Mat& bgr, const cv::Rect& box) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// How far a track lies from the landmarks an independent detector finds, per frame: the
// mean distance of the FDP points compared (eye corners 3.7, 3.11, 3.8, 3.12, mouth
// corners 8.3, 8.4, nose 9.15) to their landmarks, over the inter-ocular distance.

// Every `every`-th frame of `frames` (the video `track` was made from), skipping the
// track's anchored frames.
LandmarkAgreement compare_with_landmarks(FrameSource& frames, const DynamicModel& track,
                                         const FaceModel& model, const LandmarkDetector& detector,
                                         int every = 1, int block = 600);

// How far a played face's landmarks lie from a real face's, expression only: the 51 inner
// points (17–67: brows, nose, eyes, mouth) of `played` aligned on `real`'s by the
// least-squares similarity (so head pose, size and place do not count), then the median
// point distance over `real`'s inter-ocular distance — over all 51, and over each part's
// points under the same alignment (which part of the face a stream gets wrong).
struct InnerLandmarkError {
  double all = 0;
  std::array<double, 4> part{};  // by face part (kFacePartNames, fapkit/face/landmark_track.h)
};
InnerLandmarkError inner_landmark_error(const Landmarks68& played, const Landmarks68& real);

}  // namespace fapkit
