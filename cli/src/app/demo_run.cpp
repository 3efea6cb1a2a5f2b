#include "fapkit/app/demo_run.h"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "fapkit/analysis/fit.h"
#include "fapkit/analysis/roundtrip.h"
#include "fapkit/analysis/synthesis.h"
#include "fapkit/analysis/track.h"
#include "fapkit/app/analyze_run.h"
#include "fapkit/app/synth_run.h"
#include "fapkit/converters/gltf.h"
#include "fapkit/face/animate.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/error.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/fap/file_io.h"
#include "fapkit/player/play.h"

namespace fs = std::filesystem;

namespace fapkit {
namespace {

using Clock = std::chrono::steady_clock;

// The points a person would click (paper §2: 5–8 correspondences), with noise.
std::vector<Correspondence> noisy_clicks(const FaceModel& m, const Points2& truth,
                                         std::mt19937& rng, double sigma) {
  std::normal_distribution<double> g(0, sigma);
  std::vector<Correspondence> out;
  for (const char* n : {"3.5", "3.6", "9.15", "2.1", "8.3", "8.4", "4.1", "4.2"}) {
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    for (int v : m.fdp.at(n)) p += truth.row(v).transpose();
    p /= static_cast<double>(m.fdp.at(n).size());
    out.push_back({n, -1, p + Eigen::Vector2d(g(rng), g(rng))});
  }
  return out;
}

// Fit a sequence's neutral frame from noisy clicks on its true FDP points (`truth_model`
// names them; the fit is of `base`) and write it as <seq>/fitted.json.
FittedFace fit_sequence(const fs::path& seq, const DynamicModel& truth,
                        const FaceModel& truth_model, const FaceModel& base, cv::Size size,
                        std::mt19937& rng) {
  FittedFace face = fit_face(base, noisy_clicks(truth_model, truth.frames[0], rng, 1.0), size);
  face.image = (seq / "frames" / "frame_00000.png").string();
  write_file_atomic(seq / "fitted.json", write_fitted_face(face));
  return face;
}

// Track a sequence from its fit and write the track as <seq>/<name>.
DynamicModel track_sequence(const fs::path& seq, const DatasetItem& item, const FaceModel& base,
                            const FittedFace& face, const TrackOptions& options,
                            const std::string& name, TrackSummary* summary) {
  FrameSource frames((seq / "frames").string());
  DynamicModel tracked = track(frames, base, face, options, summary);
  tracked.sequence = item.id;
  tracked.person = item.person;
  tracked.expression = item.expression;
  write_file_atomic(seq / name, write_dynamic_model(tracked, &base));
  return tracked;
}

// The guard population: made and rendered with another model, fitted and tracked with
// the built-in one (model-based), analysed into OUT/analysis_guard.
std::vector<GuardRoundTrip> guard_round_trip(const DemoOptions& o, SynthRunOptions so,
                                             const StageProgress& progress) {
  std::mt19937 rng(o.seed + 17);
  so.dir = o.out / "dataset_guard";
  so.model = o.guard_model;
  run_synth(so, [&](int d, int t) {
    if (progress) progress("guard: synth", d, t);
  });
  const FaceModel truth_model = load_face_model(o.guard_model.string());
  const FaceModel& base = builtin_face();
  // What the analysis gives on the true node positions (encoded with the guard's model):
  // the most the tracks can reach.
  AnalyzeRunOptions ao;
  ao.manifest = so.dir / "manifest.json";
  ao.out = o.out / "analysis_guard_truth";
  const AnalyzeRunSummary from_truth = run_analyze(ao);
  Dataset d = read_dataset(so.dir / "manifest.json");
  int done = 0;
  for (DatasetItem& item : d.items) {
    const fs::path seq = d.root / item.id;
    const DynamicModel truth = read_dynamic_model_file(seq / "truth.json");
    const FittedFace face = fit_sequence(seq, truth, truth_model, base, so.size, rng);
    track_sequence(seq, item, base, face, TrackOptions{}, "track.json", nullptr);
    item.track = item.id + "/track.json";
    if (progress) progress("guard: fit + track", ++done, static_cast<int>(d.items.size()));
  }
  write_dataset(so.dir / "manifest.json", d);
  ao.out = o.out / "analysis_guard";
  const AnalyzeRunSummary tracked = run_analyze(ao);
  std::vector<GuardRoundTrip> out;
  for (std::size_t i = 0; i < tracked.expressions.size(); ++i) {
    const ExpressionResult &r = tracked.expressions[i], &t = from_truth.expressions[i];
    out.push_back({r.analysis.expression, r.round_trip.mean_relative_error, r.round_trip.flipped,
                   t.round_trip.mean_relative_error, t.round_trip.flipped});
  }
  return out;
}

// A round-trip table row: expression, then two (error, flipped) pairs.
std::string round_trip_row(const std::string& expression, double error_a, int flipped_a,
                           double error_b, int flipped_b) {
  char row[512];
  std::snprintf(row, sizeof row,
                "<tr><td style=\"text-align:left\">%s</td><td>%.0f %%</td><td>%d</td><td>%.0f "
                "%%</td><td>%d</td></tr>\n",
                expression.c_str(), 100 * error_a, flipped_a, 100 * error_b, flipped_b);
  return row;
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else
      o += c;
  }
  return o;
}

}  // namespace

DemoSummary run_demo(const DemoOptions& o, const StageProgress& progress) {
  const auto start = Clock::now();
  DemoSummary summary;
  auto stage_start = Clock::now();
  auto finish_stage = [&](const std::string& name) {
    summary.stages.push_back(
        {name, std::chrono::duration<double>(Clock::now() - stage_start).count()});
    stage_start = Clock::now();
  };
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) throw Error("cannot create the output folder", o.out.string());
  const FaceModel& base = builtin_face();

  // 1. The population.
  SynthRunOptions so;
  so.dir = o.out / "dataset";
  so.synth.persons = o.quick ? 4 : o.persons;
  so.synth.seed = o.seed;
  if (o.quick) {
    so.size = {320, 240};
    so.synth.min_frames = 10;
    so.synth.max_frames = 14;
    so.texture_size = 256;
  }
  const SynthRunSummary synth = run_synth(so, [&](int d, int t) {
    if (progress) progress("synth", d, t);
  });
  summary.sequences = synth.sequences;
  summary.frames = synth.frames;
  finish_stage("synth: " + std::to_string(synth.sequences) + " sequences, " +
               std::to_string(synth.frames) + " frames");

  // 2. Fit and track every sequence, with the model-based tracker and with the paper's
  // KLT + deformation beside it.
  Dataset d = read_dataset(so.dir / "manifest.json");
  Dataset d_klt = d;
  std::mt19937 rng(o.seed + 5);
  std::vector<std::vector<double>> err_model, err_klt;
  std::map<std::string, std::vector<double>> followed_model, followed_klt;  // per FDP point
  double track_seconds_model = 0, track_seconds_klt = 0;
  int tracked_frames = 0;
  int done = 0;
  TrackOptions klt;
  klt.method = TrackMethod::Klt;
  for (std::size_t i = 0; i < d.items.size(); ++i) {
    DatasetItem& item = d.items[i];
    const fs::path seq = d.root / item.id;
    const DynamicModel truth = read_dynamic_model_file(seq / "truth.json");
    const FittedFace face = fit_sequence(seq, truth, base, base, so.size, rng);
    for (const bool model_based : {true, false}) {
      TrackSummary ts;
      const std::string name = model_based ? "track.json" : "track_klt.json";
      const DynamicModel tracked =
          track_sequence(seq, item, base, face, model_based ? TrackOptions{} : klt, name, &ts);
      (model_based ? item.track : d_klt.items[i].track) = item.id + "/" + name;
      (model_based ? err_model : err_klt).push_back(tracking_error(tracked, truth));
      for (const PointMotion& p : followed_motion(tracked, truth, base))
        (model_based ? followed_model : followed_klt)[p.fdp].push_back(p.followed);
      (model_based ? track_seconds_model : track_seconds_klt) += ts.track_seconds;
      if (model_based) tracked_frames += ts.frames - 1;
    }
    if (progress) progress("fit + track", ++done, static_cast<int>(d.items.size()));
  }
  write_dataset(so.dir / "manifest.json", d);
  write_dataset(so.dir / "manifest_klt.json", d_klt);
  summary.track_fps_model = tracked_frames / std::max(track_seconds_model, 1e-9);
  summary.track_fps_klt = tracked_frames / std::max(track_seconds_klt, 1e-9);
  // Mean error per frame index over the sequences that reach it (Fig. 3).
  auto mean_per_frame = [](const std::vector<std::vector<double>>& e) {
    std::size_t longest = 0;
    for (const auto& s : e) longest = std::max(longest, s.size());
    std::vector<double> m(longest, 0);
    for (std::size_t f = 0; f < longest; ++f) {
      int n = 0;
      for (const auto& s : e)
        if (f < s.size()) m[f] += s[f], ++n;
      m[f] /= std::max(1, n);
    }
    return m;
  };
  for (std::size_t i = 0; i < err_model.size(); ++i) {
    summary.mean_error_model += err_model[i].back() / static_cast<double>(err_model.size());
    summary.mean_error_klt += err_klt[i].back() / static_cast<double>(err_klt.size());
  }
  write_image(o.out / "tracking_error.png",
              plot_series({mean_per_frame(err_model), mean_per_frame(err_klt)},
                          {"model-based", "KLT + deformation"},
                          "Tracking error, eq. (1), mean over " + std::to_string(err_model.size()) +
                              " sequences",
                          "pixels"));

  for (const auto& [fdp, v] : followed_model) {
    const auto k = followed_klt.find(fdp);
    summary.motion.push_back({fdp, static_cast<int>(v.size()), median_of(v),
                              k == followed_klt.end() ? 0.0 : median_of(k->second)});
  }
  std::sort(
      summary.motion.begin(), summary.motion.end(),
      [](const DemoMotion& a, const DemoMotion& b) { return a.followed_model < b.followed_model; });
  finish_stage("fit + track: " + std::to_string(d.items.size()) +
               " sequences, twice (model-based and KLT + deformation)");

  // 3. Analysis, of both sets of tracks.
  AnalyzeRunOptions ao;
  ao.manifest = so.dir / "manifest.json";
  ao.out = o.out / "analysis";
  const AnalyzeRunSummary analysis = run_analyze(ao, [&](int dd, int t) {
    if (progress) progress("analyze", dd, t);
  });
  AnalyzeRunOptions ao_klt = ao;
  ao_klt.manifest = so.dir / "manifest_klt.json";
  ao_klt.out = o.out / "analysis_klt";
  const AnalyzeRunSummary analysis_klt = run_analyze(ao_klt);
  for (std::size_t i = 0; i < analysis.expressions.size(); ++i) {
    const ExpressionResult& r = analysis.expressions[i];
    const ExpressionResult& k = analysis_klt.expressions[i];
    summary.round_trip.push_back({r.analysis.expression, r.round_trip.mean_relative_error,
                                  r.round_trip.flipped, k.round_trip.mean_relative_error,
                                  k.round_trip.flipped});
  }
  finish_stage("analyze: " + std::to_string(analysis.models) + " models, " +
               std::to_string(analysis.expressions.size()) + " classes, for each tracker");
  if (!o.guard_model.empty()) {
    summary.guard_round_trip = guard_round_trip(o, so, progress);
    finish_stage("guard: a population of " + o.guard_model.filename().string() +
                 ", tracked with the built-in model");
  }

  // 4. A target face outside the population: render its photo, fit it from clicks.
  Person stranger = make_persons({.persons = 1, .seed = o.seed + 1000})[0];
  stranger.id = 99;
  const FaceModel stranger_model = person_model(base, stranger);
  Renderer photographer(stranger_model, synth_camera(so.size));
  photographer.set_texture(skin_texture(stranger_model, stranger, so.texture_size),
                           stranger_model.uvs_top_down());
  const cv::Mat photo = photographer.render(stranger_model.vertices);
  const fs::path target_dir = o.out / "target";
  fs::create_directories(target_dir, ec);
  write_image(target_dir / "photo.png", photo);
  Points2 truth_px(stranger_model.vertex_count(), 2);
  for (int v = 0; v < stranger_model.vertex_count(); ++v)
    truth_px.row(v) = photographer.project(stranger_model.vertices.row(v).transpose()).transpose();
  FittedFace target = fit_face(base, noisy_clicks(base, truth_px, rng, 1.0), photo.size());
  target.image = (target_dir / "photo.png").string();
  write_file_atomic(target_dir / "fitted.json", write_fitted_face(target));
  write_image(target_dir / "fitted_overlay.png",
              draw_wireframe(photo, base, target.positions.leftCols(2)));
  const FaceModel target_model = target.as_model(base);
  finish_stage("target: photo and fit");

  // Apply and play each representative expression; 5. export.
  RenderOptions ro;
  ro.width = o.quick ? 320 : 512;
  ro.height = o.quick ? 240 : 384;
  ro.image_width = target.image_width;
  ro.image_height = target.image_height;
  {  // Frame the face: its bounding box with a margin, in y-up pixels.
    const Eigen::RowVector3d lo = target_model.vertices.colwise().minCoeff(),
                             hi = target_model.vertices.colwise().maxCoeff();
    ro.view_center = {(lo.x() + hi.x()) / 2, (lo.y() + hi.y()) / 2};
    ro.view_half_height = 0.6 * std::max(hi.y() - lo.y(), (hi.x() - lo.x()) * ro.height / ro.width);
  }
  Renderer renderer(target_model, ro);
  renderer.set_texture(photo, target.photo_uvs());
  renderer.set_background(photo);
  const FaceAnimator animator(target_model);
  done = 0;
  for (const ExpressionResult& r : analysis.expressions) {
    const std::string e = r.analysis.expression;
    const FapStream stream = read_fap_file(r.fap);
    const Animation anim = apply_stream(stream, base, target);
    write_file_atomic(target_dir / (e + "_anim.json"), write_animation(anim));
    std::vector<Vertices> shapes;
    for (const Vertices& f : anim.frames) shapes.push_back(pixels_to_up(f));
    PlayOptions po;
    po.contact_every = std::max(1, static_cast<int>(shapes.size()) / 12);
    auto frames_sink = make_png_sink(target_dir / (e + "_frames"));
    const PlaySummary ps = play_shapes(shapes, renderer, *frames_sink, po);
    write_image(target_dir / (e + "_sheet.png"), contact_sheet(ps.kept, ps.kept_numbers, 6, 160));
    auto video = make_video_sink(target_dir / (e + ".mp4"), stream.fps, {ro.width, ro.height});
    play_shapes(shapes, renderer, *video, {});
    summary.videos.push_back(target_dir / (e + ".mp4"));
    GltfOptions go;
    go.texture = target.image;
    write_gltf(target_dir / (e + ".glb"), fap_morph_animation(animator, &stream), go);
    summary.glbs.push_back(target_dir / (e + ".glb"));
    summary.faps.push_back(r.fap);
    if (progress)
      progress("apply + play + export", ++done, static_cast<int>(analysis.expressions.size()));
  }
  finish_stage("apply, play (PNG, video, contact sheet) and export (.glb) for " +
               std::to_string(analysis.expressions.size()) + " expressions");

  // 6. The report.
  std::ostringstream h;
  h << "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>fapkit "
       "demo</title>\n"
       "<style>body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 "
       "1em;color:#222}"
       "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px "
       "8px;text-align:right}"
       "th{background:#f3f3f3}img,video{max-width:100%}.grid{display:flex;flex-wrap:wrap;gap:12px}"
       ".card{flex:1 1 320px}</style></head><body>\n"
       "<h1>fapkit demo</h1>\n<p>Krinidis &amp; Pitas, <i>Facial expression synthesis through "
       "facial expressions "
       "statistical analysis</i>, run end to end on fapkit's synthetic population: "
    << summary.sequences << " sequences (" << synth.outliers << " deliberate outliers), "
    << summary.frames << " frames.</p>\n";
  h << "<h2>Dispersion of the dynamic models (Table "
       "1)</h2>\n<table><tr><th>expression</th><th>models</th>"
       "<th>trimmed</th><th>planted outliers trimmed</th><th>MAD, no trimming</th><th>MAD, "
       "trimmed</th>"
       "<th>eq. 7, exact</th><th>eq. 7, greedy</th></tr>\n";
  for (const ExpressionResult& r : analysis.expressions) {
    int caught = 0;
    for (const auto& p : r.planted_outliers)
      caught += std::find(r.trimmed_ids.begin(), r.trimmed_ids.end(), p) != r.trimmed_ids.end();
    char row[512];
    std::snprintf(row, sizeof row,
                  "<tr><td style=\"text-align:left\">%s</td><td>%d</td><td>%zu</td><td>%d of "
                  "%zu</td><td>%.4f</td>"
                  "<td>%.4f</td><td>%.5f</td><td>%.5f</td></tr>\n",
                  r.analysis.expression.c_str(), r.analysis.models, r.trimmed_ids.size(), caught,
                  r.planted_outliers.size(), r.analysis.mad_untrimmed, r.analysis.mad,
                  r.analysis.objective_exact, r.analysis.objective_greedy);
    h << row;
  }
  h << "</table>\n<p>MAD: eq. (8) in normalised units (x per ES0, y per ENS0 + MNS0). Trimming: α "
       "= "
    << ao.analysis.alpha
    << " per displacement set, eq. (6). <a href=\"analysis/dispersion.csv\">CSV</a>, "
       "<a href=\"analysis/dispersion.md\">Markdown</a>.</p>\n";
  h << "<h2>Round trip: the representatives against the prototypes</h2>\n<p>Each expression's "
       "representative "
       "<code>.fap</code> against the prototype the population was made from: mean |peak − "
       "prototype| / "
       "|prototype| over the prototype's FAPs, and FAPs whose sign flipped, for the model-based "
       "tracker (the "
       "default) and the paper's KLT + deformation. Per FAP: <a "
       "href=\"analysis/roundtrip.md\">model-based</a>, "
       "<a "
       "href=\"analysis_klt/roundtrip.md\">KLT</a>.</p>\n<table><tr><th>expression</th><th>error, "
       "model-based</th>"
       "<th>flipped</th><th>error, KLT + deformation</th><th>flipped</th></tr>\n";
  for (const DemoRoundTrip& r : summary.round_trip)
    h << round_trip_row(r.expression, r.error_model, r.flipped_model, r.error_klt, r.flipped_klt);
  if (!summary.guard_round_trip.empty()) {
    h << "</table>\n<h3>Guard: a population of another model</h3>\n<p>The same expressions "
         "made and rendered with <code>"
      << html_escape(o.guard_model.filename().string())
      << "</code>, fitted and tracked with the built-in model (model-based): the tracker "
         "cannot pass this by knowing the face it tracks. Beside it, the same analysis of the "
         "true node positions, encoded with the guard's own model: what its animation of the "
         "FAPs lets any tracker reach. Per FAP: <a "
         "href=\"analysis_guard/roundtrip.md\">tracked</a>, <a "
         "href=\"analysis_guard_truth/roundtrip.md\">truth</a>.</p>\n"
         "<table><tr><th>expression</th><th>error, tracked</th><th>flipped</th><th>error, "
         "truth</th><th>flipped</th></tr>\n";
    for (const GuardRoundTrip& r : summary.guard_round_trip)
      h << round_trip_row(r.expression, r.error_tracked, r.flipped_tracked, r.error_truth,
                          r.flipped_truth);
  }
  h << "</table>\n<h3>How much of each feature point's motion the tracks follow</h3>\n<p>Tracked "
       "displacement "
       "projected on the true one at the frame of largest motion, / its length; median over the "
       "sequences where "
       "the point moves more than 2 px.</p>\n<table><tr><th>FDP "
       "point</th><th>sequences</th><th>model-based</th>"
       "<th>KLT + deformation</th></tr>\n";
  for (const DemoMotion& m : summary.motion) {
    char row[512];
    std::snprintf(
        row, sizeof row,
        "<tr><td style=\"text-align:left\">%s</td><td>%d</td><td>%.2f</td><td>%.2f</td></tr>\n",
        m.fdp.c_str(), m.sequences, m.followed_model, m.followed_klt);
    h << row;
  }
  char err[256];
  std::snprintf(err, sizeof err,
                "%.2f px model-based (%.0f frames/s), %.2f px KLT + deformation (%.0f frames/s)",
                summary.mean_error_model, summary.track_fps_model, summary.mean_error_klt,
                summary.track_fps_klt);
  h << "</table>\n<h2>Tracking error (Fig. 3)</h2>\n<p>Mean eq. (1) error at the last frame: "
    << err << ".</p>\n<img src=\"tracking_error.png\" alt=\"tracking error\">\n";
  h << "<h2>Representative models (Fig. 5)</h2>\n";
  for (const ExpressionResult& r : analysis.expressions)
    h << "<p><img src=\"analysis/" << r.picture.filename().string() << "\" alt=\""
      << r.analysis.expression << "\"></p>\n";
  h << "<h2>Synthesis on a new face (§5)</h2>\n<p>The target: <a "
       "href=\"target/photo.png\">photo</a>, fitted "
       "from 8 clicks: <a href=\"target/fitted_overlay.png\">overlay</a>.</p>\n<div "
       "class=\"grid\">\n";
  for (const ExpressionResult& r : analysis.expressions) {
    const std::string e = r.analysis.expression;
    h << "<div class=\"card\"><h3>" << e << "</h3><video src=\"target/" << e
      << ".mp4\" controls loop muted playsinline></video><img src=\"target/" << e
      << "_sheet.png\" alt=\"" << e << " contact sheet\"><p><a href=\"analysis/" << e << ".fap\">"
      << e << ".fap</a> · <a href=\"target/" << e << ".glb\">" << e
      << ".glb</a> · <a href=\"target/" << e << "_frames/frame_00000.png\">frames</a></p></div>\n";
  }
  h << "</div>\n<h2>Timings</h2>\n<table><tr><th>stage</th><th>seconds</th></tr>\n";
  double total = 0;
  for (const DemoStage& s : summary.stages) {
    char row[512];
    std::snprintf(row, sizeof row, "<tr><td style=\"text-align:left\">%s</td><td>%.2f</td></tr>\n",
                  html_escape(s.name).c_str(), s.seconds);
    h << row;
    total += s.seconds;
  }
  char tot[128];
  std::snprintf(tot, sizeof tot, "<tr><th style=\"text-align:left\">total</th><th>%.2f</th></tr>\n",
                total);
  h << tot << "</table>\n</body></html>\n";
  summary.report = o.out / "index.html";
  write_file_atomic(summary.report, h.str());
  summary.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return summary;
}

}  // namespace fapkit
