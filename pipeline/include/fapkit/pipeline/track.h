// `fapkit track`: a fitted face through a video — model-based by default, the paper's
// §3 KLT + deformation with `tracker.method = Klt` — and what the track is measured
// against (dlib's landmarks, a ground truth).
#pragma once

#include <string>
#include <vector>

#include "fapkit/analysis/track_options.h"
#include "fapkit/pipeline/options.h"

namespace fapkit::pipeline {

struct TrackOptions {
  std::string video;             // a video file or a folder of frames
  std::string init;              // fitted face of the first frame (fapkit fit)
  ModelSpec model = {"", ""};    // model.model empty: the one the face was fitted with
  fapkit::TrackOptions tracker;  // tracker.landmark_model set: anchoring on
  std::string landmarks;  // another tool's 68 landmarks (CSV/JSON): in the objective, not dlib's
  std::string output;            // dynamic model JSON
  std::string overlay;  // optional: the wireframe on the video (.mkv/.mp4/.avi or a folder)
  // > 0: afterwards, against dlib's detections on every N-th frame not anchored on, with a
  // CSV and a plot beside the output (<output stem>.landmarks.csv/.png).
  int compare_every = 0;
  std::string compare_landmark_model = kDefaultLandmarkModel;
  // A ground truth (fapkit.track): eq. (1) errors of this method and of the other
  // (model-based vs KLT + deformation), plotted to `plot` (default <stem>.error.png).
  std::string truth, plot;
};
struct TruthComparison {
  std::vector<double> error_model_px, error_klt_px;  // eq. (1) per frame
  std::string klt_name;                              // "KLT + deformation" or "KLT only"
  std::string plot;
};
struct TrackSummary {
  fapkit::TrackSummary tracker;
  int anchored = 0;  // frames anchored on
  bool compared = false;
  LandmarkAgreement landmarks;  // with compare_every
  std::string landmarks_csv, landmarks_plot;
  bool has_truth = false;
  TruthComparison truth;
  double seconds = 0;  // the whole run, decoding included
};
TrackSummary run_track(const TrackOptions& options, const Progress& progress = {});

}  // namespace fapkit::pipeline
