// fapkit export — glTF/GLB for Blender, three.js and game engines.
#include <chrono>
#include <cstdio>

#include "cli.h"
#include "fapkit/analysis/synthesis.h"
#include "fapkit/converters/fap_table_io.h"
#include "fapkit/converters/gltf.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/error.h"
#include "fapkit/fap/fap_io.h"

namespace fapkit::cli {

void add_export_verbs(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd = app.add_subcommand(
      "export", "Export a face (static, or animated by a .fap or an animation) as .glb/.gltf");
  static std::string fap, anim, model = "builtin", fdp_map, face, texture, targets = "used", output;
  static GltfOptions o;
  static bool x20 = false;
  auto* fap_opt = cmd->add_option(
      "--fap", fap, "a .fap (or .csv/.json) stream: morph targets + weight animation");
  auto* anim_opt = cmd->add_option(
      "--anim", anim, "an animation from fapkit apply or clone (one target per frame)");
  fap_opt->excludes(anim_opt);
  cmd->add_option("--model", model, "builtin, a fapkit .json model, or a Candide-3 .wfm")
      ->capture_default_str();
  cmd->add_option("--fdp-map", fdp_map, "FDP map TSV for a .wfm");
  cmd->add_option("--face", face, "a fitted face: its neutral shape and photo");
  cmd->add_option("--texture", texture, "PNG or JPEG texture (default: the fitted face's photo)");
  cmd->add_flag("--bake", o.bake, "one keyframe per frame (default: keyframe reduction)");
  cmd->add_option("--tolerance", o.tolerance, "keyframe reduction tolerance, in weight units")
      ->capture_default_str();
  cmd->add_option("--targets", targets, "used (the stream's FAP directions) or all")
      ->capture_default_str();
  cmd->add_flag("--x20", x20, "divide the .fap values by 20 (one 2.0 writer)");
  cmd->add_option("-o,--output", output, "output .glb or .gltf")->required();
  verbs.push_back(
      {cmd, [] {
         const auto start = std::chrono::steady_clock::now();
         if (targets != "used" && targets != "all") throw Error("--targets must be used or all");
         FaceModel m;
         GltfOptions opts = o;
         opts.texture = texture;
         MorphAnimation a;
         if (!anim.empty()) {
           const Animation an = read_animation_file(anim);
           if (an.frames.empty()) throw Error("the animation has no frames", anim);
           const FittedFace f = animation_face(an);
           m = f.as_model(load_face_model(an.model, fdp_map));
           if (opts.texture.empty() && std::filesystem::exists(f.image)) opts.texture = f.image;
           std::vector<Vertices> up;
           for (const Vertices& v : an.frames) up.push_back(pixels_to_up(v));
           a = frame_morph_animation(m, up, an.fps);
         } else {
           if (!face.empty()) {
             const FittedFace f = read_fitted_face_file(face);
             m = f.as_model(load_face_model(f.model, fdp_map));
             if (opts.texture.empty() && std::filesystem::exists(f.image)) opts.texture = f.image;
           } else {
             m = load_face_model(model, fdp_map);
           }
           const FaceAnimator animator(m);
           if (fap.empty()) {
             a = fap_morph_animation(animator, nullptr, targets == "all");
           } else {
             FapReadOptions ro;
             ro.values_x20 = x20;
             const FapStream s = read_fap_any(fap, ro);
             a = fap_morph_animation(animator, &s, targets == "all");
           }
         }
         const GltfSummary s = write_gltf(output, a, opts);
         const double seconds =
             std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
         std::printf(
             "exported %d vertices, %d triangles, %d morph targets (%d sparse), %d frames as %d "
             "keyframes -> %s "
             "(%.1f KiB, %.3f s)\n",
             s.vertices, s.triangles, s.targets, s.sparse_targets, s.frames, s.keyframes,
             output.c_str(), static_cast<double>(s.bytes) / 1024.0, seconds);
         return 0;
       }});
}

}  // namespace fapkit::cli
