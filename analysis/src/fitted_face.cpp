#include "fapkit/analysis/fitted_face.h"

#include <cmath>

#include "fapkit/face/json_document.h"
#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/limits.h"

namespace fapkit {

Vertices pixels_to_up(const Vertices& p) {
  Vertices up = p;
  up.col(1) = -p.col(1);
  return up;
}

Vertices up_to_pixels(const Vertices& up) { return pixels_to_up(up); }

FaceModel FittedFace::as_model(const FaceModel& base) const {
  check_matches(*this, base, origin());
  FaceModel m = base;
  m.vertices = pixels_to_up(positions);
  m.uvs.clear();
  for (Eigen::Index i = 0; i < positions.rows(); ++i)
    m.uvs.emplace_back(positions(i, 0) / image_width, 1 - positions(i, 1) / image_height);
  // Extra points (7.1, the head pivot) are positions, not vertices: place them by the
  // face's scale about the pupils' midpoint.
  const auto l_model = base.fdp_position("3.5"), r_model = base.fdp_position("3.6");
  const auto l_face = m.fdp_position("3.5"), r_face = m.fdp_position("3.6");
  if (l_model && r_model && l_face && r_face) {
    const Eigen::Vector3d mid_model = (*l_model + *r_model) / 2, mid_face = (*l_face + *r_face) / 2;
    for (auto& [name, p] : m.fdp_extra) p = mid_face + scale * (p - mid_model);
  } else {
    m.fdp_extra.clear();
  }
  m.eyeball_radius = base.eyeball_radius * scale;
  // Drives carry per-unit vectors in model directions, unchanged by the placement.
  return m;
}

std::vector<Eigen::Vector2d> FittedFace::photo_uvs() const {
  std::vector<Eigen::Vector2d> uv;
  for (Eigen::Index i = 0; i < positions.rows(); ++i)
    uv.emplace_back(positions(i, 0) / image_width, positions(i, 1) / image_height);
  return uv;
}

void check_matches(const FittedFace& face, const FaceModel& model, const std::string& source) {
  if (face.positions.rows() != model.vertex_count())
    throw Error("fitted face has " + std::to_string(face.positions.rows()) + " vertices, model '" +
                    model.name + "' has " + std::to_string(model.vertex_count()) +
                    " (fitted with another model? it says '" + face.model + "')",
                source);
}

std::string write_fitted_face(const FittedFace& f) {
  nlohmann::ordered_json j = json_document("fapkit.fitted");
  j["model"] = f.model;
  j["image"] = f.image;
  j["image_size"] = {f.image_width, f.image_height};
  j["scale"] = f.scale;
  j["confidence"] = f.confidence;
  j["positions"] = json_points(f.positions);
  return j.dump(1) + "\n";
}

FittedFace read_fitted_face(std::string_view text, std::string_view source) {
  return read_json_document<FittedFace>(
      text, source, "fapkit.fitted", "a file from fapkit fit",
      [&](const nlohmann::json& j, FittedFace& f, const std::string& src) {
        read_model_and_image(j, f.model, f.image, f.image_width, f.image_height, src);
        f.scale = j.value("scale", 1.0);
        f.confidence = j.value("confidence", 1.0);
        const auto& ps = j.at("positions");
        check_vertices(static_cast<std::int64_t>(ps.size()), src);
        f.positions = read_points<3>(ps, "position", src);
        if (!(f.scale > 0)) throw Error("scale must be > 0", src);
        f.source = src;
        // The face must be on its photo: a centre outside it is a face of another photo.
        if (f.positions.rows() > 0) {
          const Eigen::RowVector2d c = f.positions.leftCols(2).colwise().mean();
          if (!(c.x() >= 0 && c.x() <= f.image_width && c.y() >= 0 && c.y() <= f.image_height))
            throw Error("the face's centre (" + std::to_string(std::lround(c.x())) + ", " +
                            std::to_string(std::lround(c.y())) + ") lies outside its " +
                            std::to_string(f.image_width) + "x" + std::to_string(f.image_height) +
                            " photo",
                        src);
        }
      });
}

FittedFace read_fitted_face_file(const std::filesystem::path& path) {
  return read_fitted_face(read_file(path), path.string());
}

}  // namespace fapkit
