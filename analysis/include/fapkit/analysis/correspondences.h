// Fitting the wireframe to a neutral face (paper §2): a few correspondences place the
// model by a similarity (scale pre-processing), then pull it onto the clicked points
// through the spring mesh, which carries the rest of the nodes along. No image library:
// the correspondences come from clicks, a detector (fapkit/vision/fit.h) or another
// tool's landmarks.
#pragma once

#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "fapkit/analysis/fitted_face.h"
#include "fapkit/face/landmark_track.h"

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
                    int image_width, int image_height, const FitOptions& options = {},
                    FitSummary* summary = nullptr);

// Correspondences from JSON: {"8.3": [x, y], "12": [x, y], …}, optionally under
// "points"; FDP names contain a dot, vertex indices do not.
std::vector<Correspondence> read_correspondences(std::string_view text,
                                                 std::string_view source = "<memory>");

// dst ≈ s R src + t, 2-D.
struct Similarity {
  double s = 1;
  Eigen::Matrix2d r = Eigen::Matrix2d::Identity();
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
  Eigen::Vector2d operator()(const Eigen::Vector2d& p) const { return s * r * p + t; }
};

// The least-squares similarity taking `src` onto `dst` (Umeyama 1991); needs 2+ points.
Similarity fit_similarity(const std::vector<Eigen::Vector2d>& src,
                          const std::vector<Eigen::Vector2d>& dst);

// The landmark mapping applied (fapkit/face/landmark_track.h): one correspondence per FDP
// point the model has, the inner lips read relative to `rest` (a neutral's own
// `lip_rest(points)` closes its shut lips).
std::vector<Correspondence> landmarks_to_correspondences(const Landmarks68& points,
                                                         const FaceModel& model,
                                                         const LipRest& rest = {});

}  // namespace fapkit
