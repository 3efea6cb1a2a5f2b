#include "fapkit/analysis/synthesis.h"

#include <cmath>

#include "fapkit/analysis/statistics.h"
#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/limits.h"
#include "fapkit/face/animate.h"
#include "fapkit/face/json_document.h"

namespace fapkit {

std::string write_animation(const Animation& a) {
  nlohmann::ordered_json j = json_document("fapkit.anim");
  j["model"] = a.model;
  j["face"] = a.face;
  j["image"] = a.image;
  j["image_size"] = {a.image_width, a.image_height};
  j["fps"] = a.fps;
  auto& frames = j["frames"] = nlohmann::ordered_json::array();
  for (const Vertices& f : a.frames) frames.push_back(json_points(f));
  return j.dump() + "\n";
}

Animation read_animation(std::string_view text, std::string_view source) {
  return read_json_document<Animation>(
      text, source, "fapkit.anim", "from fapkit apply or clone",
      [&](const nlohmann::json& j, Animation& a, const std::string& src) {
        read_model_and_image(j, a.model, a.image, a.image_width, a.image_height, src);
        a.face = j.value("face", "");
        a.fps = read_fps(j, src);
        check_frames(static_cast<std::int64_t>(j.at("frames").size()), src);
        for (const auto& jf : j.at("frames")) {
          check_vertices(static_cast<std::int64_t>(jf.size()), src);
          Vertices f = read_points<3>(jf, "vertex", src);
          if (!a.frames.empty() && f.rows() != a.frames[0].rows())
            throw Error("frames differ in vertex count", src);
          a.frames.push_back(std::move(f));
        }
      });
}

Animation read_animation_file(const std::filesystem::path& path) {
  return read_animation(read_file(path), path.string());
}

FittedFace animation_face(const Animation& a) {
  if (!a.face.empty() && std::filesystem::exists(a.face)) return read_fitted_face_file(a.face);
  if (a.frames.empty()) throw Error("the animation has no frames");
  FittedFace f;
  f.model = a.model;
  f.image = a.image;
  f.image_width = a.image_width;
  f.image_height = a.image_height;
  f.positions = a.frames[0];
  return f;
}

namespace {

Animation empty_like(const FittedFace& target, double fps) {
  Animation a;
  a.model = target.model;
  a.image = target.image;
  a.image_width = target.image_width;
  a.image_height = target.image_height;
  a.fps = fps;
  return a;
}

}  // namespace

Animation apply_stream(const FapStream& stream, const FaceModel& base, const FittedFace& target) {
  const FaceAnimator animator(target.as_model(base));
  Animation a = empty_like(target, stream.fps);
  for (const FapFrame& f : stream.frames) a.frames.push_back(up_to_pixels(animator.shape(f)));
  return a;
}

Animation clone_expression(const DynamicModel& source, const FaceModel& base,
                           const FittedFace& target) {
  if (source.frames.empty()) throw Error("the source dynamic model has no frames");
  check_matches(target, base, target.origin());
  if (source.node_count() != base.vertex_count())
    throw Error("tracked with model '" + source.model + "' (" +
                std::to_string(source.node_count()) + " nodes), the target is fitted with '" +
                base.name + "' (" + std::to_string(base.vertex_count()) +
                "): fit the target with the source's model (fapkit fit --model)");
  const Points2 src0 = flip_y(source.frames[0]);
  Points2 tgt0(target.positions.rows(), 2);
  tgt0.col(0) = target.positions.col(0);
  tgt0.col(1) = -target.positions.col(1);
  const Normalization ns = neutral_normalization(src0, base),
                      nt = neutral_normalization(tgt0, base);
  Animation a = empty_like(target, source.fps);
  for (const Points2& f : source.frames) {
    const Points2 up = flip_y(f);
    Vertices out = pixels_to_up(target.positions);
    for (Eigen::Index v = 0; v < up.rows(); ++v) {
      const Eigen::Vector2d d =
          nt.invert_vector(ns.apply_vector((up.row(v) - src0.row(v)).transpose()));
      out(v, 0) += d.x();
      out(v, 1) += d.y();
    }
    a.frames.push_back(up_to_pixels(out));
  }
  return a;
}

}  // namespace fapkit
