// The morph animations glTF export writes (gltf.h): a FAP direction per target, the 52
// ARKit shapes, one target per frame, and any of them carried onto the full head.
#include <algorithm>

#include "fapkit/base/error.h"
#include "fapkit/converters/arkit.h"
#include "fapkit/converters/gltf.h"
#include "fapkit/fap/tables.h"

namespace fapkit {

MorphAnimation fap_morph_animation(const FaceAnimator& animator, const FapStream* stream,
                                   bool all_targets) {
  const FaceModel& m = animator.model();
  MorphAnimation a;
  a.name = m.name.empty() ? "face" : m.name;
  a.neutral = m.vertices;
  a.triangles = m.triangles;
  a.uv_top_down = m.uvs_top_down();
  a.pivot = animator.pivot();
  a.units_per_es0 = animator.fapu().es0;
  for (const auto& [name, vs] : m.fdp) a.points[name] = *m.fdp_position(name);
  if (stream) a.fps = stream->fps;
  // Per FAP direction: the largest value used (or the standard's range).
  struct Direction {
    int fap;
    int sign;
    double scale;
  };
  std::vector<Direction> dirs;
  for (int fap = 3; fap <= kNumFaps; ++fap) {
    if (!animator.has_field(fap)) continue;
    const FapInfo& info = fap_info(fap);
    double pos = 0, neg = 0;
    if (stream)
      for (const FapFrame& f : stream->frames)
        if (f.has(fap)) {
          pos = std::max(pos, static_cast<double>(f.get(fap)));
          neg = std::max(neg, -static_cast<double>(f.get(fap)));
        }
    if (all_targets) {
      pos = std::max(pos, static_cast<double>(info.i_max));
      if (info.bidirectional) neg = std::max(neg, static_cast<double>(-info.i_min));
    }
    const std::string base(info.name);
    if (pos > 0) {
      dirs.push_back({fap, +1, pos});
      a.target_names.push_back(info.bidirectional ? base + "_pos" : base);
    }
    if (neg > 0 && info.bidirectional) {
      dirs.push_back({fap, -1, neg});
      a.target_names.push_back(base + "_neg");
    }
  }
  for (const Direction& d : dirs) a.targets.push_back(d.sign * d.scale * animator.field(d.fap));
  if (!stream) return a;
  bool rotates = false;
  for (const FapFrame& f : stream->frames) {
    std::vector<float> w(dirs.size(), 0.f);
    for (std::size_t t = 0; t < dirs.size(); ++t) {
      if (!f.has(dirs[t].fap)) continue;
      const double v = static_cast<double>(f.get(dirs[t].fap)) * dirs[t].sign;
      if (v > 0) w[t] = static_cast<float>(std::min(1.0, v / dirs[t].scale));
    }
    a.weights.push_back(std::move(w));
    a.rotations.emplace_back(animator.head_rotation(f));
    rotates |= f.has(48) || f.has(49) || f.has(50);
  }
  if (!rotates) a.rotations.clear();
  return a;
}

MorphAnimation arkit_morph_animation(const FaceAnimator& animator, const FapStream* stream) {
  MorphAnimation a = fap_morph_animation(animator, nullptr);
  a.target_names.clear();
  a.targets.clear();
  for (const ArkitShape& shape : arkit_shapes()) {
    Vertices t = Vertices::Zero(a.neutral.rows(), 3);
    for (const UnitTerm& term : shape.terms)
      if (animator.has_field(term.fap)) t += term.per_unit * animator.field(term.fap);
    a.target_names.emplace_back(shape.name);
    a.targets.push_back(std::move(t));
  }
  if (!stream) return a;
  a.fps = stream->fps;
  bool rotates = false;
  Eigen::VectorXd warm;
  for (const FapFrame& f : stream->frames) {
    const ArkitWeights w = arkit_weights(f, warm);
    a.weights.emplace_back(w.begin(), w.end());
    a.rotations.emplace_back(animator.head_rotation(f));
    rotates |= f.has(48) || f.has(49) || f.has(50);
  }
  if (!rotates) a.rotations.clear();
  return a;
}

MorphAnimation frame_morph_animation(const FaceModel& m, const std::vector<Vertices>& frames,
                                     double fps) {
  if (frames.empty()) throw Error("the animation has no frames");
  MorphAnimation a;
  a.name = m.name.empty() ? "face" : m.name;
  a.neutral = frames[0];
  a.triangles = m.triangles;
  a.uv_top_down = m.uvs_top_down();
  a.fps = fps;
  a.units_per_es0 = m.fapu().es0;
  for (const auto& [name, vs] : m.fdp) a.points[name] = *m.fdp_position(name, frames[0]);
  for (std::size_t k = 1; k < frames.size(); ++k) {
    a.targets.push_back(frames[k] - frames[0]);
    a.target_names.push_back("frame_" + std::to_string(k));
  }
  for (std::size_t k = 0; k < frames.size(); ++k) {
    std::vector<float> w(a.targets.size(), 0.f);
    if (k > 0) w[k - 1] = 1.f;
    a.weights.push_back(std::move(w));
  }
  return a;
}

GltfHead gltf_head(const FaceModel& model, bool photo) {
  constexpr int kAtlasPx = 1024;
  GltfHead h;
  h.mesh = build_head(model);
  h.photo = photo;
  if (!photo) {
    h.atlas_rgb = head_skin_atlas(model, h.mesh, kAtlasPx);
    h.atlas_px = kAtlasPx;
  }
  return h;
}

MorphAnimation with_head(const MorphAnimation& control, const GltfHead& h) {
  const HeadMesh& head = h.mesh;
  MorphAnimation a = control;
  a.neutral = head.shape(control.neutral);
  a.triangles.clear();
  for (std::size_t t = 0; t < head.triangles.size(); ++t)
    if (drawn_with(head.parts[t], h.photo)) {
      a.triangles.push_back(head.triangles[t]);
      if (h.photo) a.photo_triangles.push_back(photo_part(head.parts[t]));
    }
  a.colours = head.colours;
  if (h.photo) {
    a.uv_top_down = control.uv_top_down.empty() ? std::vector<Eigen::Vector2d>{}
                                                : head.carry_uvs(control.uv_top_down);
  } else {
    a.uv_top_down = head.atlas_uvs;
    a.atlas_rgb = h.atlas_rgb;
    a.atlas_px = h.atlas_px;
  }
  for (std::size_t t = 0; t < control.targets.size(); ++t)
    a.targets[t] = head.shape(control.neutral + control.targets[t]) - a.neutral;
  return a;
}

}  // namespace fapkit
