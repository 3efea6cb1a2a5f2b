// fapkit export — glTF/GLB for Blender, three.js and game engines.
#include <cstdio>
#include <memory>

#include "cli.h"
#include "fapkit/base/error.h"
#include "fapkit/pipeline/export.h"

namespace fapkit::cli {

namespace {

int print_exports(const pipeline::ExportOptions& o, const pipeline::ExportSummary& s) {
  for (const pipeline::ExportedFile& f : s.files)
    if (f.error.empty())
      std::printf("%s -> %s (%d frames as %d keyframes, %.1f KiB)\n", f.input.c_str(),
                  f.output.c_str(), f.gltf.frames, f.gltf.keyframes,
                  static_cast<double>(f.gltf.bytes) / 1024.0);
    else
      std::fprintf(stderr, "fapkit export: error: %s\n", f.error.c_str());
  std::printf("exported %zu of %zu streams -> %s (%.3f s)\n", s.files.size() - s.failed,
              s.files.size(), o.output_dir.c_str(), s.seconds);
  return s.failed ? 2 : 0;
}

}  // namespace

void add_export_verbs(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd = app.add_subcommand(
      "export", "Export a face (static, or animated by a .fap or an animation) as .glb/.gltf");
  struct Args {
    pipeline::ExportOptions o;
    std::string targets = "used";
  };
  auto a = std::make_shared<Args>();
  pipeline::ExportOptions& flags = a->o;
  auto* fap_opt = cmd->add_option(
      "--fap", flags.fap, "a .fap (or .csv/.json) stream: morph targets + weight animation");
  auto* anim_opt = cmd->add_option(
      "--anim", flags.anim, "an animation from fapkit apply or clone (one target per frame)");
  fap_opt->excludes(anim_opt);
  add_model_flags(cmd, flags.model);
  cmd->add_option("--face", flags.face, "a fitted face: its neutral shape and photo");
  cmd->add_option("--texture", flags.gltf.texture,
                  "PNG or JPEG texture (default: the fitted face's photo)");
  cmd->add_flag("--bake", flags.gltf.bake, "one keyframe per frame (default: keyframe reduction)");
  cmd->add_option("--tolerance", flags.gltf.tolerance,
                  "keyframe reduction tolerance, in weight units")
      ->check(within(0, 1))
      ->capture_default_str();
  cmd->add_option(
         "--targets", a->targets,
         "used (the stream's FAP directions), all, or arkit (the 52 ARKit shapes, by their names)")
      ->capture_default_str();
  cmd->add_flag("--x20", flags.values_x20, "divide the .fap values by 20 (one 2.0 writer)");
  cmd->add_flag("--control-mesh", flags.control_mesh,
                "export the model's control mesh, not the full head (skull, eyes, teeth, "
                "tongue; exported when there is no photo texture)");
  auto* out = cmd->add_option("-o,--output", flags.output, "output .glb or .gltf");
  cmd->add_option("inputs", flags.inputs,
                  "streams to export (.fap/.csv/.json): one with -o, as --fap; several, or folders "
                  "of them, with --output-dir");
  auto* dir = cmd->add_option("--output-dir", flags.output_dir,
                              "export every input on the one model into this folder (<stem>.<to>)");
  out->excludes(dir);
  cmd->add_option("--to", flags.to, "with --output-dir: glb or gltf")
      ->check(CLI::IsMember({"glb", "gltf"}))
      ->capture_default_str();
  cmd->add_option("-j,--jobs", flags.jobs, "with --output-dir: inputs exported at once")
      ->check(within(1, 256))
      ->capture_default_str();
  verbs.push_back(
      {cmd, [a] {
         if (a->targets != "used" && a->targets != "all" && a->targets != "arkit")
           throw Error("--targets must be used, all or arkit");
         pipeline::ExportOptions o = a->o;
         take_stream_inputs(o.inputs, o.fap, o.anim, o.output, o.output_dir);
         o.all_targets = a->targets == "all";
         o.arkit_targets = a->targets == "arkit";
         const pipeline::ExportSummary s = pipeline::run_export(o);
         for (const std::string& n : s.notes) std::fprintf(stderr, "export: note: %s\n", n.c_str());
         if (!o.output_dir.empty()) return print_exports(o, s);
         const GltfSummary& g = s.gltf;
         std::printf(
             "exported %d vertices, %d triangles, %d morph targets (%d sparse), %d frames as %d "
             "keyframes -> %s (%.1f KiB, %.3f s)\n",
             g.vertices, g.triangles, g.targets, g.sparse_targets, g.frames, g.keyframes,
             o.output.c_str(), static_cast<double>(g.bytes) / 1024.0, s.seconds);
         return 0;
       }});
}

}  // namespace fapkit::cli
