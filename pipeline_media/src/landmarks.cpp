#include "fapkit/pipeline/landmarks.h"

#include <chrono>

#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/converters/landmark_formats.h"
#include "fapkit/vision/landmarks.h"
#include "fapkit/vision/track.h"

namespace fapkit::pipeline {

LandmarksSummary run_landmarks(const LandmarksOptions& o, const Progress& progress) {
  if (o.output.empty()) throw Error("landmarks needs an output (-o landmarks.json)");
  const auto t0 = std::chrono::steady_clock::now();
  const LandmarkDetector detector(o.landmark_model);
  FrameSource frames(o.video);
  LandmarkTrack track;
  track.fps = frames.fps();
  LandmarksSummary s;
  std::optional<cv::Rect> box;  // the last detection's
  cv::Mat frame;
  for (int f = 0; frames.next(frame); ++f) {
    std::optional<Landmarks68> points;
    if (!box || f % std::max(1, o.detect_every) == 0) {
      ++s.detections;
      cv::Rect found;
      points = detector.detect(frame, &found);
      box = points ? std::optional<cv::Rect>(found) : std::nullopt;
    } else {
      points = detector.fit_in(frame, *box);
    }
    ++s.frames;
    if (f == 0) track.image_width = frame.cols, track.image_height = frame.rows;
    if (points) {
      LandmarkFrame lf;
      lf.number = f;
      lf.time_s = f / track.fps;
      lf.points = points;
      track.frames.push_back(lf);
      ++s.found;
    }
    if (progress) progress(s.frames, frames.count());
  }
  if (s.frames == 0) throw Error("no frames", o.video);
  // A file of no frames is one no reader takes (import, track --landmarks): say so instead.
  if (s.found == 0)
    throw Error("dlib found no face in any of the " + std::to_string(s.frames) + " frames",
                o.video);
  s.warnings = frames.warnings();
  write_file_atomic(o.output, write_landmarks_json(track));
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace fapkit::pipeline
