// fapkit fit | track | resynth | synth — the paper's §2–§3, the end-to-end check of a
// video's stream, and the synthetic population.
#include <cstdio>
#include <memory>

#include "cli.h"
#include "fapkit/base/error.h"
#include "fapkit/face/landmark_track.h"
#include "media.h"
#include "progress.h"

namespace fapkit::cli {
namespace {

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::size_t b = 0;
  while (b <= s.size()) {
    const std::size_t e = s.find(',', b);
    out.push_back(s.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  return out;
}

void print_fit(const pipeline::FitOptions& o, const pipeline::FitSummary& s) {
  for (const std::string& w : s.warnings)
    std::fprintf(stderr, "fit: warning: %s\n", printable(w).c_str());
  std::string how, confidence;
  if (o.automatic) {
    how = " (auto: " + s.found_by + ")";
    confidence = ", confidence " + std::to_string(s.confidence).substr(0, 4);
  }
  std::printf(
      "fitted %s to %s from %d correspondences%s: similarity residual %.2f px, after "
      "deformation %.2f px, scale %.1f px/unit%s -> %s\n",
      s.model_name.c_str(), o.image.c_str(), s.correspondences, how.c_str(), s.similarity_rms_px,
      s.final_rms_px, s.scale_px_per_unit, confidence.c_str(), o.output.c_str());
}

void add_fit(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd = app.add_subcommand(
      "fit", "Fit the face wireframe to a neutral photo (clicked points or --auto)");
  auto o = std::make_shared<pipeline::FitOptions>();
  cmd->add_option("--image", o->image, "the neutral photo (or a video: its first frame)")
      ->required();
  cmd->add_option("--points", o->points,
                  "correspondences JSON {\"8.3\": [x, y], \"12\": [x, y], ...}");
  cmd->add_flag("--auto", o->automatic,
                "find the correspondences with dlib's 68 landmarks (Haar cascades where dlib "
                "finds no face)");
  cmd->add_option("--landmark-model", o->landmark_model,
                  "dlib's 68-point shape predictor (Debian libdlib-data)")
      ->capture_default_str();
  cmd->add_option("--cascades", o->cascades, "folder of the Haar cascades (Debian opencv-data)")
      ->capture_default_str();
  add_model_flags(cmd, o->model);
  cmd->add_option("--overlay", o->overlay, "also draw the fitted wireframe on the photo (PNG)");
  cmd->add_option("-o,--output", o->output, "fitted face JSON")->required();
  verbs.push_back({cmd, [o] {
                     print_fit(*o, media_verbs().fit(*o, {}));
                     return 0;
                   }});
}

struct TrackArgs {
  pipeline::TrackOptions o;
  std::string method = "model", landmark_model = kDefaultLandmarkModel;
  bool anchor = false, no_deform = false, flat_surface = false;
};

void print_track(const TrackArgs& a, const pipeline::TrackOptions& o,
                 const pipeline::TrackSummary& s) {
  const fapkit::TrackSummary& t = s.tracker;
  for (const std::string& w : t.warnings)
    std::fprintf(stderr, "track: warning: %s\n", printable(w).c_str());
  const double fps = t.track_seconds > 0 ? (t.frames - 1) / t.track_seconds : 0;
  if (o.tracker.method == TrackMethod::Model)
    std::printf(
        "tracked %d frames (model-based), mean residual %.2f grey levels, %.0f frames/s "
        "excluding decoding -> %s (%.2f s)\n",
        t.frames, t.mean_residual, fps, o.output.c_str(), s.seconds);
  else
    std::printf(
        "tracked %d frames (KLT%s), %.1f%% of nodes lost per frame on average, %.0f frames/s "
        "excluding decoding -> %s (%.2f s)\n",
        t.frames, o.tracker.deform ? " + deformation" : " only", 100 * t.lost_fraction, fps,
        o.output.c_str(), s.seconds);
  if (!o.landmarks.empty())
    std::printf("anchored on %d of the %d frames looked at, with the landmarks of %s\n", s.anchored,
                t.anchor_attempts, o.landmarks.c_str());
  if (t.overruled > 0)
    std::printf(
        "the landmarks disagreed with the image on %d frames: solved on the appearance alone "
        "there (their measured noise %.3f of the inter-ocular distance)\n",
        t.overruled, t.landmark_noise);
  if (a.anchor) {
    std::printf("anchored on %d of %d frames the detector looked at (%.1f ms per look)", s.anchored,
                t.anchor_attempts,
                t.anchor_attempts ? 1000 * t.detect_seconds / t.anchor_attempts : 0.0);
    if (t.refits > 0)
      std::printf("; landmarks refitted in the face's box on %d frames (%.1f ms each)", t.refits,
                  1000 * (t.anchor_seconds - t.detect_seconds) / t.refits);
    std::printf(
        "; landmarks %.0f %% of the tracking time; their noise %.3f of the "
        "inter-ocular distance (as measured, and at least --landmark-noise)\n",
        t.track_seconds > 0 ? 100 * t.anchor_seconds / t.track_seconds : 0.0, t.landmark_noise);
  }
  if (s.compared) {
    const LandmarkAgreement& l = s.landmarks;
    std::printf(
        "against dlib's landmarks on %zu frames (no face on %d): median %.3f of the inter-ocular "
        "distance, %.1f%% of frames above 0.10; per 600 frames:",
        l.error.size(), l.no_face, l.median, 100 * l.above_010);
    for (double b : l.block_medians) std::printf(" %.3f", b);
    std::printf("\nper frame -> %s, %s\n", s.landmarks_csv.c_str(), s.landmarks_plot.c_str());
  }
  if (s.has_truth) {
    const pipeline::TruthComparison& c = s.truth;
    std::printf("frame  error_model_px  error_%s_px   (eq. 1)\n",
                c.klt_name == "KLT only" ? "klt_only" : "klt_deform");
    for (std::size_t f = 0; f < c.error_model_px.size(); ++f)
      std::printf("%5zu  %14.3f  %16.3f\n", f, c.error_model_px[f], c.error_klt_px[f]);
    std::printf("error plot -> %s\n", c.plot.c_str());
  }
}

void add_track(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd = app.add_subcommand("track",
                                 "Track a fitted face through a video (model-based by default; "
                                 "--method klt: the paper's KLT + deformation)");
  auto a = std::make_shared<TrackArgs>();
  pipeline::TrackOptions& flags = a->o;
  cmd->add_option("--video", flags.video, "a video file or a folder of frames")->required();
  cmd->add_option("--init", flags.init, "fitted face of the first frame (fapkit fit)")->required();
  cmd->add_option("--model", flags.model.model,
                  "model (default: the one the face was fitted with)");
  cmd->add_option("--fdp-map", flags.model.fdp_map, "FDP map TSV for a .wfm");
  cmd->add_option("--method", a->method,
                  "model: head pose + FAPs aligned with the neutral appearance; klt: the paper's "
                  "KLT + deformation")
      ->check(CLI::IsMember({"model", "klt"}))
      ->capture_default_str();
  cmd->add_flag("--no-deform", a->no_deform,
                "with --method klt: plain KLT, without the deformation (the paper's baseline)");
  cmd->add_option("--window", flags.tracker.window, "KLT window (pixels)")
      ->check(within(3, 255))
      ->capture_default_str();
  cmd->add_option("--levels", flags.tracker.levels, "KLT pyramid levels")
      ->check(within(0, 8))
      ->capture_default_str();
  cmd->add_flag("--flat-surface", a->flat_surface,
                "model-based: the face is the flat triangles between the vertices, for frames "
                "drawn from the control mesh as it is (fapkit synth, play --control-mesh); "
                "default: the smooth surface play draws");
  cmd->add_option("--overlay", flags.overlay,
                  "the tracked wireframe on the video (.mkv/.mp4/.avi or a folder)");
  cmd->add_option(
      "--truth", flags.truth,
      "ground truth (fapkit.track JSON): print eq. (1) errors of both methods and plot them");
  cmd->add_option("--plot", flags.plot,
                  "error plot PNG (with --truth; default: beside the output)");
  cmd->add_flag("--anchor", a->anchor,
                "model-based: re-anchor to dlib's 68 landmarks periodically and when the "
                "residual degrades");
  cmd->add_option("--landmarks", flags.landmarks,
                  "model-based: another tool's 68 landmarks of this video (OpenFace 2.0 CSV, a "
                  "68-point CSV/JSON, fapkit landmarks) in the objective and anchored on, "
                  "instead of dlib's; the file's first frame is the video's first")
      ->excludes("--anchor");
  cmd->add_option("--anchor-every", flags.tracker.anchor_every, "frames between anchorings")
      ->check(within(1, 1e6))
      ->capture_default_str();
  cmd->add_option("--landmark-model", a->landmark_model,
                  "dlib's 68-point shape predictor (Debian libdlib-data)")
      ->capture_default_str();
  cmd->add_option("--landmark-weight", flags.tracker.landmark_weight,
                  "with --anchor or --landmarks: the pull of every frame's landmarks (x mean "
                  "curvature; 0: only when anchoring)")
      ->check(within(0, 100))
      ->capture_default_str();
  cmd->add_option("--landmark-noise", flags.tracker.landmark_noise,
                  "the landmarks' noise (x inter-ocular distance): further off, they pull less")
      ->check(within(0.001, 1))
      ->capture_default_str();
  cmd->add_option("--compare-landmarks", flags.compare_every,
                  "afterwards, measure the track against dlib's detections on every N-th frame "
                  "not anchored on")
      ->check(within(1, 1e6));
  cmd->add_option("-o,--output", flags.output, "dynamic model JSON")->required();
  verbs.push_back({cmd, [a] {
                     pipeline::TrackOptions o = a->o;
                     o.tracker.method = a->method == "klt" ? TrackMethod::Klt : TrackMethod::Model;
                     o.tracker.deform = !a->no_deform;
                     o.tracker.smooth_surface = !a->flat_surface;
                     if (a->anchor) o.tracker.landmark_model = a->landmark_model;
                     o.compare_landmark_model = a->landmark_model;
                     ProgressBar bar("track");
                     print_track(*a, o, media_verbs().track(o, std::ref(bar)));
                     return 0;
                   }});
}

void add_synth(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd = app.add_subcommand(
      "synth", "Generate the synthetic population: rendered sequences with ground truth");
  struct Args {
    pipeline::SynthOptions o;
    std::string expressions;
  };
  auto a = std::make_shared<Args>();
  pipeline::SynthOptions& flags = a->o;
  cmd->add_option("-o,--output", flags.dir, "output folder")->required();
  cmd->add_option("--persons", flags.persons, "number of persons")
      ->check(within(1, 1000))
      ->capture_default_str();
  cmd->add_option("--expressions", a->expressions,
                  "comma-separated subset of anger,disgust,fear,joy,sadness,surprise (and the "
                  "profile file's own)");
  cmd->add_option("--expression-profile", flags.expression_profile,
                  "fapkit.expressions JSON: profiles (FACS units or FAP values) that replace "
                  "or join the built-in FACS ones");
  cmd->add_option("--seed", flags.seed, "random seed")->capture_default_str();
  cmd->add_option("--outliers", flags.outlier_share, "share of deliberate outlier sequences")
      ->capture_default_str();
  cmd->add_option("--noise", flags.noise_sigma, "camera noise (grey levels)")
      ->capture_default_str();
  cmd->add_option("--model", flags.model,
                  "face model to make and render the persons with (.wfm or model JSON; "
                  "default: the built-in face)");
  verbs.push_back({cmd, [a] {
                     pipeline::SynthOptions o = a->o;
                     if (!a->expressions.empty()) o.expressions = split_commas(a->expressions);
                     ProgressBar bar("synth");
                     const pipeline::SynthSummary s = media_verbs().synth(o, std::ref(bar));
                     std::printf(
                         "%d sequences (%d outliers), %d frames -> %s/manifest.json (%.1f s)\n",
                         s.sequences, s.outliers, s.frames, o.dir.c_str(), s.seconds);
                     return 0;
                   }});
}

}  // namespace

void add_resynth(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd = app.add_subcommand(
      "resynth",
      "How well a stream played on the person's fitted face reproduces the video: dlib's "
      "landmarks on played and real frames, pose aligned out, against a still face");
  auto o = std::make_shared<pipeline::ResynthOptions>();
  cmd->add_option("--video", o->video, "the real video (or folder of frames)")->required();
  cmd->add_option("--face", o->face, "its fitted face (fapkit fit on the first frame)")->required();
  cmd->add_option("--fap", o->fap, "the stream made from the video (.fap, .csv or .json)")
      ->required();
  cmd->add_option("--every", o->every, "compare every N-th frame")
      ->check(within(1, 1e6))
      ->capture_default_str();
  cmd->add_option("--landmark-model", o->landmark_model,
                  "dlib's 68-point shape predictor (Debian libdlib-data)")
      ->capture_default_str();
  cmd->add_option("-o,--output", o->output,
                  "per-frame errors (CSV: frame, played, still, then each by face part)");
  cmd->add_option("--plot", o->plot, "those errors along the video (PNG)");
  cmd->add_option("--sheet", o->sheet,
                  "a contact sheet of real | played frames with dlib's landmarks (PNG)");
  verbs.push_back({cmd, [o] {
                     ProgressBar bar("resynth");
                     const pipeline::ResynthSummary s = media_verbs().resynth(*o, std::ref(bar));
                     for (const std::string& n : s.notes)
                       std::fprintf(stderr, "resynth: note: %s\n", n.c_str());
                     std::printf(
                         "%d frames compared: a face in %d real frames, in %d of them played\n"
                         "played on the face: median %.4f of the inter-ocular distance (51 inner "
                         "points, pose aligned)\n"
                         "a still face:       median %.4f\n"
                         "ratio %.2f (%.1f s)\n",
                         s.frames, s.real_found, s.played_found, s.median, s.still_median, s.ratio,
                         s.seconds);
                     std::printf("by part (played / still):");
                     for (std::size_t k = 0; k < s.part.size(); ++k)
                       std::printf("%s %s %.4f / %.4f", k ? "," : "", kFacePartNames[k], s.part[k],
                                   s.still_part[k]);
                     std::printf("\n");
                     return 0;
                   }});
}

void add_analysis_verbs(CLI::App& app, std::vector<Verb>& verbs) {
  add_fit(app, verbs);
  add_track(app, verbs);
  add_resynth(app, verbs);
  add_synth(app, verbs);
}

}  // namespace fapkit::cli
