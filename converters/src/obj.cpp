#include "fapkit/converters/obj.h"

#include <cstdio>

#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"

namespace fapkit {

std::string write_obj(const FaceModel& model, const Vertices& shape) {
  const Vertices& v = shape.rows() ? shape : model.vertices;
  if (v.rows() != model.vertices.rows())
    throw Error("OBJ export: shape has " + std::to_string(v.rows()) + " vertices, the model " +
                std::to_string(model.vertices.rows()));
  std::string out = "# fapkit face model '" + model.name + "'\n";
  char buf[128];
  for (const auto& [name, vs] : model.fdp) {
    out += "# fdp " + name + " v";
    for (int i : vs) out += " " + std::to_string(i + 1);
    out += "\n";
  }
  out += "o " + (model.name.empty() ? std::string("face") : model.name) + "\n";
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    std::snprintf(buf, sizeof buf, "v %.6g %.6g %.6g\n", v(i, 0), v(i, 1), v(i, 2));
    out += buf;
  }
  const bool uv = !model.uvs.empty();
  for (const auto& t : model.uvs) {
    std::snprintf(buf, sizeof buf, "vt %.6g %.6g\n", t.x(), t.y());
    out += buf;
  }
  for (const Triangle& t : model.triangles) {
    if (uv) {
      std::snprintf(buf, sizeof buf, "f %d/%d %d/%d %d/%d\n", t[0] + 1, t[0] + 1, t[1] + 1,
                    t[1] + 1, t[2] + 1, t[2] + 1);
    } else {
      std::snprintf(buf, sizeof buf, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    out += buf;
  }
  return out;
}

void write_obj_file(const std::filesystem::path& path, const FaceModel& model,
                    const Vertices& shape) {
  write_file_atomic(path, write_obj(model, shape));
}

}  // namespace fapkit
