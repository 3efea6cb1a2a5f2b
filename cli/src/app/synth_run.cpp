#include "fapkit/app/synth_run.h"

#include <chrono>

#include "fapkit/analysis/dynamic_model.h"
#include "fapkit/analysis/fitted_face.h"
#include "fapkit/face/animate.h"
#include "fapkit/face/json_document.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/error.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/fap/file_io.h"
#include "fapkit/fap/limits.h"
#include "fapkit/player/renderer.h"
#include "fapkit/player/sinks.h"

namespace fs = std::filesystem;

namespace fapkit {

RenderOptions synth_camera(cv::Size size, const FaceModel& model) {
  RenderOptions o;
  o.width = size.width;
  o.height = size.height;
  o.background = {0.32f, 0.34f, 0.38f};
  // Framed for the built-in face; another model is framed alike, by its own extent.
  const FaceModel& builtin = builtin_face();
  auto extent = [](const FaceModel& m) {
    const Eigen::RowVector3d lo = m.vertices.colwise().minCoeff(),
                             hi = m.vertices.colwise().maxCoeff();
    return std::pair{Eigen::Vector2d((lo.x() + hi.x()) / 2, (lo.y() + hi.y()) / 2),
                     hi.y() - lo.y()};
  };
  const auto [c0, h0] = extent(builtin);
  const auto [c1, h1] = extent(model);
  const double k = &model == &builtin ? 1 : h1 / h0;
  const Eigen::Vector2d center = c1 + k * (Eigen::Vector2d(0, -0.16) - c0);
  o.view_center = {center.x(), center.y()};
  o.view_half_height = 2.2 * k;
  return o;
}

SynthRunSummary run_synth(const SynthRunOptions& o, const Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  std::error_code ec;
  fs::create_directories(o.dir, ec);
  if (ec) throw Error("cannot create the output folder", o.dir.string());
  const auto persons = make_persons(o.synth);
  const auto sequences = plan_sequences(persons, o.synth);
  int total_frames = 0;
  for (const Sequence& s : sequences) total_frames += s.frames;

  SynthRunSummary summary;
  Dataset dataset;
  dataset.fps = o.fps;
  dataset.size = o.size;
  std::mt19937 rng(o.synth.seed + 99u);
  const FaceModel base = o.model.empty() ? builtin_face() : load_face_model(o.model.string());
  const RenderOptions camera = synth_camera(o.size, base);
  // How the truth files name the model: absolute, so that they load from anywhere.
  const std::string model_spec = o.model.empty() ? "builtin" : fs::absolute(o.model).string();
  int done = 0;
  for (const Person& p : persons) {
    const FaceModel model = person_model(base, p);
    const FaceAnimator animator(model);
    Renderer renderer(model, camera);
    renderer.set_texture(skin_texture(model, p, o.texture_size), model.uvs_top_down());
    for (const Sequence& s : sequences) {
      if (s.person != p.id) continue;
      const fs::path dir = o.dir / s.id();
      fs::create_directories(dir, ec);
      const FapStream stream = sequence_stream(s, o.fps);
      auto sink = make_png_sink(dir / "frames");
      DynamicModel truth;
      truth.model = model_spec;
      truth.person = "p" + std::to_string(p.id);
      truth.expression = s.expression;
      truth.sequence = s.id();
      truth.fps = o.fps;
      truth.image_width = o.size.width;
      truth.image_height = o.size.height;
      for (const FapFrame& f : stream.frames) {
        const Vertices shape = animator.shape(f);
        cv::Mat img = renderer.render(shape);
        add_camera_noise(img, o.noise_sigma, rng);
        sink->write(img);
        Points2 px(shape.rows(), 2);
        for (Eigen::Index v = 0; v < shape.rows(); ++v)
          px.row(v) = renderer.project(shape.row(v).transpose()).transpose();
        truth.frames.push_back(px);
        truth.lost.emplace_back(static_cast<std::size_t>(px.rows()), 0);
        if (progress) progress(++done, total_frames);
      }
      sink->close();
      write_file_atomic(dir / "truth.json", write_dynamic_model(truth, &base));
      // The true neutral placement: frame 0's positions, depth scaled like x.
      FittedFace fitted;
      fitted.model = model_spec;
      fitted.image = (dir / "frames" / "frame_00000.png").string();
      fitted.image_width = o.size.width;
      fitted.image_height = o.size.height;
      fitted.scale = o.size.height / (2 * camera.view_half_height);
      fitted.positions.resize(truth.frames[0].rows(), 3);
      fitted.positions.leftCols(2) = truth.frames[0];
      fitted.positions.col(2) = model.vertices.col(2) * fitted.scale;
      write_file_atomic(dir / "fitted_truth.json", write_fitted_face(fitted));
      dataset.items.push_back({s.id(), truth.person, s.expression, s.outlier, s.id() + "/frames",
                               s.id() + "/truth.json", s.id() + "/fitted_truth.json", ""});
      ++summary.sequences;
      summary.frames += static_cast<int>(stream.frames.size());
      summary.outliers += s.outlier;
    }
  }
  // Each expression's prototype, what the analysis should give back (intensity 1, symmetric).
  fs::create_directories(o.dir / "prototypes", ec);
  for (const std::string& e : o.synth.expressions) {
    Sequence s;
    s.expression = e;
    s.frames = o.synth.max_frames;
    FapStream p = sequence_stream(s, o.fps);
    p.name = e;
    write_fap_file(o.dir / "prototypes" / (e + ".fap"), p);
  }
  dataset.prototypes = "prototypes";
  write_dataset(o.dir / "manifest.json", dataset);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

Dataset read_dataset(const fs::path& manifest) {
  return parse_dataset(read_file(manifest), manifest.parent_path(), manifest.string());
}

Dataset parse_dataset(std::string_view text, const fs::path& root, std::string_view source) {
  const std::string src(source);
  return read_json_document(
      text, source, "fapkit.dataset", "a manifest from fapkit synth", [&](const nlohmann::json& j) {
        Dataset d;
        d.root = root;
        d.fps = j.value("fps", 25.0);
        d.prototypes = j.value("prototypes", "");
        if (j.contains("image_size"))
          d.size = {j["image_size"].at(0).get<int>(), j["image_size"].at(1).get<int>()};
        if (j.contains("image_size")) check_image_size(d.size.width, d.size.height, src);
        for (const auto& it : j.at("items")) {
          DatasetItem i;
          i.id = it.value("id", "");
          i.person = it.value("person", "");
          i.expression = it.value("expression", "");
          if (i.expression.empty()) throw Error("item '" + i.id + "' has no expression label", src);
          i.outlier = it.value("outlier", false);
          i.frames = it.value("frames", "");
          i.truth = it.value("truth", "");
          i.fitted_truth = it.value("fitted_truth", "");
          i.track = it.value("track", "");
          d.items.push_back(i);
        }
        return d;
      });
}

void write_dataset(const fs::path& manifest, const Dataset& d) {
  nlohmann::ordered_json j = json_document("fapkit.dataset");
  j["fps"] = d.fps;
  j["image_size"] = {d.size.width, d.size.height};
  if (!d.prototypes.empty()) j["prototypes"] = d.prototypes;
  auto& items = j["items"] = nlohmann::ordered_json::array();
  for (const DatasetItem& i : d.items) {
    nlohmann::ordered_json ji = {{"id", i.id},
                                 {"person", i.person},
                                 {"expression", i.expression},
                                 {"outlier", i.outlier},
                                 {"frames", i.frames},
                                 {"truth", i.truth},
                                 {"fitted_truth", i.fitted_truth}};
    if (!i.track.empty()) ji["track"] = i.track;
    items.push_back(ji);
  }
  write_file_atomic(manifest, j.dump(1) + "\n");
}

}  // namespace fapkit
