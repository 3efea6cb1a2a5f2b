#include "fapkit/vision/fit.h"

#include <Eigen/Dense>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "fapkit/face/deform.h"
#include "fapkit/base/error.h"

namespace fapkit {

std::vector<Correspondence> detect_correspondences(const cv::Mat& bgr,
                                                   const std::string& cascade_dir,
                                                   double* confidence) {
  cv::CascadeClassifier face_cascade, eye_cascade;
  const std::string face_file = cascade_dir + "/haarcascade_frontalface_default.xml";
  const std::string eye_file = cascade_dir + "/haarcascade_eye.xml";
  if (!face_cascade.load(face_file))
    throw Error("cannot load the Haar cascade (Debian package opencv-data)", face_file);
  if (!eye_cascade.load(eye_file))
    throw Error("cannot load the Haar cascade (Debian package opencv-data)", eye_file);
  // Detect at a working resolution of about 640 pixels wide (made first, so a large photo
  // is converted only once, small); scale back.
  const double k = std::min(1.0, 640.0 / bgr.cols);
  cv::Mat small;
  cv::resize(bgr, small,
             {std::max(1, static_cast<int>(std::lround(bgr.cols * k))),
              std::max(1, static_cast<int>(std::lround(bgr.rows * k)))},
             0, 0, cv::INTER_AREA);
  cv::cvtColor(small, small, cv::COLOR_BGR2GRAY);
  cv::equalizeHist(small, small);
  std::vector<cv::Rect> faces;
  face_cascade.detectMultiScale(small, faces, 1.1, 4, 0, {48, 48});
  if (faces.empty()) throw Error("no face found (try clicked correspondences with --points)");
  const cv::Rect f =
      *std::max_element(faces.begin(), faces.end(),
                        [](const cv::Rect& a, const cv::Rect& b) { return a.area() < b.area(); });
  std::vector<cv::Rect> eyes;
  const cv::Rect upper(f.x, f.y, f.width, f.height * 6 / 10);
  eye_cascade.detectMultiScale(small(upper), eyes, 1.1, 3, 0, {f.width / 10, f.width / 10});
  // The two largest eyes, one on each half of the face box.
  cv::Point2d left_img(-1, -1), right_img(-1, -1);  // image left = the face's right eye
  double best_l = 0, best_r = 0;
  for (const cv::Rect& e : eyes) {
    const cv::Point2d c(upper.x + e.x + e.width / 2.0, upper.y + e.y + e.height / 2.0);
    if (c.x < f.x + f.width / 2.0 && e.area() > best_l) best_l = e.area(), left_img = c;
    if (c.x >= f.x + f.width / 2.0 && e.area() > best_r) best_r = e.area(), right_img = c;
  }
  // How far the correspondences are trusted: two plausible eyes, implausible ones (or the
  // box alone with eyes found), the box alone; below kTrustEyes the box places the eyes.
  constexpr double kTwoEyes = 0.9, kImplausibleEyes = 0.55, kBoxOnly = 0.45, kTrustEyes = 0.6;
  double conf = kBoxOnly;
  Eigen::Vector2d eye_r, eye_l;  // the face's right (image left) and left pupils, full resolution
  const bool two_eyes = best_l > 0 && best_r > 0;
  if (two_eyes) {
    eye_r = {left_img.x / k, left_img.y / k};
    eye_l = {right_img.x / k, right_img.y / k};
    const double d = (eye_l - eye_r).norm() * k;
    const bool plausible = d > 0.25 * f.width && d < 0.65 * f.width &&
                           std::abs(right_img.y - left_img.y) < 0.15 * f.width;
    conf = plausible ? kTwoEyes : kImplausibleEyes;
  }
  if (!two_eyes || conf < kTrustEyes) {
    // From the box alone: eyes at 30 % / 70 % across, 38 % down (frontal Haar boxes).
    constexpr double kRightEyeAcross = 0.30, kLeftEyeAcross = 0.70, kEyesDown = 0.38;
    eye_r = {(f.x + kRightEyeAcross * f.width) / k, (f.y + kEyesDown * f.height) / k};
    eye_l = {(f.x + kLeftEyeAcross * f.width) / k, (f.y + kEyesDown * f.height) / k};
    conf = two_eyes ? kImplausibleEyes : kBoxOnly;
  }
  // The rest from the mean frontal face, in eye-distance units (reference/mean_face_68.tsv).
  const Eigen::Vector2d mid = (eye_l + eye_r) / 2;
  const Eigen::Vector2d across = eye_l - eye_r;         // towards the face's left (image right)
  const Eigen::Vector2d down(-across.y(), across.x());  // image down, same length
  auto at = [&](double x, double y_down) {
    return Eigen::Vector2d(mid + x * across + y_down * down);
  };
  // Below the eye line and across from the mid-point, per eye distance.
  constexpr double kNoseDown = 0.72, kChinDown = 1.766, kMouthDown = 1.13,
                   kMouthCornerAcross = 0.40;
  std::vector<Correspondence> out = {
      {"3.5", -1, eye_l},
      {"3.6", -1, eye_r},
      {"9.15", -1, at(0, kNoseDown)},
      {"2.1", -1, at(0, kChinDown)},
      {"8.3", -1, at(kMouthCornerAcross, kMouthDown)},
      {"8.4", -1, at(-kMouthCornerAcross, kMouthDown)},
  };
  if (confidence) *confidence = conf;
  return out;
}

cv::Mat draw_wireframe(const cv::Mat& photo, const FaceModel& model, const Points2& px,
                       const std::vector<unsigned char>& lost) {
  cv::Mat out = photo.channels() == 3 ? photo.clone() : cv::Mat();
  if (out.empty()) cv::cvtColor(photo, out, cv::COLOR_GRAY2BGR);
  const double lw = std::max(1.0, out.cols / 640.0);
  auto pt = [&](int v) { return cv::Point2d(px(v, 0), px(v, 1)); };
  for (const auto& e : mesh_edges(model.triangles))
    cv::line(out, pt(e[0]), pt(e[1]), cv::Scalar(60, 220, 60), static_cast<int>(lw), cv::LINE_AA);
  for (const auto& [name, vs] : model.fdp)
    for (int v : vs)
      cv::circle(out, pt(v), static_cast<int>(2 * lw), cv::Scalar(40, 40, 230), cv::FILLED,
                 cv::LINE_AA);
  for (std::size_t v = 0; v < lost.size(); ++v)
    if (lost[v])
      cv::circle(out, pt(static_cast<int>(v)), static_cast<int>(3 * lw), cv::Scalar(0, 160, 255), 1,
                 cv::LINE_AA);
  return out;
}

}  // namespace fapkit
