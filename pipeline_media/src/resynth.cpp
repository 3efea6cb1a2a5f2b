#include "fapkit/pipeline/resynth.h"

#include <chrono>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "fapkit/analysis/fitted_face.h"
#include "fapkit/analysis/statistics.h"
#include "fapkit/analysis/synthesis.h"
#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/output_plan.h"
#include "fapkit/converters/fap_table_io.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/ops.h"
#include "fapkit/player/image_io.h"
#include "fapkit/player/renderer.h"
#include "fapkit/player/sinks.h"
#include "fapkit/vision/landmarks.h"
#include "fapkit/vision/track.h"

namespace fapkit::pipeline {
namespace {

constexpr int kSheetPairs = 12;

// The 68 points as small dots.
void draw_points(cv::Mat& img, const Landmarks68& p, const cv::Scalar& colour) {
  const int r = std::max(1, img.cols / 240);
  for (const Eigen::Vector2d& q : p)
    cv::circle(
        img, cv::Point(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y()))),
        r, colour, cv::FILLED, cv::LINE_AA);
}

// Real | played, each with its landmarks, the error written under them.
cv::Mat pair_image(cv::Mat real, cv::Mat played, const Landmarks68& real_points,
                   const Landmarks68& played_points, double error) {
  draw_points(real, real_points, {60, 220, 60});
  draw_points(played, played_points, {60, 160, 255});
  cv::Mat pair;
  cv::hconcat(real, played, pair);
  char label[64];
  std::snprintf(label, sizeof label, "real | played   %.4f IOD", error);
  const double scale = std::max(0.4, pair.cols / 900.0);
  cv::putText(pair, label, {8, pair.rows - 10}, cv::FONT_HERSHEY_SIMPLEX, scale, {0, 0, 0}, 3,
              cv::LINE_AA);
  cv::putText(pair, label, {8, pair.rows - 10}, cv::FONT_HERSHEY_SIMPLEX, scale, {255, 255, 255}, 1,
              cv::LINE_AA);
  return pair;
}

// The per-frame errors as CSV, and as a plot along the video (`total` frames).
void write_outputs(const ResynthOptions& o, const ResynthSummary& s, int total) {
  if (!o.output.empty()) {
    std::string csv = "frame,played,still";
    for (const char* who : {"played", "still"})
      for (const char* part : kFacePartNames) csv += std::string(",") + who + "_" + part;
    csv += "\n";
    char row[96];
    for (std::size_t i = 0; i < s.frame.size(); ++i) {
      std::snprintf(row, sizeof row, "%d,%.5f,%.5f", s.frame[i], s.played[i], s.still[i]);
      csv += row;
      for (const auto* parts : {&s.played_parts[i], &s.still_parts[i]})
        for (const double e : *parts) {
          std::snprintf(row, sizeof row, ",%.5f", e);
          csv += row;
        }
      csv += "\n";
    }
    write_file_atomic(o.output, csv);
  }
  if (!o.plot.empty()) {
    std::vector<double> played(static_cast<std::size_t>(total), 0), still(played.size(), 0);
    for (std::size_t i = 0; i < s.frame.size(); ++i) {  // held until the next compared frame
      const std::size_t end =
          i + 1 < s.frame.size() ? static_cast<std::size_t>(s.frame[i + 1]) : played.size();
      for (auto f = static_cast<std::size_t>(s.frame[i]); f < end && f < played.size(); ++f)
        played[f] = s.played[i], still[f] = s.still[i];
    }
    char title[128];
    std::snprintf(title, sizeof title, "Re-synthesis: played %.4f, still face %.4f (ratio %.2f)",
                  s.median, s.still_median, s.ratio);
    write_image(o.plot,
                plot_series({played, still}, {"the stream played on the face", "a still face"},
                            title, "dlib landmarks, error / inter-ocular distance"));
  }
}

// Compared frame f's errors, the played stream's and the still face's.
void record(ResynthSummary& s, int f, const InnerLandmarkError& played,
            const InnerLandmarkError& still) {
  s.frame.push_back(f);
  s.played.push_back(played.all);
  s.still.push_back(still.all);
  s.played_parts.push_back(played.part);
  s.still_parts.push_back(still.part);
}

// The medians over the compared frames, over all points and by part, and the ratio.
void summarise(ResynthSummary& s) {
  s.median = median_of(s.played);
  s.still_median = median_of(s.still);
  s.ratio = s.still_median > 0 ? s.median / s.still_median : 0;
  for (std::size_t k = 0; k < s.part.size(); ++k) {
    std::vector<double> played(s.frame.size()), still(s.frame.size());
    for (std::size_t i = 0; i < s.frame.size(); ++i)
      played[i] = s.played_parts[i][k], still[i] = s.still_parts[i][k];
    s.part[k] = median_of(played);
    s.still_part[k] = median_of(still);
  }
}

// A stream made from another video, or cut: say what was compared. `read`: the video's
// frames read (all of them when it ended first), `declared`: its header's count (-1: none).
void note_lengths(int streamed, int read, int declared, std::vector<std::string>& notes) {
  const int in_video = read < streamed ? read : std::max(declared, streamed);
  if (in_video != streamed)
    notes.push_back("the stream has " + std::to_string(streamed) + " frames (at the video's " +
                    "rate), the video " + std::to_string(in_video) + ": compared the first " +
                    std::to_string(std::min(in_video, streamed)));
}

}  // namespace

ResynthSummary run_resynth(const ResynthOptions& o, const Progress& progress) {
  if (o.every < 1) throw Error("--every must be 1 or more (got " + std::to_string(o.every) + ")");
  if (!o.output.empty()) check_writable(o.output);
  if (!o.plot.empty()) check_image_path(o.plot, "--plot");
  if (!o.sheet.empty()) check_image_path(o.sheet, "--sheet");
  const auto t0 = std::chrono::steady_clock::now();
  const FittedFace face = read_fitted_face_file(o.face);
  const FaceModel base = load_face_model(face.model);
  FrameSource video(o.video);
  FapStream stream = read_fap_any(o.fap);
  if (stream.frames.empty()) throw Error("the stream has no frames", o.fap);
  if (stream.fps != video.fps()) stream = resample(stream, video.fps());
  const Animation anim = apply_stream(stream, base, face);

  cv::Mat photo;
  if (!video.next(photo)) throw Error("the video has no frames", o.video);
  check_fitted_on(photo, face, o.video);
  RenderOptions ro;
  ro.width = ro.image_width = face.image_width;
  ro.height = ro.image_height = face.image_height;
  const FaceModel model = face.as_model(base);
  Renderer renderer(model, ro);
  renderer.set_background(background_without_face(photo, face.photo_uvs(), model.triangles));
  renderer.set_texture(photo, face.photo_uvs());
  const LandmarkDetector detector(o.landmark_model);

  ResynthSummary s;
  std::optional<Landmarks68> still;  // the played stream's first frame
  cv::Mat real = photo;
  const int total =
      std::min(static_cast<int>(anim.frames.size()),
               video.count() > 0 ? video.count() : static_cast<int>(anim.frames.size()));
  // The sheet's frames: evenly spaced compared frames (the nearest with faces in both).
  const int sheet_step = std::max(o.every, total / kSheetPairs);
  std::vector<cv::Mat> pairs;
  std::vector<int> pair_numbers;
  int real_frames = 1;  // read so far
  for (int f = 0; f < static_cast<int>(anim.frames.size()); ++f) {
    if (f > 0 && !video.next(real)) break;
    real_frames = f + 1;
    if (f == 0) still = detector.detect(renderer.render(pixels_to_up(anim.frames[0])));
    if (f % o.every != 0) continue;
    ++s.frames;
    const auto truth = detector.detect(real);
    if (truth) {
      ++s.real_found;
      const cv::Mat played_image = renderer.render(pixels_to_up(anim.frames[f]));
      const auto played = detector.detect(played_image);
      if (played) {
        ++s.played_found;
        record(
            s, f, inner_landmark_error(*played, *truth),
            still ? inner_landmark_error(*still, *truth) : InnerLandmarkError{1.0, {1, 1, 1, 1}});
        if (!o.sheet.empty() && f >= static_cast<int>(pairs.size()) * sheet_step &&
            static_cast<int>(pairs.size()) < kSheetPairs) {
          pairs.push_back(
              pair_image(real.clone(), played_image.clone(), *truth, *played, s.played.back()));
          pair_numbers.push_back(f);
        }
      }
    }
    if (progress) progress(f + 1, total);
  }
  if (!still)
    throw Error("dlib finds no face on the stream's first frame played on the face", o.fap);
  note_lengths(static_cast<int>(anim.frames.size()), real_frames, video.count(), s.notes);
  if (s.played.empty()) throw Error("dlib finds no face in any compared frame", o.video);
  summarise(s);
  write_outputs(o, s, total);
  if (!o.sheet.empty() && !pairs.empty())
    write_image(o.sheet,
                contact_sheet(pairs, pair_numbers, 3, std::min(2 * face.image_width, 640)));
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace fapkit::pipeline
