// `fapkit fit`: the paper's §2 — the face wireframe fitted to a neutral photo from a few
// correspondences (clicked, or dlib's 68 landmarks), deformed as a spring mesh.
#pragma once

#include <string>
#include <vector>

#include "fapkit/analysis/track_options.h"
#include "fapkit/pipeline/options.h"

namespace fapkit::pipeline {

struct FitOptions {
  std::string image;       // the neutral photo, or a video (its first frame is fitted)
  std::string points;      // correspondences JSON {"8.3": [x, y], "12": [x, y], …}
  bool automatic = false;  // instead of `points`: dlib's landmarks, else Haar cascades
  std::string landmark_model = kDefaultLandmarkModel;
  std::string cascades = "/usr/share/opencv4/haarcascades";  // Debian opencv-data
  ModelSpec model;
  std::string output;   // fitted face JSON
  std::string overlay;  // optional PNG: the fitted wireframe on the photo
};
struct FitSummary {
  std::string model_name;
  int correspondences = 0;
  double similarity_rms_px = 0, final_rms_px = 0;  // at the correspondences
  double scale_px_per_unit = 0;
  double confidence = 1;  // of automatic correspondences (1 for clicks)
  std::string found_by;   // "clicks", "dlib landmarks" or "Haar cascades"
  std::vector<std::string> warnings;
};
FitSummary run_fit(const FitOptions& options, const Progress& progress = {});

}  // namespace fapkit::pipeline
