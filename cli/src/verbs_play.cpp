// fapkit play — a FAP stream to PNG frames or video, headless.
#include <cstdio>
#include <memory>

#include "cli.h"
#include "fapkit/base/error.h"
#include "media.h"
#include "progress.h"

namespace fapkit::cli {

void take_stream_inputs(std::vector<std::string>& inputs, std::string& fap, const std::string& anim,
                        const std::string& output, const std::string& output_dir) {
  if (output.empty() == output_dir.empty())
    throw Error("give -o OUTPUT, or inputs and --output-dir DIR");
  // One stream named without --fap and written to -o: the stream to play.
  if (inputs.size() == 1 && output_dir.empty() && fap.empty() && anim.empty())
    fap = inputs.front(), inputs.clear();
  if (!inputs.empty() && output_dir.empty())
    throw Error(inputs.size() > 1 ? std::to_string(inputs.size()) +
                                        " inputs: -o takes one; several go with --output-dir DIR"
                                  : "an input and --fap or --anim: give one stream to -o");
}

void add_play_verbs(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd =
      app.add_subcommand("play", "Play a FAP stream headlessly to PNG frames or a video (OSMesa)");
  struct Args {
    pipeline::PlayOptions o;
    std::string size, camera = "ortho";
  };
  auto a = std::make_shared<Args>();
  pipeline::PlayOptions& flags = a->o;
  auto* fap_opt = cmd->add_option("--fap", flags.fap, "the .fap (or .csv/.json) stream to play");
  auto* anim_opt = cmd->add_option("--anim", flags.anim, "an animation from fapkit apply or clone");
  fap_opt->excludes(anim_opt);
  cmd->add_option("--face", flags.face,
                  "a fitted face (fapkit fit): play the stream on it, over its photo");
  add_model_flags(cmd, flags.model);
  cmd->add_option("--texture", flags.texture,
                  "photo that textures the face (through the model's UVs)");
  cmd->add_option("--background", flags.background, "background colour #RRGGBB or image");
  cmd->add_option("--size", a->size,
                  "output size WIDTHxHEIGHT (default: a --face's photo size, its longer side at "
                  "most 1920; else 512x512)");
  cmd->add_option("--fps", flags.fps, "output frame rate (default: the stream's)")
      ->check(within(0.01, 1000));
  cmd->add_option("--camera", a->camera, "ortho or persp")->capture_default_str();
  cmd->add_flag("--wireframe", flags.wireframe, "draw the mesh edges over the face");
  cmd->add_flag("--fdp-points", flags.fdp_points, "draw the FDP points");
  cmd->add_flag("--control-mesh", flags.control_mesh,
                "draw the model's control mesh as it is (the paper's look) instead of the full "
                "head (refined face, skull, eyes, teeth, tongue)");
  cmd->add_flag("!--no-folds", flags.folds,
                "no darkening where an expression compresses the skin (the full head's folds)");
  cmd->add_flag("!--no-antialias", flags.antialias,
                "no multisampling: hard edges, about 2.5x the frames per second");
  cmd->add_flag("--units", flags.animation_units,
                "use the model's own animation units (Candide-3) instead of the deformation");
  cmd->add_flag("--x20", flags.values_x20, "divide the .fap values by 20 (one 2.0 writer)");
  cmd->add_option(
      "--contact-sheet", flags.contact_sheet,
      "also write a contact sheet PNG of every k-th frame (on a --face: each cut to the face)");
  cmd->add_option("--every", flags.every,
                  "contact sheet: every k-th frame (default: 24 thumbnails in all)")
      ->check(within(1, 1e6));
  auto* out = cmd->add_option("-o,--output", flags.output,
                              "a folder (frame_%05d.png) or a .mp4/.avi/.mkv video");
  cmd->add_option("inputs", flags.inputs,
                  "streams to play (.fap/.csv/.json): one with -o, as --fap; several, or folders "
                  "of them, with --output-dir");
  auto* dir = cmd->add_option("--output-dir", flags.output_dir,
                              "play every input into this folder: <stem>/frame_%05d.png or "
                              "<stem>.<to> each, with one renderer");
  out->excludes(dir);
  cmd->add_option("--to", flags.to, "with --output-dir: png (frame folders), mp4, mkv or avi")
      ->check(CLI::IsMember({"png", "mp4", "mkv", "avi"}))
      ->capture_default_str();
  verbs.push_back(
      {cmd, [a] {
         pipeline::PlayOptions o = a->o;
         take_stream_inputs(o.inputs, o.fap, o.anim, o.output, o.output_dir);
         if (a->size.empty())
           o.width_px = o.height_px = 0;  // the photo's, or 512 x 512
         else
           parse_size(a->size, "--size", 16, 8192, o.width_px, o.height_px);
         if (a->camera != "ortho" && a->camera != "persp")
           throw Error("--camera must be ortho or persp");
         o.perspective = a->camera == "persp";
         ProgressBar bar("play");
         const pipeline::PlaySummary s = play_verb()(o, std::ref(bar));
         for (const std::string& n : s.notes) std::fprintf(stderr, "play: note: %s\n", n.c_str());
         for (const pipeline::PlayedFile& f : s.files)
           if (f.error.empty())
             std::printf("%s -> %s (%d frames)\n", f.input.c_str(), f.output.c_str(), f.frames);
           else
             std::fprintf(stderr, "fapkit play: error: %s\n", f.error.c_str());
         std::printf("played %d frames at %.4g fps to %s in %.2f s (%.1f frames/s rendered)\n",
                     s.frames, s.fps, s.sink.c_str(), s.seconds, s.render_fps);
         return s.failed ? 2 : 0;
       }});
}

}  // namespace fapkit::cli
