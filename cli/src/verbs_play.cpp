// fapkit play — a FAP stream to PNG frames or video, headless.
#include <cstdio>

#include "cli.h"
#include "fapkit/analysis/image_io.h"
#include "fapkit/analysis/synthesis.h"
#include "fapkit/converters/fap_table_io.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/error.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/fap/ops.h"
#include "fapkit/player/play.h"
#include "progress.h"

namespace fapkit::cli {
namespace {

struct PlayArgs {
  std::string fap, anim, face, model = "builtin", fdp_map, texture, background, size = "512x512",
                               output;
  std::string contact_sheet, camera = "ortho";
  double fps = 0;
  int every = 0;
  bool wireframe = false, fdp_points = false, units = false, x20 = false;
};

cv::Size parse_size(const std::string& s) {
  int w = 0, h = 0;
  char x = 0;
  if (std::sscanf(s.c_str(), "%d%c%d", &w, &x, &h) != 3 || x != 'x' || w < 16 || h < 16 ||
      w > 8192 || h > 8192)
    throw Error("--size must be WIDTHxHEIGHT, each 16..8192 (got '" + s + "')");
  return {w, h};
}

std::array<float, 3> parse_colour(const std::string& s) {
  unsigned rgb = 0;
  if (s.size() == 7 && s[0] == '#' && std::sscanf(s.c_str() + 1, "%x", &rgb) == 1) {
    auto channel = [&](int shift) { return static_cast<float>((rgb >> shift) & 255u) / 255.f; };
    return {channel(16), channel(8), channel(0)};
  }
  throw Error("--background must be a colour #RRGGBB or an image file (got '" + s + "')");
}

}  // namespace

void add_play_verbs(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd =
      app.add_subcommand("play", "Play a FAP stream headlessly to PNG frames or a video (OSMesa)");
  static PlayArgs a;
  auto* fap_opt = cmd->add_option("--fap", a.fap, "the .fap (or .csv/.json) stream to play");
  auto* anim_opt = cmd->add_option("--anim", a.anim, "an animation from fapkit apply or clone");
  fap_opt->excludes(anim_opt);
  cmd->add_option("--face", a.face,
                  "a fitted face (fapkit fit): play the stream on it, over its photo");
  cmd->add_option("--model", a.model, "builtin, a fapkit .json model, or a Candide-3 .wfm")
      ->capture_default_str();
  cmd->add_option("--fdp-map", a.fdp_map,
                  "FDP map TSV for a .wfm (default: <stem>_fdp.tsv beside it)");
  cmd->add_option("--texture", a.texture, "photo that textures the face (through the model's UVs)");
  cmd->add_option("--background", a.background, "background colour #RRGGBB or image");
  cmd->add_option("--size", a.size, "output size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--fps", a.fps, "output frame rate (default: the stream's)");
  cmd->add_option("--camera", a.camera, "ortho or persp")->capture_default_str();
  cmd->add_flag("--wireframe", a.wireframe, "draw the mesh edges over the face");
  cmd->add_flag("--fdp-points", a.fdp_points, "draw the FDP points");
  cmd->add_flag("--units", a.units,
                "use the model's own animation units (Candide-3) instead of the deformation");
  cmd->add_flag("--x20", a.x20, "divide the .fap values by 20 (one 2.0 writer)");
  cmd->add_option("--contact-sheet", a.contact_sheet,
                  "also write a contact sheet PNG of every k-th frame");
  cmd->add_option("--every", a.every,
                  "contact sheet: every k-th frame (default: 24 thumbnails in all)");
  cmd->add_option("-o,--output", a.output, "a folder (frame_%05d.png) or a .mp4/.avi/.mkv video")
      ->required();
  verbs.push_back(
      {cmd, [] {
         const cv::Size size = parse_size(a.size);
         if (a.camera != "ortho" && a.camera != "persp")
           throw Error("--camera must be ortho or persp");
         if (a.fap.empty() == a.anim.empty())
           throw Error("give either --fap X.fap or --anim anim.json");
         RenderOptions ro2;
         ro2.width = size.width;
         ro2.height = size.height;
         ro2.perspective = a.camera == "persp";
         ro2.wireframe = a.wireframe;
         ro2.fdp_points = a.fdp_points;
         cv::Mat background, texture;
         if (!a.background.empty()) {
           if (a.background[0] == '#')
             ro2.background = parse_colour(a.background);
           else
             background = read_image(a.background);
         }
         if (!a.texture.empty()) texture = read_image(a.texture);

         // Either the model in its own space, or a fitted face in its photo's pixels.
         std::vector<Vertices> shapes;
         FaceModel model;
         std::vector<Eigen::Vector2d> uv;
         double fps = a.fps;
         if (a.anim.empty() && a.face.empty()) {
           FapReadOptions ro;
           ro.values_x20 = a.x20;
           FapStream stream = read_fap_any(a.fap, ro);
           if (stream.frames.empty()) throw Error("the stream has no frames", a.fap);
           if (fps > 0 && fps != stream.fps) stream = resample(stream, fps);
           fps = stream.fps;
           model = load_face_model(a.model, a.fdp_map);
           const FaceAnimator animator(
               model, a.units ? AnimationMode::AnimationUnits : AnimationMode::Deformation);
           for (const FapFrame& f : stream.frames) shapes.push_back(animator.shape(f));
           uv = model.uvs_top_down();
         } else {
           Animation anim;
           FittedFace face;
           if (!a.anim.empty()) {
             anim = read_animation_file(a.anim);
             if (anim.frames.empty()) throw Error("the animation has no frames", a.anim);
             face = animation_face(anim);
           } else {
             face = read_fitted_face_file(a.face);
             FapReadOptions ro;
             ro.values_x20 = a.x20;
             const FapStream stream = read_fap_any(a.fap, ro);
             anim = apply_stream(stream, load_face_model(face.model, a.fdp_map), face);
           }
           if (anim.frames.empty()) throw Error("the stream has no frames", a.fap);
           model = face.as_model(load_face_model(anim.model, a.fdp_map));
           ro2.image_width = face.image_width;
           ro2.image_height = face.image_height;
           uv = face.photo_uvs();
           if (texture.empty() && !face.image.empty() && std::filesystem::exists(face.image))
             texture = read_image(face.image);
           if (background.empty() && a.background.empty() && !texture.empty()) background = texture;
           for (const Vertices& f : anim.frames) shapes.push_back(pixels_to_up(f));
           if (fps > 0 && fps != anim.fps)
             std::fprintf(stderr, "play: note: --fps is ignored for animations (they play at %g)\n",
                          anim.fps);
           fps = anim.fps;
         }
         Renderer renderer(model, ro2);
         if (!background.empty()) renderer.set_background(background);
         if (!texture.empty()) {
           if (uv.empty()) throw Error("the model has no UVs to map a texture with", a.model);
           renderer.set_texture(texture, uv);
         }
         const int n = static_cast<int>(shapes.size());
         PlayOptions po;
         if (!a.contact_sheet.empty())
           po.contact_every = a.every > 0 ? a.every : std::max(1, (n + 23) / 24);
         auto sink = make_sink(a.output, fps, size);
         ProgressBar bar("play");
         const PlaySummary s = play_shapes(shapes, renderer, *sink, po, std::ref(bar));
         if (!a.contact_sheet.empty())
           write_image(a.contact_sheet, contact_sheet(s.kept, s.kept_numbers));
         std::printf("played %d frames at %.4g fps to %s in %.2f s (%.1f frames/s rendered)\n",
                     s.frames, fps, sink->description().c_str(), s.seconds, s.fps_achieved);
         return 0;
       }});
}

}  // namespace fapkit::cli
