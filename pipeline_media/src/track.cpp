#include "fapkit/pipeline/track.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>

#include "fapkit/converters/landmark_formats.h"
#include "fapkit/vision/landmarks.h"
#include "fapkit/vision/track.h"
#include "fapkit/face/model_io.h"
#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/output_plan.h"
#include "fapkit/player/image_io.h"
#include "fapkit/player/sinks.h"

namespace fs = std::filesystem;

namespace fapkit::pipeline {
namespace {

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

// Against dlib's detections; per frame, to look at: a CSV and a plot beside the output.
void compare_landmarks(const TrackOptions& o, const DynamicModel& tracked, const FaceModel& m,
                       TrackSummary& s) {
  const LandmarkDetector detector(o.compare_landmark_model);
  FrameSource again(o.video);
  s.compared = true;
  s.landmarks = compare_with_landmarks(again, tracked, m, detector, o.compare_every);
  const LandmarkAgreement& a = s.landmarks;
  std::ostringstream csv;
  csv << "frame,error_per_interocular\n";
  std::vector<double> series(tracked.frames.size(), 0);  // held until the next compared frame
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    csv << a.frames[i] << ',' << a.error[i] << '\n';
    const std::size_t end = i + 1 < a.frames.size() ? a.frames[i + 1] : tracked.frames.size();
    for (std::size_t f = a.frames[i]; f < end && f < series.size(); ++f) series[f] = a.error[i];
  }
  const std::string stem = fs::path(o.output).replace_extension().string();
  s.landmarks_csv = stem + ".landmarks.csv";
  s.landmarks_plot = stem + ".landmarks.png";
  write_file_atomic(s.landmarks_csv, csv.str());
  write_image(s.landmarks_plot,
              plot_series({series}, {"tracked FDP points vs dlib"},
                          "Against dlib's detections (every " + std::to_string(o.compare_every) +
                              "th frame not anchored on)",
                          "error / inter-ocular distance"));
}

// The other method beside this one on a ground truth: model-based vs KLT + deformation.
TruthComparison compare_with_truth(const TrackOptions& o, const DynamicModel& tracked,
                                   const FaceModel& m, const FittedFace& face) {
  const DynamicModel gt = read_dynamic_model_file(o.truth);
  FrameSource again(o.video);
  fapkit::TrackOptions other = o.tracker;
  const bool model_first = o.tracker.method == TrackMethod::Model;
  other.method = model_first ? TrackMethod::Klt : TrackMethod::Model;
  other.deform = true;
  const DynamicModel alt = track(again, m, face, other);
  TruthComparison c;
  (model_first ? c.error_model_px : c.error_klt_px) = tracking_error(tracked, gt);
  (model_first ? c.error_klt_px : c.error_model_px) = tracking_error(alt, gt);
  c.klt_name = !model_first && !o.tracker.deform ? "KLT only" : "KLT + deformation";
  c.plot = o.plot.empty() ? fs::path(o.output).replace_extension(".error.png").string() : o.plot;
  write_image(c.plot, plot_series({c.error_model_px, c.error_klt_px}, {"model-based", c.klt_name},
                                  "Tracking error, eq. (1)", "pixels"));
  return c;
}

}  // namespace

TrackSummary run_track(const TrackOptions& o, const Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  // Every output checked before the work.
  check_writable(o.output);
  if (!o.plot.empty() && o.truth.empty()) throw Error("--plot draws the errors against --truth: give both");
  if (!o.plot.empty()) check_image_path(o.plot, "--plot");
  if (!o.overlay.empty() && fs::path(o.overlay).has_extension()) check_writable(o.overlay, "--overlay");
  const FittedFace face = read_fitted_face_file(o.init);
  const FaceModel m =
      load_face_model(o.model.model.empty() ? face.model : o.model.model, o.model.fdp_map);
  check_matches(face, m, o.init);
  if (!o.tracker.deform && o.tracker.method != TrackMethod::Klt)
    throw Error("--no-deform goes with --method klt");
  fapkit::TrackOptions to = o.tracker;
  if (!o.landmarks.empty()) {
    if (to.method != TrackMethod::Model)
      throw Error("--landmarks goes with the model-based tracker");
    to.landmarks = std::make_shared<const LandmarkTrack>(naming(o.landmarks, [&] {
      LandmarkTrack t = read_landmarks_file(o.landmarks);
      if (std::none_of(t.frames.begin(), t.frames.end(),
                       [](const LandmarkFrame& f) { return is_confident(f); }))
        throw Error("no frame has the face with its 68 landmarks at confidence ≥ 0.75");
      return t;
    }));
  }
  FrameSource frames(o.video);
  TrackSummary s;
  const DynamicModel tracked = track(frames, m, face, to, &s.tracker, progress);
  write_file_atomic(o.output, write_dynamic_model(tracked, &m));
  s.anchored = static_cast<int>(tracked.anchored.size());
  if (!o.overlay.empty()) write_overlay(o.video, m, tracked, o.overlay);
  if (o.compare_every > 0) compare_landmarks(o, tracked, m, s);
  if (!o.truth.empty()) {
    s.has_truth = true;
    s.truth = compare_with_truth(o, tracked, m, face);
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace fapkit::pipeline
