#include "fapkit/pipeline/demo.h"

#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <random>
#include <set>

#include "demo_report.h"
#include "fapkit/analysis/dataset.h"
#include "fapkit/analysis/fitted_face.h"
#include "fapkit/analysis/roundtrip.h"
#include "fapkit/analysis/synthesis.h"
#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/parallel.h"
#include "fapkit/converters/gltf.h"
#include "fapkit/face/animate.h"
#include "fapkit/face/landmark_track.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/pipeline/analyze.h"
#include "fapkit/pipeline/encode.h"
#include "fapkit/pipeline/fit.h"
#include "fapkit/pipeline/resynth.h"
#include "fapkit/pipeline/synth.h"
#include "fapkit/pipeline/track.h"
#include "fapkit/player/face_judge.h"
#include "fapkit/player/play.h"
#include "fapkit/player/sinks.h"
#include "fapkit/vision/fit.h"
#include "fapkit/vision/synth.h"
#include "fapkit/vision/track.h"
#include "synth_camera.h"

namespace fs = std::filesystem;

namespace fapkit::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

// The points a person would click (paper §2: 5–8 correspondences), with noise.
constexpr double kClickNoisePx = 1.0;
constexpr const char* kClickPoints[] = {"3.5", "3.6", "9.15", "2.1", "8.3", "8.4", "4.1", "4.2"};

// Which FDP points a sequence's neutral frame is fitted from, and their noise.
struct ClickSpec {
  std::vector<std::string> points;  // empty: the paper's few, kClickPoints
  double noise_iod = 0;             // > 0: × the inter-ocular distance; else kClickNoisePx
};

// What the README's path fits a person's face from: the FDP points `fit --auto` places
// from the 68 landmarks (those `m` has), at a landmark detector's noise
// (TrackOptions::landmark_noise, 0.03 of the inter-ocular distance).
ClickSpec auto_fit_clicks(const FaceModel& m) {
  ClickSpec c;
  for (const LandmarkFdp& e : landmark_fdp_map())
    if (m.fdp.count(e.fdp)) c.points.push_back(e.fdp);
  c.noise_iod = fapkit::TrackOptions{}.landmark_noise;
  return c;
}

// Clicks on the FDP points `spec` names at their true places in `truth`, with noise.
std::vector<Correspondence> noisy_clicks(const FaceModel& m, const Points2& truth,
                                         std::mt19937& rng, const ClickSpec& spec = {}) {
  auto place = [&](const std::string& n) {
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    for (int v : m.fdp.at(n)) p += truth.row(v).transpose();
    return Eigen::Vector2d(p / static_cast<double>(m.fdp.at(n).size()));
  };
  std::vector<std::string> points = spec.points;
  if (points.empty()) points.assign(std::begin(kClickPoints), std::end(kClickPoints));
  const double noise =
      spec.noise_iod > 0 ? spec.noise_iod * (place("3.5") - place("3.6")).norm() : kClickNoisePx;
  std::normal_distribution<double> g(0, noise);
  std::vector<Correspondence> out;
  for (const std::string& n : points)
    out.push_back({n, -1, place(n) + Eigen::Vector2d(g(rng), g(rng))});
  return out;
}

// What the stages hand on to each other.
struct DemoRun {
  const DemoOptions& o;
  const StageProgress& progress;
  DemoSummary summary;
  SynthOptions population;
  AnalyzeSummary analysis;
  double alpha = 0;
  std::mt19937 click_rng;  // the noise of every click, fit after fit
  Clock::time_point stage_start = Clock::now();

  DemoRun(const DemoOptions& options, const StageProgress& report)
      : o(options), progress(report), click_rng(options.seed + 5) {}

  void finish_stage(const std::string& name) {
    summary.stages.push_back(
        {name, std::chrono::duration<double>(Clock::now() - stage_start).count()});
    stage_start = Clock::now();
  }
  Progress progress_of(const std::string& stage) const {
    return [this, stage](int d, int t) {
      if (progress) progress(stage, d, t);
    };
  }
};

// Fit a sequence's neutral frame from noisy `clicks` on its true FDP points
// (`truth_model` names them; the fit is of `base`) and write it as <seq>/fitted.json.
FittedFace fit_sequence(const fs::path& seq, const DynamicModel& truth,
                        const FaceModel& truth_model, const FaceModel& base,
                        const SynthOptions& population, std::mt19937& rng,
                        const ClickSpec& clicks) {
  FittedFace face = fit_face(base, noisy_clicks(truth_model, truth.frames[0], rng, clicks),
                             population.width_px, population.height_px);
  face.image = (seq / "frames" / "frame_00000.png").string();
  write_file_atomic(seq / "fitted.json", write_fitted_face(face));
  return face;
}

// Track a sequence from its fit and write the track as <seq>/<name>.
DynamicModel track_sequence(const fs::path& seq, const DatasetItem& item, const FaceModel& base,
                            const FittedFace& face, const fapkit::TrackOptions& options,
                            const std::string& name, fapkit::TrackSummary* summary) {
  FrameSource frames((seq / "frames").string());
  DynamicModel tracked = track(frames, base, face, options, summary);
  tracked.sequence = item.id;
  tracked.person = item.person;
  tracked.expression = item.expression;
  write_file_atomic(seq / name, write_dynamic_model(tracked, &base));
  return tracked;
}

// Every sequence of `d` fitted from noisy `clicks` (fit_sequence; by default the paper's
// few), in order — the clicks' noise is one random sequence — with its truth.
struct Fits {
  std::vector<DynamicModel> truths;
  std::vector<FittedFace> faces;
};
Fits fit_all(const Dataset& d, const FaceModel& truth_model, const FaceModel& base,
             const SynthOptions& population, std::mt19937& rng, const ClickSpec& clicks = {}) {
  Fits f;
  for (const DatasetItem& item : d.items) {
    f.truths.push_back(read_dynamic_model_file(d.root / item.id / "truth.json"));
    f.faces.push_back(fit_sequence(d.root / item.id, f.truths.back(), truth_model, base, population,
                                   rng, clicks));
  }
  return f;
}

// body(i) for each of `n` sequences, spread over the cores, counted as `stage` progresses.
void for_each_sequence(const DemoRun& run, const std::string& stage, int n,
                       const std::function<void(int)>& body) {
  std::mutex progress_mutex;
  int done = 0;
  parallel_for(n, [&](int begin, int end, int) {
    for (int i = begin; i < end; ++i) {
      body(i);
      const std::lock_guard lock(progress_mutex);
      if (run.progress) run.progress(stage, ++done, n);
    }
  });
}

// 1. The population.
void synth_stage(DemoRun& run) {
  SynthOptions& so = run.population;
  so.dir = (run.o.out / "dataset").string();
  so.persons = run.o.quick ? 4 : run.o.persons;
  so.seed = run.o.seed;
  if (run.o.quick) {
    so.width_px = 320;
    so.height_px = 240;
    so.min_frames = 10;
    so.max_frames = 14;
    so.texture_size_px = 256;
  }
  const SynthSummary synth = run_synth(so, run.progress_of("synth"));
  run.summary.sequences = synth.sequences;
  run.summary.frames = synth.frames;
  run.summary.outliers = synth.outliers;
  run.finish_stage("synth: " + std::to_string(synth.sequences) + " sequences, " +
                   std::to_string(synth.frames) + " frames");
}

// The errors and followed motion of both trackers, gathered over the sequences.
struct TrackerScores {
  std::vector<std::vector<double>> error;               // eq. (1) per sequence, per frame
  std::map<std::string, std::vector<double>> followed;  // per FDP point
  double seconds = 0;
};

// Mean error per frame index over the sequences that reach it (Fig. 3).
std::vector<double> mean_per_frame(const std::vector<std::vector<double>>& e) {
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
}

void summarise_tracking(DemoRun& run, const TrackerScores& model, const TrackerScores& klt,
                        int tracked_frames) {
  DemoSummary& s = run.summary;
  s.track_fps_model = tracked_frames / std::max(model.seconds, 1e-9);
  s.track_fps_klt = tracked_frames / std::max(klt.seconds, 1e-9);
  const double n = static_cast<double>(model.error.size());
  for (std::size_t i = 0; i < model.error.size(); ++i) {
    s.mean_error_model_px += model.error[i].back() / n;
    s.mean_error_klt_px += klt.error[i].back() / n;
  }
  write_image(run.o.out / "tracking_error.png",
              plot_series({mean_per_frame(model.error), mean_per_frame(klt.error)},
                          {"model-based", "KLT + deformation"},
                          "Tracking error, eq. (1), mean over " +
                              std::to_string(model.error.size()) + " sequences",
                          "pixels"));
  for (const auto& [fdp, v] : model.followed) {
    const auto k = klt.followed.find(fdp);
    s.motion.push_back({fdp, static_cast<int>(v.size()), median_of(v),
                        k == klt.followed.end() ? 0.0 : median_of(k->second)});
  }
  std::sort(s.motion.begin(), s.motion.end(), [](const DemoMotion& a, const DemoMotion& b) {
    return a.followed_model < b.followed_model;
  });
}

// 2. Fit and track every sequence, with the model-based tracker and with the paper's
// KLT + deformation beside it; the manifests of both sets of tracks.
void fit_and_track_stage(DemoRun& run) {
  const fs::path dir(run.population.dir);
  Dataset d = read_dataset(dir / "manifest.json");
  Dataset d_klt = d;
  const FaceModel& base = builtin_face();
  fapkit::TrackOptions klt_options;
  klt_options.method = TrackMethod::Klt;
  const int n = static_cast<int>(d.items.size());
  const Fits fits = fit_all(d, base, base, run.population, run.click_rng);
  struct Tracked {
    std::vector<double> error;
    std::vector<PointMotion> followed;
    double seconds = 0;
    int frames = 0;
  };
  std::vector<Tracked> per[2];  // [0] model-based, [1] KLT + deformation
  per[0].resize(d.items.size());
  per[1].resize(d.items.size());
  for_each_sequence(run, "fit + track", n, [&](int i) {
    for (const int m : {0, 1}) {
      fapkit::TrackSummary ts;
      const DynamicModel tracked =
          track_sequence(d.root / d.items[i].id, d.items[i], base, fits.faces[i],
                         m == 0 ? fapkit::TrackOptions{} : klt_options,
                         m == 0 ? "track.json" : "track_klt.json", &ts);
      const DynamicModel& truth = fits.truths[i];
      per[m][i] = {tracking_error(tracked, truth), followed_motion(tracked, truth, base),
                   ts.track_seconds, ts.frames - 1};
    }
  });
  TrackerScores model, klt;
  int tracked_frames = 0;
  for (int i = 0; i < n; ++i) {
    d.items[i].track = d.items[i].id + "/track.json";
    d_klt.items[i].track = d.items[i].id + "/track_klt.json";
    for (const int m : {0, 1}) {
      TrackerScores& scores = m == 0 ? model : klt;
      scores.error.push_back(per[m][i].error);
      for (const PointMotion& p : per[m][i].followed) scores.followed[p.fdp].push_back(p.followed);
      scores.seconds += per[m][i].seconds;
    }
    tracked_frames += per[0][i].frames;
  }
  write_dataset(dir / "manifest.json", d);
  write_dataset(dir / "manifest_klt.json", d_klt);
  summarise_tracking(run, model, klt, tracked_frames);
  run.finish_stage("fit + track: " + std::to_string(d.items.size()) +
                   " sequences, twice (model-based and KLT + deformation)");
}

// 3. Analysis, of both sets of tracks.
void analyze_stage(DemoRun& run) {
  AnalyzeOptions ao;
  ao.manifest = fs::path(run.population.dir) / "manifest.json";
  ao.out = run.o.out / "analysis";
  run.alpha = ao.analysis.alpha;
  run.analysis = run_analyze(ao, run.progress_of("analyze"));
  ao.manifest = fs::path(run.population.dir) / "manifest_klt.json";
  ao.out = run.o.out / "analysis_klt";
  const AnalyzeSummary klt = run_analyze(ao);
  for (std::size_t i = 0; i < run.analysis.expressions.size(); ++i) {
    const ExpressionResult& r = run.analysis.expressions[i];
    const ExpressionResult& k = klt.expressions[i];
    run.summary.round_trip.push_back({r.analysis.expression, r.round_trip.mean_relative_error,
                                      r.round_trip.flipped, k.round_trip.mean_relative_error,
                                      k.round_trip.flipped});
  }
  run.finish_stage("analyze: " + std::to_string(run.analysis.models) + " models, " +
                   std::to_string(run.analysis.expressions.size()) + " classes, for each tracker");
}

// The guard population: made and rendered with another model, fitted and tracked with
// the built-in one (model-based), analysed into OUT/analysis_guard.
void guard_stage(DemoRun& run) {
  std::mt19937 rng(run.o.seed + 17);
  SynthOptions so = run.population;
  so.dir = (run.o.out / "dataset_guard").string();
  so.model = run.o.guard_model.string();
  run_synth(so, run.progress_of("guard: synth"));
  const FaceModel truth_model = load_face_model(so.model);
  const FaceModel& base = builtin_face();
  // What the analysis gives on the true node positions (encoded with the guard's model):
  // the most the tracks can reach.
  AnalyzeOptions ao;
  ao.manifest = fs::path(so.dir) / "manifest.json";
  ao.out = run.o.out / "analysis_guard_truth";
  const AnalyzeSummary from_truth = run_analyze(ao);
  Dataset d = read_dataset(ao.manifest);
  // Fitted as the README's path fits a person (fit --auto: the landmarks' FDP points at a
  // detector's noise), not from the paper's eight clicks: the built-in face's eyes are larger than
  // Candide's, and placed by the pupils alone its lids lay 9 px below Candide's, on skin, and read
  // its widened lids as closing (surprise's upper lids came back +170 of −360).
  const Fits fits = fit_all(d, truth_model, base, so, rng, auto_fit_clicks(truth_model));
  for_each_sequence(run, "guard: fit + track", static_cast<int>(d.items.size()), [&](int i) {
    track_sequence(d.root / d.items[i].id, d.items[i], base, fits.faces[i], fapkit::TrackOptions{},
                   "track.json", nullptr);
  });
  for (DatasetItem& item : d.items) item.track = item.id + "/track.json";
  write_dataset(ao.manifest, d);
  ao.out = run.o.out / "analysis_guard";
  const AnalyzeSummary tracked = run_analyze(ao);
  for (std::size_t i = 0; i < tracked.expressions.size(); ++i) {
    const ExpressionResult &r = tracked.expressions[i], &t = from_truth.expressions[i];
    run.summary.guard_round_trip.push_back({r.analysis.expression, r.round_trip.mean_relative_error,
                                            r.round_trip.flipped, t.round_trip.mean_relative_error,
                                            t.round_trip.flipped});
  }
  run.finish_stage("guard: a population of " + run.o.guard_model.filename().string() +
                   ", tracked with the built-in model");
}

// The README's path on a real video, judged at the end of the chain (resynth).
void real_video_stage(DemoRun& run) {
  const fs::path dir = run.o.out / "real_video";
  std::error_code ec;
  fs::create_directories(dir, ec);
  const std::string video = run.o.real_video.string();
  FitOptions fo;
  fo.image = video;
  fo.automatic = true;
  fo.output = (dir / "fitted.json").string();
  fo.overlay = (dir / "fitted_overlay.png").string();
  run_fit(fo, run.progress_of("real video: fit"));
  TrackOptions to;
  to.video = video;
  to.init = fo.output;
  to.tracker.landmark_model = kDefaultLandmarkModel;
  to.output = (dir / "track.json").string();
  const TrackSummary ts = run_track(to, run.progress_of("real video: track"));
  EncodeOptions eo;
  eo.track = to.output;
  eo.output = (dir / "video.fap").string();
  const EncodeSummary es = run_encode(eo);
  DemoRealVideo r;
  r.video = run.o.real_video;
  r.frames = ts.tracker.frames;
  r.track_fps = ts.tracker.track_seconds > 0 ? ts.tracker.frames / ts.tracker.track_seconds : 0;
  r.landmark_share =
      ts.tracker.track_seconds > 0 ? ts.tracker.anchor_seconds / ts.tracker.track_seconds : 0;
  r.faps = static_cast<int>(es.faps);
  r.bounded_faps = static_cast<int>(es.bound.size());
  ResynthOptions ro;
  ro.video = video;
  ro.face = fo.output;
  ro.fap = eo.output;
  ro.every = std::max(1, r.frames / (run.o.quick ? 60 : 400));  // a few hundred comparisons
  ro.output = (dir / "resynth.csv").string();
  ro.plot = (dir / "resynth.png").string();
  ro.sheet = (dir / "resynth_sheet.png").string();
  const ResynthSummary rs = run_resynth(ro, run.progress_of("real video: resynth"));
  r.compared = rs.frames;
  r.real_found = rs.real_found;
  r.played_found = rs.played_found;
  r.every = ro.every;
  r.median = rs.median;
  r.still_median = rs.still_median;
  r.ratio = rs.ratio;
  r.part = rs.part;
  r.still_part = rs.still_part;
  run.summary.real_video = r;
  run.finish_stage("real video: fit --auto, track --anchor, encode, resynth (" +
                   std::to_string(r.frames) + " frames)");
}

// A target face outside the population: its photo rendered, then fitted from clicks.
struct Target {
  cv::Mat photo;
  FittedFace face;
  FaceModel model;
};

Target target_stage(DemoRun& run, const fs::path& dir) {
  const FaceModel& base = builtin_face();
  Person stranger = make_persons({.persons = 1, .seed = run.o.seed + 1000})[0];
  stranger.id = 99;
  const FaceModel stranger_model = person_model(base, stranger);
  // The photo is of a face, as a user's would be: the full head in its own look (skin,
  // brows, lips, eyes and teeth, smoothly shaded), not the population's control mesh with
  // the speckled skin KLT needs.
  RenderOptions camera = synth_camera(run.population.width_px, run.population.height_px);
  camera.head = true;
  camera.antialias = true;
  Renderer photographer(stranger_model, camera);
  Target t;
  t.photo = photographer.render(stranger_model.vertices);
  std::error_code ec;
  fs::create_directories(dir, ec);
  write_image(dir / "photo.png", t.photo);
  // Fitted as the README's path fits a user's photo (`fit --auto`: dlib's 68 landmarks),
  // or from the paper's eight clicks where dlib's model is not installed. From the clicks
  // (pupils, nose, mouth and inner brows) the lids and the brows' ends fell beside the
  // photo's, and the classifier read the representatives' anger on the target at 0.49 and
  // fear at 0.68; from the landmarks, 0.69 and 0.88.
  std::string fitted_by;
  if (fs::exists(kDefaultLandmarkModel)) {
    FitOptions fo;
    fo.image = (dir / "photo.png").string();
    fo.automatic = true;
    fo.output = (dir / "fitted.json").string();
    fo.overlay = (dir / "fitted_overlay.png").string();
    fitted_by = run_fit(fo).found_by;
    t.face = read_fitted_face_file(fo.output);
  } else {
    fitted_by = "8 clicks";
    Points2 truth_px(stranger_model.vertex_count(), 2);
    for (int v = 0; v < stranger_model.vertex_count(); ++v)
      truth_px.row(v) =
          photographer.project(stranger_model.vertices.row(v).transpose()).transpose();
    t.face =
        fit_face(base, noisy_clicks(base, truth_px, run.click_rng), t.photo.cols, t.photo.rows);
    t.face.image = (dir / "photo.png").string();
    write_file_atomic(dir / "fitted.json", write_fitted_face(t.face));
    write_image(dir / "fitted_overlay.png",
                draw_wireframe(t.photo, base, t.face.positions.leftCols(2)));
  }
  t.model = t.face.as_model(base);
  run.finish_stage("target: photo and fit (" + fitted_by + ")");
  return t;
}

// The target's renderer: its photo as texture and background, the face framed with a margin.
RenderOptions target_camera(const DemoRun& run, const Target& t) {
  RenderOptions ro;
  ro.width = run.o.quick ? 320 : 512;
  ro.height = run.o.quick ? 240 : 384;
  ro.image_width = t.face.image_width;
  ro.image_height = t.face.image_height;
  constexpr double kMargin = 1.2;  // the view's height over the face's (y-up pixels)
  const Eigen::RowVector3d lo = t.model.vertices.colwise().minCoeff(),
                           hi = t.model.vertices.colwise().maxCoeff();
  ro.view_center = {(lo.x() + hi.x()) / 2, (lo.y() + hi.y()) / 2};
  ro.view_half_height =
      kMargin / 2 * std::max(hi.y() - lo.y(), (hi.x() - lo.x()) * ro.height / ro.width);
  return ro;
}

// Plays `shapes` into DIR/E_frames/, DIR/E.mp4 and DIR/E_sheet.png, in one pass. Both
// cameras centre the face: the sheet's cells are the frames' centred squares, so that the
// target's 4:3 frames give the face, not the photo's sides, the thumbnail's width.
void play_media(const std::vector<Vertices>& shapes, Renderer& renderer, const fs::path& dir,
                const std::string& e, double fps, cv::Size size) {
  constexpr int kSheetThumbnails = 12, kSheetColumns = 6, kThumbnailWidthPx = 160;
  fapkit::PlayOptions po;
  po.contact_every = std::max(1, static_cast<int>(shapes.size()) / kSheetThumbnails);
  std::vector<std::unique_ptr<FrameSink>> sinks;
  sinks.push_back(make_png_sink(dir / (e + "_frames")));
  sinks.push_back(make_video_sink(dir / (e + ".mp4"), fps, size));
  const auto sink = make_tee_sink(std::move(sinks));
  const fapkit::PlaySummary ps = play_shapes(shapes, renderer, *sink, po);
  const int side = std::min(size.width, size.height);
  const cv::Rect square((size.width - side) / 2, (size.height - side) / 2, side, side);
  std::vector<cv::Mat> cells;
  for (const cv::Mat& f : ps.kept) cells.push_back(f(square & cv::Rect({}, f.size())));
  write_image(dir / (e + "_sheet.png"),
              contact_sheet(cells, ps.kept_numbers, kSheetColumns, kThumbnailWidthPx));
}

// 4–5. Apply and play each representative expression on the target, and on the built-in
// head beside it (OUT/head); export the target's as .glb.
void synthesis_stage(DemoRun& run, const Target& t, const fs::path& dir) {
  const RenderOptions ro = target_camera(run, t);
  Renderer renderer(t.model, ro);
  renderer.set_texture(t.photo, t.face.photo_uvs());
  renderer.set_background(background_without_face(t.photo, t.face.photo_uvs(), t.model.triangles));
  const FaceAnimator animator(t.model);
  const GltfHead head = gltf_head(t.model, true);  // the photo's face, and the mouth
  RenderOptions head_camera;                       // the full head, as `fapkit play` draws it
  head_camera.width = head_camera.height = run.o.quick ? 256 : 512;
  Renderer head_renderer(builtin_face(), head_camera);
  const FaceAnimator head_animator(builtin_face());
  const fs::path head_dir = run.o.out / "head";
  std::error_code ec;
  fs::create_directories(head_dir, ec);
  int done = 0;
  const int total = static_cast<int>(run.analysis.expressions.size());
  for (const ExpressionResult& r : run.analysis.expressions) {
    const std::string e = r.analysis.expression;
    const FapStream stream = read_fap_file(r.fap);
    const Animation anim = apply_stream(stream, builtin_face(), t.face);
    write_file_atomic(dir / (e + "_anim.json"), write_animation(anim));
    std::vector<Vertices> shapes_y_up, head_shapes;
    for (const Vertices& f : anim.frames) shapes_y_up.push_back(pixels_to_up(f));
    for (const FapFrame& f : stream.frames) head_shapes.push_back(head_animator.shape(f));
    play_media(shapes_y_up, renderer, dir, e, stream.fps, {ro.width, ro.height});
    play_media(head_shapes, head_renderer, head_dir, e, stream.fps,
               {head_camera.width, head_camera.height});
    GltfOptions go;
    go.texture = t.face.image;
    write_gltf(dir / (e + ".glb"), with_head(fap_morph_animation(animator, &stream), head), go);
    run.summary.videos.push_back(dir / (e + ".mp4"));
    run.summary.glbs.push_back(dir / (e + ".glb"));
    run.summary.faps.push_back(r.fap);
    if (run.progress) run.progress("apply + play + export", ++done, total);
  }
  run.finish_stage(
      "apply, play (PNG, video, contact sheet; the target and the built-in head) "
      "and export (.glb) for " +
      std::to_string(total) + " expressions");
}

// Up to 8 of a stream's apex frames (fapkit/player/face_judge.h), evenly spread.
std::vector<int> judged_frames(const FapStream& stream) {
  constexpr std::size_t kJudged = 8;
  const std::vector<int> apex = apex_frames(stream);
  if (apex.size() <= kJudged) return apex;
  std::vector<int> pick;
  for (std::size_t k = 0; k < kJudged; ++k) pick.push_back(apex[k * apex.size() / kJudged]);
  return pick;
}

DemoJudged judged(const ExpressionVerdict& v) {
  return {v.read, v.p_read, v.p_expected, v.found, v.judged, v.recognized()};
}

// 6. What an expression classifier fapkit does not use reads in the played frames.
void judge_stage(DemoRun& run, const fs::path& target_dir) {
  run.summary.judge_missing = face_judge_missing();
  if (!run.summary.judge_missing.empty()) {
    run.finish_stage("expression classifier: not run (" + run.summary.judge_missing + ")");
    return;
  }
  const fs::path dirs[2] = {run.o.out / "head", target_dir};
  std::vector<fs::path> images;
  std::vector<std::size_t> count;  // images per expression and face
  for (const ExpressionResult& r : run.analysis.expressions) {
    const std::vector<int> frames = judged_frames(read_fap_file(r.fap));
    for (const fs::path& d : dirs) {
      for (int i : frames)
        images.push_back(d / (r.analysis.expression + "_frames") / png_frame_name(i));
      count.push_back(frames.size());
    }
  }
  std::vector<FaceJudgement> all;
  try {
    all = judge_faces(images);
  } catch (const Failure& f) {  // the judge is optional: the report says it failed
    run.summary.judge_missing = f.what();
    run.finish_stage("expression classifier: failed");
    return;
  }
  int head_recognized = 0, target_recognized = 0;
  std::size_t at = 0, k = 0;
  for (const ExpressionResult& r : run.analysis.expressions) {
    DemoVerdict v{r.analysis.expression, face_api_class(r.analysis.expression), {}, {}};
    for (DemoJudged* j : {&v.head, &v.target}) {
      const std::vector<FaceJudgement> part(all.begin() + at, all.begin() + at + count[k]);
      at += count[k++];
      *j = judged(expression_verdict(v.expression, part));
    }
    head_recognized += v.head.recognized;
    target_recognized += v.target.recognized;
    run.summary.verdicts.push_back(v);
  }
  const std::string n = std::to_string(run.summary.verdicts.size());
  run.finish_stage("expression classifier (face-api): " + std::to_string(head_recognized) + " of " +
                   n + " recognized on the built-in head, " + std::to_string(target_recognized) +
                   " of " + n + " on the target");
}

}  // namespace

namespace {

// What is under `root` now (files and folders), to tell afterwards what a run made.
std::set<fs::path> paths_under(const fs::path& root) {
  std::set<fs::path> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(root, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    out.insert(it->path());
  return out;
}

// Removes what is under `root` now and was not in `before` (deepest first), and `root`
// itself if the run made it.
void remove_made(const fs::path& root, const std::set<fs::path>& before, bool made_root) {
  std::error_code ec;
  if (made_root) {
    fs::remove_all(root, ec);
    return;
  }
  const std::set<fs::path> now = paths_under(root);
  for (auto it = now.rbegin(); it != now.rend(); ++it)
    if (!before.count(*it)) fs::remove_all(*it, ec);
}

DemoSummary demo_stages(const DemoOptions& o, const StageProgress& progress) {
  const auto start = Clock::now();
  DemoRun run(o, progress);
  synth_stage(run);
  fit_and_track_stage(run);
  analyze_stage(run);
  if (!o.guard_model.empty()) guard_stage(run);
  if (!o.real_video.empty()) real_video_stage(run);
  const Target target = target_stage(run, o.out / "target");
  synthesis_stage(run, target, o.out / "target");
  judge_stage(run, o.out / "target");
  run.summary.report = o.out / "index.html";
  write_file_atomic(run.summary.report, demo_report_html(o, run.summary, run.analysis, run.alpha));
  run.summary.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return run.summary;
}

}  // namespace

// Before any work: the guard model has what the demo uses of it — the FDP points the
// simulated clicks fall on and those its FAPU are measured between.
void check_guard_model(const fs::path& path) {
  const FaceModel m = load_face_model(path.string());
  for (const char* n : kClickPoints)
    if (!m.fdp.count(n))
      throw Error("the guard model has no FDP point " + std::string(n) + " (the demo clicks on " +
                      "3.5, 3.6, 9.15, 2.1, 8.3, 8.4, 4.1 and 4.2)",
                  path.string());
  naming(path.string(), [&] { return m.fapu(); });
}

DemoSummary run_demo(const DemoOptions& o, const StageProgress& progress) {
  if (o.persons < 2 || o.persons > 200) throw Error("--persons must be within 2..200");
  if (!o.guard_model.empty()) check_guard_model(o.guard_model);
  std::error_code ec;
  const bool made_root = !fs::exists(o.out, ec);
  const std::set<fs::path> before = made_root ? std::set<fs::path>{} : paths_under(o.out);
  fs::create_directories(o.out, ec);
  if (ec) throw Error("cannot create the output folder", o.out.string());
  try {
    return demo_stages(o, progress);
  } catch (...) {
    remove_made(o.out, before, made_root);  // a failed run leaves nothing of its own behind
    throw;
  }
}

}  // namespace fapkit::pipeline
