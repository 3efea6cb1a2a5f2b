// fapkit fit | track | synth — the paper's §2–§3 and the synthetic population.
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli.h"
#include "fapkit/analysis/fit.h"
#include "fapkit/analysis/image_io.h"
#include "fapkit/analysis/landmarks.h"
#include "fapkit/analysis/track.h"
#include "fapkit/app/synth_run.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/error.h"
#include "fapkit/fap/file_io.h"
#include "fapkit/player/sinks.h"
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

// An overlay output: a video file by extension, else a folder of frames.
void write_overlay(const std::string& video, const FaceModel& model, const DynamicModel& tracked,
                   const std::string& output) {
  FrameSource frames(video);
  cv::Mat frame;
  std::unique_ptr<FrameSink> sink;
  for (std::size_t f = 0; f < tracked.frames.size() && frames.next(frame); ++f) {
    if (!sink) sink = make_sink(output, frames.fps(), frame.size());
    sink->write(draw_wireframe(frame, model, tracked.frames[f], tracked.lost[f]));
  }
  if (sink) sink->close();
}

}  // namespace

void add_analysis_verbs(CLI::App& app, std::vector<Verb>& verbs) {
  {
    auto* cmd = app.add_subcommand(
        "fit", "Fit the face wireframe to a neutral photo (clicked points or --auto)");
    static std::string image, points, model = "builtin", fdp_map, output, overlay;
    static std::string cascades = "/usr/share/opencv4/haarcascades";
    static std::string landmark_model = kDefaultLandmarkModel;
    static bool automatic = false;
    cmd->add_option("--image", image, "the neutral photo (or a video: its first frame)")
        ->required();
    cmd->add_option("--points", points,
                    "correspondences JSON {\"8.3\": [x, y], \"12\": [x, y], ...}");
    cmd->add_flag("--auto", automatic,
                  "find the correspondences with dlib's 68 landmarks (Haar cascades where dlib "
                  "finds no face)");
    cmd->add_option("--landmark-model", landmark_model,
                    "dlib's 68-point shape predictor (Debian libdlib-data)")
        ->capture_default_str();
    cmd->add_option("--cascades", cascades, "folder of the Haar cascades (Debian opencv-data)")
        ->capture_default_str();
    cmd->add_option("--model", model, "builtin, a fapkit .json model, or a Candide-3 .wfm")
        ->capture_default_str();
    cmd->add_option("--fdp-map", fdp_map, "FDP map TSV for a .wfm");
    cmd->add_option("--overlay", overlay, "also draw the fitted wireframe on the photo (PNG)");
    cmd->add_option("-o,--output", output, "fitted face JSON")->required();
    verbs.push_back(
        {cmd, [] {
           if (points.empty() == !automatic)
             throw Error("give either --points CLICKS.json or --auto");
           const FaceModel m = load_face_model(model, fdp_map);
           std::string photo_path = image;
           cv::Mat photo;
           const std::string ext = std::filesystem::path(image).extension().string();
           if (ext == ".mp4" || ext == ".avi" || ext == ".mkv" || ext == ".webm" || ext == ".mov") {
             // A video: fit its first frame, saved beside the output so the face can find it.
             FrameSource frames(image);
             if (!frames.next(photo)) throw Error("the video has no frames", image);
             photo_path = std::filesystem::path(output).replace_extension(".frame0.png").string();
             write_image(photo_path, photo);
           } else {
             photo = read_image(image);
           }
           double confidence = 1;
           std::vector<Correspondence> clicks;
           std::string how;
           if (automatic) {
             const LandmarkDetector detector(landmark_model);
             if (const auto lm = detector.detect(photo)) {
               clicks = landmarks_to_correspondences(*lm, m);
               how = " (auto: dlib landmarks)";
             } else {
               std::fprintf(stderr,
                            "fit: warning: dlib finds no face in %s; Haar cascades and mean "
                            "proportions instead\n",
                            image.c_str());
               clicks = detect_correspondences(photo, cascades, &confidence);
               how = " (auto: Haar cascades)";
             }
           } else {
             clicks = read_correspondences(read_file(points), points);
           }
           FitSummary summary;
           FittedFace face = fit_face(m, clicks, photo.size(), {}, &summary);
           face.model = model;
           face.image =
               std::filesystem::absolute(photo_path).string();  // found again from any folder
           face.confidence = confidence;
           write_file_atomic(output, write_fitted_face(face));
           if (!overlay.empty())
             write_image(overlay, draw_wireframe(photo, m, face.positions.leftCols(2)));
           std::printf(
               "fitted %s to %s from %d correspondences%s: similarity residual %.2f px, after "
               "deformation "
               "%.2f px, scale %.1f px/unit%s -> %s\n",
               m.name.c_str(), image.c_str(), summary.correspondences, how.c_str(),
               summary.similarity_rms_px, summary.final_rms_px, face.scale,
               automatic ? (", confidence " + std::to_string(confidence).substr(0, 4)).c_str() : "",
               output.c_str());
           return 0;
         }});
  }
  {
    auto* cmd = app.add_subcommand("track",
                                   "Track a fitted face through a video (model-based by default; "
                                   "--method klt: the paper's KLT + deformation)");
    static std::string video, init, model, fdp_map, output, overlay, truth, plot, method = "model";
    static std::string landmark_model = kDefaultLandmarkModel;
    static bool anchor = false;
    static int compare_every = 0;
    static bool no_deform = false;
    static TrackOptions options;
    cmd->add_option("--video", video, "a video file or a folder of frames")->required();
    cmd->add_option("--init", init, "fitted face of the first frame (fapkit fit)")->required();
    cmd->add_option("--model", model, "model (default: the one the face was fitted with)");
    cmd->add_option("--fdp-map", fdp_map, "FDP map TSV for a .wfm");
    cmd->add_option("--method", method,
                    "model: head pose + FAPs aligned with the neutral appearance; klt: the paper's "
                    "KLT + deformation")
        ->check(CLI::IsMember({"model", "klt"}))
        ->capture_default_str();
    cmd->add_flag("--no-deform", no_deform,
                  "with --method klt: plain KLT, without the deformation (the paper's baseline)");
    cmd->add_option("--window", options.window, "KLT window (pixels)")->capture_default_str();
    cmd->add_option("--levels", options.levels, "KLT pyramid levels")->capture_default_str();
    cmd->add_option("--overlay", overlay,
                    "the tracked wireframe on the video (.mkv/.mp4/.avi or a folder)");
    cmd->add_option(
        "--truth", truth,
        "ground truth (fapkit.track JSON): print eq. (1) errors of both methods and plot them");
    cmd->add_option("--plot", plot, "error plot PNG (with --truth; default: beside the output)");
    cmd->add_flag("--anchor", anchor,
                  "model-based: re-anchor to dlib's 68 landmarks periodically and when the "
                  "residual degrades");
    cmd->add_option("--anchor-every", options.anchor_every, "frames between anchorings")
        ->capture_default_str();
    cmd->add_option("--landmark-model", landmark_model,
                    "dlib's 68-point shape predictor (Debian libdlib-data)")
        ->capture_default_str();
    cmd->add_option("--compare-landmarks", compare_every,
                    "afterwards, measure the track against dlib's detections on every N-th frame "
                    "not anchored on");
    cmd->add_option("-o,--output", output, "dynamic model JSON")->required();
    verbs.push_back(
        {cmd, [] {
           const FittedFace face = read_fitted_face_file(init);
           const FaceModel m = load_face_model(model.empty() ? face.model : model, fdp_map);
           check_matches(face, m, init);
           if (no_deform && method != "klt") throw Error("--no-deform goes with --method klt");
           TrackOptions o = options;
           o.method = method == "klt" ? TrackMethod::Klt : TrackMethod::Model;
           o.deform = !no_deform;
           if (anchor) o.landmark_model = landmark_model;
           FrameSource frames(video);
           ProgressBar bar("track");
           TrackSummary summary;
           const DynamicModel tracked = track(frames, m, face, o, &summary, std::ref(bar));
           write_file_atomic(output, write_dynamic_model(tracked, &m));
           for (const std::string& w : summary.warnings)
             std::fprintf(stderr, "track: warning: %s\n", w.c_str());
           if (!overlay.empty()) write_overlay(video, m, tracked, overlay);
           const double fps =
               summary.track_seconds > 0 ? (summary.frames - 1) / summary.track_seconds : 0;
           if (o.method == TrackMethod::Model)
             std::printf(
                 "tracked %d frames (model-based), mean residual %.2f grey levels, %.0f frames/s "
                 "excluding "
                 "decoding -> %s (%.2f s)\n",
                 summary.frames, summary.mean_residual, fps, output.c_str(), bar.seconds());
           else
             std::printf(
                 "tracked %d frames (KLT%s), %.1f%% of nodes lost per frame on average, %.0f "
                 "frames/s excluding "
                 "decoding -> %s (%.2f s)\n",
                 summary.frames, o.deform ? " + deformation" : " only", 100 * summary.lost_fraction,
                 fps, output.c_str(), bar.seconds());
           if (anchor)
             std::printf("anchored on %zu of %d frames looked at (%.1f ms per look)\n",
                         tracked.anchored.size(), summary.anchor_attempts,
                         summary.anchor_attempts
                             ? 1000 * summary.anchor_seconds / summary.anchor_attempts
                             : 0.0);
           if (compare_every > 0) {
             const LandmarkDetector detector(landmark_model);
             FrameSource again(video);
             const LandmarkAgreement a =
                 compare_with_landmarks(again, tracked, m, detector, compare_every);
             std::printf(
                 "against dlib's landmarks on %zu frames (no face on %d): median %.3f of the "
                 "inter-ocular "
                 "distance, %.1f%% of frames above 0.10; per 600 frames:",
                 a.error.size(), a.no_face, a.median, 100 * a.above_010);
             for (double b : a.block_medians) std::printf(" %.3f", b);
             std::printf("\n");
             // Per frame, to look at: a CSV and a plot beside the output.
             std::ostringstream csv;
             csv << "frame,error_per_interocular\n";
             std::vector<double> series(tracked.frames.size(), 0);
             for (std::size_t i = 0; i < a.frames.size(); ++i) {
               csv << a.frames[i] << ',' << a.error[i] << '\n';
               const std::size_t end =
                   i + 1 < a.frames.size() ? a.frames[i + 1] : tracked.frames.size();
               for (std::size_t f = a.frames[i]; f < end && f < series.size(); ++f)
                 series[f] = a.error[i];
             }
             const std::filesystem::path stem = std::filesystem::path(output).replace_extension();
             write_file_atomic(stem.string() + ".landmarks.csv", csv.str());
             write_image(
                 stem.string() + ".landmarks.png",
                 plot_series({series}, {"tracked FDP points vs dlib"},
                             "Against dlib's detections (every " + std::to_string(compare_every) +
                                 "th frame not anchored on)",
                             "error / inter-ocular distance"));
             std::printf("per frame -> %s.landmarks.csv, %s.landmarks.png\n", stem.c_str(),
                         stem.c_str());
           }
           if (!truth.empty()) {
             const DynamicModel gt = read_dynamic_model_file(truth);
             // The other method beside it: model-based vs the paper's KLT + deformation.
             FrameSource again(video);
             TrackOptions other = o;
             other.method = o.method == TrackMethod::Model ? TrackMethod::Klt : TrackMethod::Model;
             other.deform = true;
             const DynamicModel alt = track(again, m, face, other);
             const bool model_first = o.method == TrackMethod::Model;
             const auto e = tracking_error(tracked, gt), e_alt = tracking_error(alt, gt);
             const auto& e_model = model_first ? e : e_alt;
             const auto& e_klt = model_first ? e_alt : e;
             const std::string klt_name =
                 o.method == TrackMethod::Klt && !o.deform ? "KLT only" : "KLT + deformation";
             std::printf("frame  error_model_px  error_%s_px   (eq. 1)\n",
                         o.method == TrackMethod::Klt && !o.deform ? "klt_only" : "klt_deform");
             for (std::size_t f = 0; f < e.size(); ++f)
               std::printf("%5zu  %14.3f  %16.3f\n", f, e_model[f], e_klt[f]);
             const std::string plot_path =
                 plot.empty()
                     ? std::filesystem::path(output).replace_extension(".error.png").string()
                     : plot;
             write_image(plot_path, plot_series({e_model, e_klt}, {"model-based", klt_name},
                                                "Tracking error, eq. (1)", "pixels"));
             std::printf("error plot -> %s\n", plot_path.c_str());
           }
           return 0;
         }});
  }
  {
    auto* cmd = app.add_subcommand(
        "synth", "Generate the synthetic population: rendered sequences with ground truth");
    static SynthRunOptions o;
    static std::string dir, expressions, size = "640x480";
    cmd->add_option("-o,--output", dir, "output folder")->required();
    cmd->add_option("--persons", o.synth.persons, "number of persons")->capture_default_str();
    cmd->add_option("--expressions", expressions,
                    "comma-separated subset of anger,disgust,fear,joy,sadness,surprise");
    cmd->add_option("--seed", o.synth.seed, "random seed")->capture_default_str();
    cmd->add_option("--outliers", o.synth.outlier_share, "share of deliberate outlier sequences")
        ->capture_default_str();
    cmd->add_option("--noise", o.noise_sigma, "camera noise (grey levels)")->capture_default_str();
    static std::string model;
    cmd->add_option("--model", model,
                    "face model to make and render the persons with (.wfm or model JSON; "
                    "default: the built-in face)");
    verbs.push_back({cmd, [] {
                       o.dir = dir;
                       o.model = model;
                       if (!expressions.empty()) o.synth.expressions = split_commas(expressions);
                       if (o.synth.persons < 1 || o.synth.persons > 1000)
                         throw Error("--persons must be within 1..1000");
                       ProgressBar bar("synth");
                       const SynthRunSummary s = run_synth(o, std::ref(bar));
                       std::printf(
                           "%d sequences (%d outliers), %d frames -> %s/manifest.json (%.1f s)\n",
                           s.sequences, s.outliers, s.frames, dir.c_str(), s.seconds);
                       return 0;
                     }});
  }
}

}  // namespace fapkit::cli
