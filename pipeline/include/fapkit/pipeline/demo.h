// `fapkit demo`: the whole method on the embedded default data, in one run.
//
//  1. synth: a population of persons × the six expressions, with ground truth;
//  2. fit every sequence's neutral frame from ground-truth clicks with click-like
//     noise, track it (model-based, and the paper's KLT + deformation for comparison),
//     eq. (1) errors and how much of each feature point's true motion the tracks follow;
//  3. analyze both sets of tracks: normalise, trim, generalized median, MAD; six .fap
//     streams at 25 fps each, compared FAP by FAP with the prototypes;
//  4. a target face outside the population: fit, apply each stream, play to PNG
//     frames, a video and a contact sheet, and the same on the built-in head (OUT/head);
//     where face-api is installed (scripts/install-deps.sh), its expression classifier
//     reads both at each stream's apex;
//  5. export each as .glb with the target's photo;
//  6. OUT/index.html with the table, plots, pictures, videos and links.
//
// With `guard_model` (Candide-3's .wfm, say), a second population is made and rendered
// with that model, fitted and tracked with the built-in one, and analysed into
// OUT/analysis_guard: a round trip the tracker cannot pass by knowing the face it tracks.
//
// With `real_video` (a face video, e.g. one scripts/fetch-real-media.sh brings), the
// README's path runs on it into OUT/real_video: fit --auto on its first frame, track
// --anchor, encode, and resynth — the stream played on the person's own fitted face
// against the video, judged by dlib's landmarks (the CSV, a plot and a real | played
// contact sheet), in the report beside the synthetic figures.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fapkit/base/progress.h"

namespace fapkit::pipeline {

struct DemoOptions {
  std::filesystem::path out;
  int persons = 20;    // the median of fewer misses the prototypes by up to 11 % on its own
  bool quick = false;  // 4 persons, 320×240, short sequences: about 10 s
  unsigned seed = 1;
  std::filesystem::path guard_model;  // empty: no guard population
  std::filesystem::path real_video;   // empty: no real-video stage
};

struct DemoStage {
  std::string name;
  double seconds = 0;
};

struct DemoRoundTrip {
  std::string expression;
  double error_model = 0;  // mean |peak − prototype| / |prototype|, model-based tracks
  int flipped_model = 0;
  double error_klt = 0;  // the same with KLT + deformation
  int flipped_klt = 0;
};

struct GuardRoundTrip {
  std::string expression;
  double error_tracked = 0;  // model-based tracks of the built-in model
  int flipped_tracked = 0;
  double error_truth = 0;  // the true nodes, encoded with the guard's own model
  int flipped_truth = 0;
};

struct DemoRealVideo {
  std::filesystem::path video;
  int frames = 0;                  // tracked
  double track_fps = 0;            // decoding excluded
  double landmark_share = 0;       // of the tracking time, dlib's
  int faps = 0, bounded_faps = 0;  // encoded; of them, bounded by the human range
  int compared = 0, real_found = 0, played_found = 0, every = 1;
  double median = 0, still_median = 0, ratio = 0;  // resynth
  std::array<double, 4> part{}, still_part{};      // … by face part (brows, nose, eyes, mouth)
};

struct DemoMotion {
  std::string fdp;
  int sequences = 0;          // where the point truly moves > 2 px
  double followed_model = 0;  // median share of its motion followed
  double followed_klt = 0;
};

// What face-api's expression classifier (fapkit/player/face_judge.h, not used by fapkit's
// fitter or tracker) reads at a representative's apex.
struct DemoJudged {
  std::string read;  // the class of highest mean probability ("" when no face was found)
  double p_read = 0, p_expected = 0;
  int found = 0, judged = 0;  // apex frames with a face; apex frames judged
  bool recognized = false;
};

struct DemoVerdict {
  std::string expression, expected;  // anger, angry
  DemoJudged head, target;           // played on the built-in head; on the fitted target
};

struct DemoSummary {
  std::vector<DemoStage> stages;
  int sequences = 0, frames = 0, outliers = 0;
  double mean_error_model_px = 0, mean_error_klt_px = 0;  // eq. (1) at the last frame
  double track_fps_model = 0, track_fps_klt = 0;          // frames/s, decoding excluded
  std::vector<DemoRoundTrip> round_trip;                  // per expression
  std::vector<GuardRoundTrip> guard_round_trip;           // the guard population
  std::vector<DemoMotion> motion;  // per moving FDP point, least followed first
  std::optional<DemoRealVideo> real_video;
  std::vector<std::filesystem::path> faps, glbs, videos;
  std::vector<DemoVerdict> verdicts;  // per expression; empty when the judge is missing
  std::string judge_missing;          // why the classifier did not run
  std::filesystem::path report;
  double seconds = 0;
};

DemoSummary run_demo(const DemoOptions& options, const StageProgress& progress = {});

}  // namespace fapkit::pipeline
