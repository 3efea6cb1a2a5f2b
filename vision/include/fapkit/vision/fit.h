// Fitting a photo: correspondences found by detectors instead of clicks, and the fitted
// wireframe drawn on the photo. The fit itself: fapkit/analysis/correspondences.h.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "fapkit/analysis/correspondences.h"

namespace fapkit {

// Correspondences found without clicks: OpenCV's Haar cascades (frontal face, eyes) in
// `cascade_dir` give the pupils (3.5, 3.6) and, from the face box and the mean face's
// proportions, the chin (2.1), nose bottom (9.15) and mouth corners (8.3, 8.4).
// `confidence` in [0, 1] says how sure the detector is (two eyes found at a plausible
// place: high). Throws fapkit::Error when no face is found.
std::vector<Correspondence> detect_correspondences(const cv::Mat& bgr,
                                                   const std::string& cascade_dir,
                                                   double* confidence);

// The fitted wireframe drawn on the photo (the paper's Fig. 1), FDP points in red.
cv::Mat draw_wireframe(const cv::Mat& photo, const FaceModel& model, const Points2& pixels,
                       const std::vector<unsigned char>& lost = {});

}  // namespace fapkit
