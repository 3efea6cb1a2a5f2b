#include "fapkit/pipeline/export.h"

#include <chrono>
#include <filesystem>

#include "fapkit/analysis/synthesis.h"
#include "fapkit/converters/fap_table_io.h"
#include "fapkit/face/animate.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/error.h"
#include "fapkit/fap/fap_io.h"

namespace fapkit::pipeline {
namespace {

// An animation (apply, clone): the fitted face's neutral shape, one target per frame.
MorphAnimation animation_morphs(const ExportOptions& o, GltfOptions& gltf) {
  const Animation an = read_animation_file(o.anim);
  if (an.frames.empty()) throw Error("the animation has no frames", o.anim);
  const FittedFace f = animation_face(an);
  const FaceModel m = f.as_model(load_face_model(an.model, o.model.fdp_map));
  if (gltf.texture.empty() && std::filesystem::exists(f.image)) gltf.texture = f.image;
  std::vector<Vertices> shapes_y_up;
  for (const Vertices& v : an.frames) shapes_y_up.push_back(pixels_to_up(v));
  return frame_morph_animation(m, shapes_y_up, an.fps);
}

// A model or a fitted face, with the FAP directions as targets and a stream's weights.
MorphAnimation fap_morphs(const ExportOptions& o, GltfOptions& gltf) {
  FaceModel m;
  if (!o.face.empty()) {
    const FittedFace f = read_fitted_face_file(o.face);
    m = f.as_model(load_face_model(f.model, o.model.fdp_map));
    if (gltf.texture.empty() && std::filesystem::exists(f.image)) gltf.texture = f.image;
  } else {
    m = o.model.load();
  }
  const FaceAnimator animator(m);
  if (o.fap.empty()) return fap_morph_animation(animator, nullptr, o.all_targets);
  FapReadOptions read;
  read.values_x20 = o.values_x20;
  const FapStream s = read_fap_any(o.fap, read);
  return fap_morph_animation(animator, &s, o.all_targets);
}

}  // namespace

ExportSummary run_export(const ExportOptions& o, const Progress&) {
  const auto start = std::chrono::steady_clock::now();
  GltfOptions gltf = o.gltf;
  const MorphAnimation a = o.anim.empty() ? fap_morphs(o, gltf) : animation_morphs(o, gltf);
  ExportSummary s;
  s.gltf = write_gltf(o.output, a, gltf);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace fapkit::pipeline
