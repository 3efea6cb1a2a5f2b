#include "fapkit/pipeline/fit.h"

#include <filesystem>

#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/output_plan.h"
#include "fapkit/base/text.h"
#include "fapkit/player/image_io.h"
#include "fapkit/player/sinks.h"
#include "fapkit/vision/fit.h"
#include "fapkit/vision/landmarks.h"
#include "fapkit/vision/track.h"

namespace fs = std::filesystem;

namespace fapkit::pipeline {
namespace {

bool is_video(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  return ext == ".mp4" || ext == ".avi" || ext == ".mkv" || ext == ".webm" || ext == ".mov";
}

// The photo to fit, and where the fitted face will find it again: a video's first frame
// is saved beside the output.
cv::Mat read_photo(const FitOptions& o, std::string& photo_path) {
  photo_path = o.image;
  if (!is_video(o.image)) return read_image(o.image);
  FrameSource frames(o.image);
  cv::Mat photo;
  if (!frames.next(photo)) throw Error("the video has no frames", o.image);
  photo_path = fs::path(o.output).replace_extension(".frame0.png").string();
  write_image(photo_path, photo);
  return photo;
}

std::vector<Correspondence> find_correspondences(const FitOptions& o, const cv::Mat& photo,
                                                 const FaceModel& m, FitSummary& s) {
  if (!o.automatic) {
    s.found_by = "clicks";
    std::vector<Correspondence> clicks = read_correspondences(read_file(o.points), o.points);
    for (const Correspondence& c : clicks)
      if (!(c.pixel.x() >= 0 && c.pixel.x() <= photo.cols && c.pixel.y() >= 0 &&
            c.pixel.y() <= photo.rows)) {
        std::string at = "'" + (c.fdp.empty() ? std::to_string(c.vertex) : c.fdp) + "' at (";
        append_number(at, c.pixel.x());  // 1e+30, not a cut "100000000000"
        at += ", ";
        append_number(at, c.pixel.y());
        throw Error(at + ") is outside the " + std::to_string(photo.cols) + "x" +
                        std::to_string(photo.rows) + " photo",
                    o.points);
      }
    return clicks;
  }
  if (photo.cols < 32 || photo.rows < 32)
    throw Error("the photo is " + std::to_string(photo.cols) + "x" + std::to_string(photo.rows) +
                    ": too small to find a face in (at least 32x32)",
                o.image);
  const LandmarkDetector detector(o.landmark_model);
  if (const auto lm = detector.detect(photo)) {
    s.found_by = "dlib landmarks";
    return landmarks_to_correspondences(*lm, m, lip_rest(*lm));
  }
  s.warnings.push_back("dlib finds no face in " + o.image +
                       "; Haar cascades and mean proportions instead");
  s.found_by = "Haar cascades";
  return naming(o.image, [&] { return detect_correspondences(photo, o.cascades, &s.confidence); });
}

}  // namespace

FitSummary run_fit(const FitOptions& o, const Progress& progress) {
  if (o.points.empty() == !o.automatic) throw Error("give either --points CLICKS.json or --auto");
  check_writable(o.output);
  if (!o.overlay.empty()) check_image_path(o.overlay, "--overlay");
  const FaceModel m = o.model.load();
  std::string photo_path;
  const cv::Mat photo = read_photo(o, photo_path);
  FitSummary s;
  s.model_name = m.name;
  const std::vector<Correspondence> clicks = find_correspondences(o, photo, m, s);
  fapkit::FitSummary fit;
  // With clicks, what fit_face refuses (a point the model lacks) is in the clicks' file.
  FittedFace face = naming(o.automatic ? o.image : o.points,
                           [&] { return fit_face(m, clicks, photo.cols, photo.rows, {}, &fit); });
  face.model = o.model.model;
  face.image = fs::absolute(photo_path).string();  // found again from any folder
  face.confidence = s.confidence;
  write_file_atomic(o.output, write_fitted_face(face));
  if (!o.overlay.empty())
    write_image(o.overlay, draw_wireframe(photo, m, face.positions.leftCols(2)));
  s.correspondences = fit.correspondences;
  s.similarity_rms_px = fit.similarity_rms_px;
  s.final_rms_px = fit.final_rms_px;
  s.scale_px_per_unit = face.scale;
  if (progress) progress(1, 1);
  return s;
}

}  // namespace fapkit::pipeline
