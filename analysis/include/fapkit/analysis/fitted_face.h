// A face model placed on a photo (paper §2's output), and the JSON file that holds it.
//
// Positions are photo pixels, x right, y down. For animation the face becomes a
// FaceModel in the "y-up image frame" (x, −y, z): FAP directions (+y up) then hold, and
// FAPU come out in pixels.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "fapkit/face/model.h"

namespace fapkit {

struct FittedFace {
  std::string model = "builtin";  // model spec it was fitted with (builtin, path)
  std::string image;              // the photo, as given
  int image_width = 0, image_height = 0;
  Vertices positions;     // N × 3: x, y in pixels (y down), z = depth in pixels
  double scale = 1;       // pixels per model unit (the similarity's scale)
  double confidence = 1;  // 1 for clicks; the detector's estimate for --auto
  std::string source;     // the file it was read from (read_fitted_face); empty if made here

  // What an error about this face names: its file, else its photo.
  const std::string& origin() const { return source.empty() ? image : source; }

  // The model with this face's shape as its neutral, in the y-up image frame, with UVs
  // at the photo positions (v up, as FaceModel keeps them).
  FaceModel as_model(const FaceModel& base) const;
  // Per-vertex texture coordinates into the photo, v down from its top row.
  std::vector<Eigen::Vector2d> photo_uvs() const;
};

// y-up image frame (x, −y, z) ↔ pixels (x, y, z).
Vertices pixels_to_up(const Vertices& pixels);
Vertices up_to_pixels(const Vertices& up);

// JSON: {"format": "fapkit.fitted", "version": 1, "model", "image", "image_size": [w, h],
//        "scale", "confidence", "positions": [[x, y, z], …]}
std::string write_fitted_face(const FittedFace& face);
FittedFace read_fitted_face(std::string_view text, std::string_view source = "<memory>");
FittedFace read_fitted_face_file(const std::filesystem::path& path);

// Throws fapkit::Error naming `source` unless the face has one position per vertex of
// `model` (a fitted face made with another model).
void check_matches(const FittedFace& face, const FaceModel& model, const std::string& source);

}  // namespace fapkit
