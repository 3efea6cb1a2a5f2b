#include "fapkit/analysis/landmarks.h"

#include <dlib/image_processing.h>
#include <dlib/image_processing/frontal_face_detector.h>
#include <dlib/opencv.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "fapkit/analysis/dynamic_model.h"
#include "fapkit/analysis/statistics.h"
#include "fapkit/analysis/track.h"
#include "fapkit/fap/error.h"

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

std::optional<Landmarks68> LandmarkDetector::detect(const cv::Mat& bgr) const {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("landmarks need an 8-bit BGR image");
  const dlib::cv_image<dlib::bgr_pixel> img(bgr);
  const std::vector<dlib::rectangle> faces = impl_->detector(img);
  if (faces.empty()) return std::nullopt;
  const auto largest = std::max_element(
      faces.begin(), faces.end(), [](const auto& a, const auto& b) { return a.area() < b.area(); });
  return to_points(impl_->predictor(img, *largest));
}

Landmarks68 LandmarkDetector::fit_in(const cv::Mat& bgr, const cv::Rect& box) const {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("landmarks need an 8-bit BGR image");
  const dlib::cv_image<dlib::bgr_pixel> img(bgr);
  return to_points(impl_->predictor(
      img, dlib::rectangle(box.x, box.y, box.x + box.width - 1, box.y + box.height - 1)));
}

const std::vector<std::pair<std::string, std::vector<int>>>& landmark_fdp_map() {
  static const std::vector<std::pair<std::string, std::vector<int>>> map = {
      {"3.12", {36}},
      {"3.8", {39}},
      {"3.11", {42}},
      {"3.7", {45}},
      {"3.6", {36, 37, 38, 39, 40, 41}},
      {"3.5", {42, 43, 44, 45, 46, 47}},
      {"4.6", {17}},
      {"4.4", {19}},
      {"4.2", {21}},
      {"4.1", {22}},
      {"4.3", {24}},
      {"4.5", {26}},
      {"9.3", {30}},
      {"9.2", {31}},
      {"9.15", {33}},
      {"9.1", {35}},
      {"8.4", {48}},
      {"8.1", {51}},
      {"8.3", {54}},
      {"8.2", {57}},
      {"2.5", {60}},
      {"2.2", {62}},
      {"2.4", {64}},
      {"2.3", {66}},
      {"2.1", {8}},
      {"2.12", {6}},
      {"2.11", {10}},
  };
  return map;
}

std::vector<Correspondence> landmarks_to_correspondences(const Landmarks68& points,
                                                         const FaceModel& model) {
  std::vector<Correspondence> out;
  for (const auto& [fdp, idx] : landmark_fdp_map()) {
    if (!model.fdp.count(fdp)) continue;
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    for (int i : idx) p += points[static_cast<std::size_t>(i)];
    out.push_back({fdp, -1, p / static_cast<double>(idx.size())});
  }
  return out;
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
    for (const auto& [name, idx] : landmark_fdp_map())
      if (name == fdp) points.emplace_back(it->second, idx);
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

double interocular(const Landmarks68& points) { return (points[36] - points[45]).norm(); }

}  // namespace fapkit
