// `fapkit landmarks`: dlib's 68 landmarks through a video, written as the 68-point JSON
// that `fapkit import --landmarks` reads (fapkit/converters/landmark_formats.h).
#pragma once

#include <string>
#include <vector>

#include "fapkit/analysis/track_options.h"
#include "fapkit/base/progress.h"

namespace fapkit::pipeline {

struct LandmarksOptions {
  std::string video;   // a video file or a folder of frames
  std::string output;  // .json
  std::string landmark_model = kDefaultLandmarkModel;
  // dlib's face detector runs on every `detect_every`-th frame and where the face was lost;
  // between, the shape predictor refits in the last detection's box (10× cheaper).
  int detect_every = 10;
};

struct LandmarksSummary {
  int frames = 0, found = 0, detections = 0;
  double seconds = 0;
  std::vector<std::string> warnings;  // the video's (FrameSource::warnings)
};

LandmarksSummary run_landmarks(const LandmarksOptions& options, const Progress& progress = {});

}  // namespace fapkit::pipeline
