#include "fapkit/vision/landmarks.h"

#include <dlib/image_processing.h>
#include <dlib/image_processing/frontal_face_detector.h>
#include <dlib/opencv.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "fapkit/analysis/dynamic_model.h"
#include "fapkit/analysis/statistics.h"
#include "fapkit/base/error.h"
#include "fapkit/vision/track.h"

namespace fapkit {

struct LandmarkDetector::Impl {
  dlib::frontal_face_detector detector = dlib::get_frontal_face_detector();
  dlib::shape_predictor predictor;
};

LandmarkDetector::LandmarkDetector(const std::string& predictor) : impl_(std::make_unique<Impl>()) {
  if (!std::filesystem::exists(predictor))
    throw Error("no landmark model here (Debian package libdlib-data installs it)", predictor);
  try {
    dlib::deserialize(predictor) >> impl_->predictor;
  } catch (const std::exception& e) {
    throw Error(std::string("not a dlib shape predictor: ") + e.what(), predictor);
  }
}

LandmarkDetector::~LandmarkDetector() = default;

namespace {

Landmarks68 to_points(const dlib::full_object_detection& s) {
  Landmarks68 out;
  for (unsigned i = 0; i < 68 && i < s.num_parts(); ++i)
    out[i] = {static_cast<double>(s.part(i).x()), static_cast<double>(s.part(i).y())};
  return out;
}

}  // namespace

std::optional<Landmarks68> LandmarkDetector::detect(const cv::Mat& bgr, cv::Rect* box) const {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("landmarks need an 8-bit BGR image");
  const dlib::cv_image<dlib::bgr_pixel> img(bgr);
  // The detector's cost grows with the pixels (a 49 MP photo: 7 s): it looks at a copy at
  // most 1280 pixels on its longer side, where a face of a photo's subject is still far
  // above its 80-pixel minimum; the landmarks are then found at full resolution.
  constexpr double kDetectSide = 1280;
  const double k = std::min(1.0, kDetectSide / std::max(bgr.cols, bgr.rows));
  cv::Mat small;
  if (k < 1) cv::resize(bgr, small, {}, k, k, cv::INTER_AREA);
  const std::vector<dlib::rectangle> faces =
      k < 1 ? impl_->detector(dlib::cv_image<dlib::bgr_pixel>(small)) : impl_->detector(img);
  if (faces.empty()) return std::nullopt;
  const auto l = *std::max_element(
      faces.begin(), faces.end(), [](const auto& a, const auto& b) { return a.area() < b.area(); });
  const auto at = [&](long v) {
    return static_cast<long>(std::lround(static_cast<double>(v) / k));
  };
  const dlib::rectangle largest(at(l.left()), at(l.top()), at(l.right()), at(l.bottom()));
  if (box)
    *box = cv::Rect(static_cast<int>(largest.left()), static_cast<int>(largest.top()),
                    static_cast<int>(largest.width()), static_cast<int>(largest.height()));
  return to_points(impl_->predictor(img, largest));
}

Landmarks68 LandmarkDetector::fit_in(const cv::Mat& bgr, const cv::Rect& box) const {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("landmarks need an 8-bit BGR image");
  const dlib::cv_image<dlib::bgr_pixel> img(bgr);
  return to_points(impl_->predictor(
      img, dlib::rectangle(box.x, box.y, box.x + box.width - 1, box.y + box.height - 1)));
}

LandmarkAgreement compare_with_landmarks(FrameSource& frames, const DynamicModel& track,
                                         const FaceModel& model, const LandmarkDetector& detector,
                                         int every, int block) {
  LandmarkAgreement a;
  std::vector<std::pair<std::vector<int>, std::vector<int>>>
      points;  // model vertices, landmark indices
  for (const char* fdp : {"3.7", "3.11", "3.8", "3.12", "8.3", "8.4", "9.15"}) {
    const auto it = model.fdp.find(fdp);
    if (it == model.fdp.end()) continue;
    for (const LandmarkFdp& e : landmark_fdp_map())
      if (e.fdp == fdp) points.emplace_back(it->second, e.landmarks);
  }
  if (points.empty()) throw Error("the model has none of the FDP points compared with landmarks");
  const std::set<int> anchored(track.anchored.begin(), track.anchored.end());
  std::map<int, std::vector<double>> blocks;
  cv::Mat frame;
  for (int f = 0; frames.next(frame) && f < static_cast<int>(track.frames.size()); ++f) {
    if (f % std::max(1, every) != 0 || anchored.count(f)) continue;
    const auto lm = detector.detect(frame);
    if (!lm) {
      ++a.no_face;
      continue;
    }
    double e = 0;
    for (const auto& [vs, idx] : points) {
      Eigen::Vector2d p = Eigen::Vector2d::Zero(), q = Eigen::Vector2d::Zero();
      for (int v : vs) p += track.frames[f].row(v).transpose();
      for (int i : idx) q += (*lm)[static_cast<std::size_t>(i)];
      e += (p / static_cast<double>(vs.size()) - q / static_cast<double>(idx.size())).norm();
    }
    e /= static_cast<double>(points.size()) * interocular(*lm);
    a.frames.push_back(f);
    a.error.push_back(e);
    blocks[f / block].push_back(e);
  }

  a.median = median_of(a.error);
  a.above_010 = a.error.empty()
                    ? 0
                    : static_cast<double>(std::count_if(a.error.begin(), a.error.end(),
                                                        [](double e) { return e > 0.10; })) /
                          static_cast<double>(a.error.size());
  for (const auto& [b, v] : blocks) a.block_medians.push_back(median_of(v));
  return a;
}

InnerLandmarkError inner_landmark_error(const Landmarks68& played, const Landmarks68& real) {
  constexpr int kFirst = 17, kCount = 68 - kFirst;
  Eigen::Matrix<double, 2, kCount> a, b;
  for (int i = 0; i < kCount; ++i) a.col(i) = played[kFirst + i], b.col(i) = real[kFirst + i];
  const Eigen::Matrix3d T = Eigen::umeyama(a, b, true);  // rotation, scale, shift; no mirror
  std::vector<double> d(kCount);
  for (int i = 0; i < kCount; ++i)
    d[static_cast<std::size_t>(i)] =
        (T.topLeftCorner<2, 2>() * a.col(i) + T.topRightCorner<2, 1>() - b.col(i)).norm();
  const double iod = interocular(real);
  InnerLandmarkError e;
  for (std::size_t k = 0; k < e.part.size(); ++k)
    e.part[k] = median_of(std::vector<double>(d.begin() + (kFacePartStart[k] - kFirst),
                                              d.begin() + (kFacePartStart[k + 1] - kFirst))) /
                iod;
  e.all = median_of(d) / iod;
  return e;
}

}  // namespace fapkit
