#include "fapkit/pipeline/play.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>

#include "fapkit/analysis/synthesis.h"
#include "fapkit/base/error.h"
#include "fapkit/base/output_plan.h"
#include "fapkit/converters/fap_table_io.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/fap/ops.h"
#include "fapkit/pipeline/inputs.h"
#include "fapkit/player/image_io.h"
#include "fapkit/player/play.h"

namespace fapkit::pipeline {
namespace {

std::array<float, 3> parse_colour(const std::string& s) {
  unsigned rgb = 0;
  if (s.size() == 7 && s[0] == '#' &&
      std::all_of(s.begin() + 1, s.end(), [](unsigned char c) { return std::isxdigit(c); }) &&
      std::sscanf(s.c_str() + 1, "%x", &rgb) == 1) {
    auto channel = [&](int shift) { return static_cast<float>((rgb >> shift) & 255u) / 255.f; };
    return {channel(16), channel(8), channel(0)};
  }
  throw Error("--background must be a colour #RRGGBB or an image file (got '" + s + "')");
}

// What is played: the shapes, on which model, through which UVs, at which rate.
struct Scene {
  std::vector<Vertices> shapes;
  FaceModel model;
  std::vector<Eigen::Vector2d> uv;
  double fps = 0;
  int image_width = 0, image_height = 0;  // a fitted face's photo; 0: the model's own space
  std::string photo;                      // a fitted face's photo file
  std::vector<std::string> notes;
};

FapStream read_stream(const PlayOptions& o) {
  FapReadOptions read;
  read.values_x20 = o.values_x20;
  return read_fap_any(o.fap, read);
}

// A stream on the model, in its own space.
Scene model_scene(const PlayOptions& o) {
  Scene sc;
  FapStream stream = read_stream(o);
  if (stream.frames.empty()) throw Error("the stream has no frames", o.fap);
  if (o.fps > 0 && o.fps != stream.fps) stream = resample(stream, o.fps);
  sc.fps = stream.fps;
  sc.model = o.model.load();
  const FaceAnimator animator(
      sc.model, o.animation_units ? AnimationMode::AnimationUnits : AnimationMode::Deformation);
  for (const FapFrame& f : stream.frames) sc.shapes.push_back(animator.shape(f));
  sc.uv = sc.model.uvs_top_down();
  return sc;
}

// An animation, or a stream applied to a fitted face: in its photo's pixels.
Scene face_scene(const PlayOptions& o) {
  Scene sc;
  Animation anim;
  FittedFace face;
  if (!o.anim.empty()) {
    anim = read_animation_file(o.anim);
    if (anim.frames.empty()) throw Error("the animation has no frames", o.anim);
    face = animation_face(anim);
  } else {
    face = read_fitted_face_file(o.face);
    FapStream stream = read_stream(o);
    if (o.fps > 0 && o.fps != stream.fps) stream = resample(stream, o.fps);
    anim = apply_stream(stream, load_face_model(face.model, o.model.fdp_map), face);
  }
  if (anim.frames.empty()) throw Error("the stream has no frames", o.fap);
  sc.model = face.as_model(load_face_model(anim.model, o.model.fdp_map));
  sc.image_width = face.image_width;
  sc.image_height = face.image_height;
  sc.uv = face.photo_uvs();
  sc.photo = fitted_photo(face, o.anim.empty() ? o.face : o.anim, sc.notes);
  for (const Vertices& f : anim.frames) sc.shapes.push_back(pixels_to_up(f));
  if (!o.anim.empty() && o.fps > 0 && o.fps != anim.fps) {
    char note[96];
    std::snprintf(note, sizeof note, "--fps is ignored for animations (they play at %g)", anim.fps);
    sc.notes.push_back(note);
  }
  sc.fps = anim.fps;
  return sc;
}

RenderOptions render_options(const PlayOptions& o, const Scene& sc) {
  RenderOptions ro;
  ro.width = o.width_px;
  ro.height = o.height_px;
  ro.perspective = o.perspective;
  ro.wireframe = o.wireframe;
  ro.fdp_points = o.fdp_points;
  ro.head = !o.control_mesh;
  ro.antialias = o.antialias;
  ro.folds = o.folds;
  ro.image_width = sc.image_width;
  ro.image_height = sc.image_height;
  if (!o.background.empty() && o.background[0] == '#') ro.background = parse_colour(o.background);
  return ro;
}

// The scene's texture and background on its renderer.
void dress(Renderer& renderer, const PlayOptions& o, const Scene& sc) {
  cv::Mat background, texture;
  if (!o.background.empty() && o.background[0] != '#') background = read_image(o.background);
  if (!o.texture.empty()) texture = read_image(o.texture);
  if (texture.empty() && !sc.photo.empty()) texture = read_image(sc.photo);
  if (background.empty() && o.background.empty() && !sc.photo.empty() && !texture.empty())
    background = background_without_face(texture, sc.uv, sc.model.triangles);  // its photo
  if (!background.empty()) renderer.set_background(background);
  if (!texture.empty()) {
    if (sc.uv.empty()) throw Error("the model has no UVs to map a texture with", o.model.model);
    renderer.set_texture(texture, sc.uv);
  }
}

// Unsized (0 × 0): a fitted face plays at its photo's size, its longer side at most 1920
// pixels and both sides even (as video encoders want); a model at 512 × 512.
PlayOptions sized_for(PlayOptions o, const Scene& sc) {
  if (o.width_px != 0 || o.height_px != 0) return o;
  o.width_px = o.height_px = 512;
  if (sc.image_width > 0 && sc.image_height > 0) {
    constexpr double kLongest = 1920;
    const double k = std::min(1.0, kLongest / std::max(sc.image_width, sc.image_height));
    const auto even = [&](int side) {
      return std::max(16, 2 * static_cast<int>(std::lround(side * k / 2)));
    };
    o.width_px = even(sc.image_width), o.height_px = even(sc.image_height);
  }
  return o;
}

// Many streams, one renderer: each into its own folder of frames or video in output_dir.
PlaySummary play_many(const PlayOptions& o, const Progress& progress) {
  if (!o.fap.empty() || !o.anim.empty() || !o.contact_sheet.empty())
    throw Error("with several inputs and --output-dir, give no --fap, --anim or --contact-sheet");
  const std::vector<std::string> inputs = expand_inputs(o.inputs, {".fap", ".csv", ".json"});
  std::vector<std::string> outputs = outputs_in(o.output_dir, inputs, o.to);
  if (o.to == "png")
    for (std::string& out : outputs) out = std::filesystem::path(out).replace_extension().string();
  make_output_folder(o.output_dir);
  PlaySummary summary;
  summary.sink = o.output_dir;
  std::unique_ptr<Renderer> renderer;
  PlayOptions sized = o;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    PlayOptions one = o;
    one.fap = inputs[i];
    // A bad input is reported and skipped, and leaves nothing; the others play.
    try {
      const Scene sc = one.face.empty() ? model_scene(one) : face_scene(one);
      if (!renderer) {  // the same model, texture, background and size for every stream
        sized = sized_for(o, sc);
        renderer = std::make_unique<Renderer>(sc.model, render_options(sized, sc));
        dress(*renderer, sized, sc);
      }
      auto sink = make_sink(outputs[i], sc.fps, {sized.width_px, sized.height_px});
      const fapkit::PlaySummary s = play_shapes(sc.shapes, *renderer, *sink, {});
      summary.files.push_back({inputs[i], outputs[i], s.frames, {}});
      summary.frames += s.frames;
      summary.seconds += s.seconds;
      summary.fps = sc.fps;
    } catch (const Error& e) {
      std::error_code ec;
      std::filesystem::remove_all(outputs[i], ec);
      summary.files.push_back({inputs[i], outputs[i], 0, e.what()});
      ++summary.failed;
    }
    if (progress) progress(static_cast<int>(i) + 1, static_cast<int>(inputs.size()));
  }
  summary.render_fps = summary.seconds > 0 ? summary.frames / summary.seconds : 0;
  return summary;
}

// A fitted face's contact sheet shows the face, not the photo around it: each cell cut to a
// square 1.5 × the face's extent over the stream (the control mesh's; the head's skull and
// neck reach past it), about its centre, within the frame. A model's plays fill their
// frame already: the whole frame.
cv::Rect sheet_crop(const Scene& sc, const PlayOptions& o) {
  if (sc.image_width <= 0 || sc.image_height <= 0 || sc.shapes.empty()) return {};
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  for (const Vertices& v : sc.shapes)
    for (Eigen::Index i = 0; i < v.rows(); ++i) {
      const Eigen::Vector2d p(v(i, 0), -v(i, 1));  // up → pixels
      lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    }
  const double k = static_cast<double>(o.width_px) / sc.image_width;
  const Eigen::Vector2d c = k * (lo + hi) / 2;
  const double side = std::min({1.5 * k * (hi - lo).maxCoeff(), static_cast<double>(o.width_px),
                                static_cast<double>(o.height_px)});
  if (!(side >= 16)) return {};
  const int s = static_cast<int>(side);
  const int x = std::clamp(static_cast<int>(std::lround(c.x() - side / 2)), 0, o.width_px - s);
  const int y = std::clamp(static_cast<int>(std::lround(c.y() - side / 2)), 0, o.height_px - s);
  return {x, y, s, s};
}

}  // namespace

PlaySummary run_play(const PlayOptions& options, const Progress& progress) {
  constexpr int kMinSidePx = 16, kMaxSidePx = 8192;
  const bool sized = options.width_px != 0 || options.height_px != 0;
  if (sized && (options.width_px < kMinSidePx || options.height_px < kMinSidePx ||
                options.width_px > kMaxSidePx || options.height_px > kMaxSidePx))
    throw Error("--size must be WIDTHxHEIGHT, each 16..8192 (got '" +
                std::to_string(options.width_px) + "x" + std::to_string(options.height_px) + "')");
  if (!options.contact_sheet.empty()) check_image_path(options.contact_sheet, "--contact-sheet");
  if (!options.output_dir.empty()) return play_many(options, progress);
  if (options.fap.empty() == options.anim.empty())
    throw Error("give either --fap X.fap or --anim anim.json");
  const Scene sc =
      options.anim.empty() && options.face.empty() ? model_scene(options) : face_scene(options);
  const PlayOptions o = sized_for(options, sc);
  Renderer renderer(sc.model, render_options(o, sc));
  dress(renderer, o, sc);
  const int n = static_cast<int>(sc.shapes.size());
  fapkit::PlayOptions po;
  constexpr int kSheetThumbnails = 24;
  if (!o.contact_sheet.empty())
    po.contact_every =
        o.every > 0 ? o.every : std::max(1, (n + kSheetThumbnails - 1) / kSheetThumbnails);
  auto sink = make_sink(o.output, sc.fps, {o.width_px, o.height_px});
  const fapkit::PlaySummary s = play_shapes(sc.shapes, renderer, *sink, po, progress);
  if (!o.contact_sheet.empty()) {
    std::vector<cv::Mat> cells = s.kept;
    if (const cv::Rect crop = sheet_crop(sc, o); crop.area() > 0)
      for (cv::Mat& c : cells) c = c(crop);
    write_image(o.contact_sheet, contact_sheet(cells, s.kept_numbers));
  }
  return {s.frames, sc.fps, sink->description(), s.seconds, s.fps_achieved, sc.notes, {}};
}

}  // namespace fapkit::pipeline
