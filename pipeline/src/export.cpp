#include "fapkit/pipeline/export.h"

#include <chrono>
#include <filesystem>
#include <optional>

#include "fapkit/analysis/synthesis.h"
#include "fapkit/base/error.h"
#include "fapkit/base/output_plan.h"
#include "fapkit/base/parallel.h"
#include "fapkit/converters/fap_table_io.h"
#include "fapkit/face/animate.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/pipeline/inputs.h"

namespace fapkit::pipeline {
namespace {

// An animation (apply, clone): the fitted face's neutral shape, one target per frame.
MorphAnimation animation_morphs(const ExportOptions& o, GltfOptions& gltf,
                                std::vector<std::string>& notes) {
  const Animation an = read_animation_file(o.anim);
  if (an.frames.empty()) throw Error("the animation has no frames", o.anim);
  const FittedFace f = animation_face(an);
  const FaceModel m = f.as_model(load_face_model(an.model, o.model.fdp_map));
  if (gltf.texture.empty()) gltf.texture = fitted_photo(f, o.anim, notes);
  std::vector<Vertices> shapes_y_up;
  for (const Vertices& v : an.frames) shapes_y_up.push_back(pixels_to_up(v));
  const MorphAnimation a = frame_morph_animation(m, shapes_y_up, an.fps);
  return o.control_mesh ? a : with_head(a, gltf_head(m, !gltf.texture.empty()));
}

// The model, or a fitted face's (with its photo as the texture unless one is given).
FaceModel export_model(const ExportOptions& o, GltfOptions& gltf, std::vector<std::string>& notes) {
  if (o.face.empty()) return o.model.load();
  const FittedFace f = read_fitted_face_file(o.face);
  if (gltf.texture.empty()) gltf.texture = fitted_photo(f, o.face, notes);
  return f.as_model(load_face_model(f.model, o.model.fdp_map));
}

// The FAP directions as targets and a stream's weights (none: the targets alone), on
// `head` (none: the control mesh).
MorphAnimation fap_morphs(const ExportOptions& o, const GltfHead* head,
                          const FaceAnimator& animator, const std::string& fap) {
  MorphAnimation a;
  if (fap.empty()) {
    a = o.arkit_targets ? arkit_morph_animation(animator, nullptr)
                        : fap_morph_animation(animator, nullptr, o.all_targets);
  } else {
    FapReadOptions read;
    read.values_x20 = o.values_x20;
    const FapStream s = read_fap_any(fap, read);
    a = o.arkit_targets ? arkit_morph_animation(animator, &s)
                        : fap_morph_animation(animator, &s, o.all_targets);
  }
  return head ? with_head(a, *head) : a;
}

// The head the model's exports go on, once for all of them: none with --control-mesh.
std::optional<GltfHead> export_head(const ExportOptions& o, const GltfOptions& gltf,
                                    const FaceModel& m) {
  if (o.control_mesh) return std::nullopt;
  return gltf_head(m, !gltf.texture.empty());
}

// Many streams on one model, `jobs` at a time; a bad input is reported and leaves nothing.
void export_many(const ExportOptions& o, ExportSummary& summary) {
  if (!o.fap.empty() || !o.anim.empty())
    throw Error("with several inputs and --output-dir, give no --fap or --anim");
  const std::vector<std::string> inputs = expand_inputs(o.inputs, {".fap", ".csv", ".json"});
  const std::vector<std::string> outputs = outputs_in(o.output_dir, inputs, o.to);
  make_output_folder(o.output_dir);
  GltfOptions gltf = o.gltf;
  const FaceModel m = export_model(o, gltf, summary.notes);
  const FaceAnimator animator(m);
  const std::optional<GltfHead> head = export_head(o, gltf, m);
  summary.files.resize(inputs.size());
  parallel_for(
      static_cast<int>(inputs.size()),
      [&](int b, int e, int) {
        for (int i = b; i < e; ++i) {
          ExportedFile& f = summary.files[i];
          f.input = inputs[i];
          f.output = outputs[i];
          try {
            f.gltf = write_gltf(outputs[i],
                                fap_morphs(o, head ? &*head : nullptr, animator, inputs[i]), gltf);
          } catch (const std::exception& x) {
            f.error = x.what();
          }
        }
      },
      1, o.jobs);
  for (const ExportedFile& f : summary.files) summary.failed += !f.error.empty();
}

}  // namespace

ExportSummary run_export(const ExportOptions& o, const Progress&) {
  const auto start = std::chrono::steady_clock::now();
  ExportSummary s;
  if (!o.output_dir.empty()) {
    export_many(o, s);
  } else if (!o.anim.empty()) {
    GltfOptions gltf = o.gltf;
    s.gltf = write_gltf(o.output, animation_morphs(o, gltf, s.notes), gltf);
  } else {
    GltfOptions gltf = o.gltf;
    const FaceModel m = export_model(o, gltf, s.notes);
    const std::optional<GltfHead> head = export_head(o, gltf, m);
    s.gltf =
        write_gltf(o.output, fap_morphs(o, head ? &*head : nullptr, FaceAnimator(m), o.fap), gltf);
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace fapkit::pipeline
