// Fitting the wireframe to a neutral photo (paper §2): a few correspondences place the
// model by a similarity (scale pre-processing), then pull it onto the clicked points
// through the spring mesh, which carries the rest of the nodes along.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "fapkit/analysis/fitted_face.h"

namespace fapkit {

// One clicked point: an FDP point name ("8.3") or a vertex index, and where it is in
// the photo (pixels, y down).
struct Correspondence {
  std::string fdp;  // empty when `vertex` is used
  int vertex = -1;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
};

struct FitOptions {
  // Pull weight relative to the springs; infinity = clicked nodes land exactly.
  double pull_weight = std::numeric_limits<double>::infinity();
};

struct FitSummary {
  double similarity_rms_px = 0;  // residual of the similarity alone at the clicks
  double final_rms_px = 0;       // after the deformation
  int correspondences = 0;
};

// Needs at least 2 correspondences (3+ recommended, 5–8 as the paper); throws
// fapkit::Error for unknown FDP points or vertices.
FittedFace fit_face(const FaceModel& model, const std::vector<Correspondence>& clicks,
                    cv::Size image_size, const FitOptions& options = {},
                    FitSummary* summary = nullptr);

// Correspondences from JSON: {"8.3": [x, y], "12": [x, y], …}, optionally under
// "points"; FDP names contain a dot, vertex indices do not.
std::vector<Correspondence> read_correspondences(std::string_view text,
                                                 std::string_view source = "<memory>");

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
