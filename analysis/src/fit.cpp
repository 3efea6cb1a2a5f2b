#include "fapkit/analysis/fit.h"

#include <Eigen/Dense>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "fapkit/face/deform.h"
#include "fapkit/fap/error.h"

namespace fapkit {
namespace {

// Least-squares similarity dst ≈ s R src + t (Umeyama), 2-D.
struct Similarity {
  double s = 1;
  Eigen::Matrix2d r = Eigen::Matrix2d::Identity();
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
  Eigen::Vector2d operator()(const Eigen::Vector2d& p) const { return s * r * p + t; }
};

Similarity umeyama(const std::vector<Eigen::Vector2d>& src,
                   const std::vector<Eigen::Vector2d>& dst) {
  const auto n = static_cast<double>(src.size());
  Eigen::Vector2d ms = Eigen::Vector2d::Zero(), md = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < src.size(); ++i) ms += src[i], md += dst[i];
  ms /= n;
  md /= n;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  double var = 0;
  for (std::size_t i = 0; i < src.size(); ++i) {
    cov += (dst[i] - md) * (src[i] - ms).transpose();
    var += (src[i] - ms).squaredNorm();
  }
  cov /= n;
  var /= n;
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d d = Eigen::Matrix2d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) d(1, 1) = -1;
  Similarity out;
  out.r = svd.matrixU() * d * svd.matrixV().transpose();
  out.s = var > 0 ? (svd.singularValues().asDiagonal() * d).trace() / var : 1;
  out.t = md - out.s * out.r * ms;
  return out;
}

}  // namespace

FittedFace fit_face(const FaceModel& model, const std::vector<Correspondence>& clicks,
                    cv::Size image_size, const FitOptions& options, FitSummary* summary) {
  if (clicks.size() < 2) throw Error("fitting needs at least 2 correspondences (5–8 work well)");
  if (image_size.width <= 0 || image_size.height <= 0) throw Error("fitting needs the image size");
  // Resolve each click to its vertices; the model point is their mean, (x, −y) so that
  // it is oriented like the photo (y down).
  struct Click {
    std::vector<int> vertices;
    Eigen::Vector2d model_xy, pixel;
  };
  std::vector<Click> cs;
  for (const Correspondence& c : clicks) {
    Click k;
    if (!c.fdp.empty()) {
      auto it = model.fdp.find(c.fdp);
      if (it == model.fdp.end())
        throw Error("model '" + model.name + "' has no FDP point " + c.fdp);
      k.vertices = it->second;
    } else {
      if (c.vertex < 0 || c.vertex >= model.vertex_count())
        throw Error("vertex " + std::to_string(c.vertex) + " is outside 0.." +
                    std::to_string(model.vertex_count() - 1));
      k.vertices = {c.vertex};
    }
    if (!c.pixel.allFinite()) throw Error("correspondence position is not finite");
    Eigen::Vector2d m = Eigen::Vector2d::Zero();
    for (int v : k.vertices) m += Eigen::Vector2d(model.vertices(v, 0), -model.vertices(v, 1));
    k.model_xy = m / static_cast<double>(k.vertices.size());
    k.pixel = c.pixel;
    cs.push_back(k);
  }
  std::vector<Eigen::Vector2d> src, dst;
  for (const Click& c : cs) src.push_back(c.model_xy), dst.push_back(c.pixel);
  const Similarity sim = umeyama(src, dst);
  if (!(sim.s > 0) || !std::isfinite(sim.s))
    throw Error("the correspondences do not determine a placement (all at one point?)");

  // Scale pre-processing: the whole model placed by the similarity.
  const int n = model.vertex_count();
  Vertices placed(n, 3);
  for (int v = 0; v < n; ++v) {
    const Eigen::Vector2d p = sim(Eigen::Vector2d(model.vertices(v, 0), -model.vertices(v, 1)));
    placed.row(v) << p.x(), p.y(), sim.s * model.vertices(v, 2);
  }
  // Deformation: the clicked nodes pull the placed mesh onto the clicks (paper §2).
  std::map<int, Eigen::Vector2d> pull_sum;
  std::map<int, int> pull_count;
  double sim_sq = 0;
  for (const Click& c : cs) {
    const Eigen::Vector2d residual = c.pixel - sim(c.model_xy);
    sim_sq += residual.squaredNorm();
    for (int v : c.vertices) {
      pull_sum.try_emplace(v, Eigen::Vector2d::Zero());
      pull_sum[v] += residual;
      ++pull_count[v];
    }
  }
  Vertices rest = placed;
  rest.col(2).setZero();
  std::vector<Pull> pulls;
  Vertices targets(static_cast<Eigen::Index>(pull_sum.size()), 3);
  for (const auto& [v, sum] : pull_sum) {
    targets.row(static_cast<Eigen::Index>(pulls.size())) << sum.x() / pull_count[v],
        sum.y() / pull_count[v], 0;
    pulls.push_back({v, options.pull_weight});
  }
  const Deformer deformer(SpringMesh(rest, model.triangles), pulls);
  const Vertices u = deformer.solve(targets);
  FittedFace out;
  out.image_width = image_size.width;
  out.image_height = image_size.height;
  out.scale = sim.s;
  out.positions = placed;
  out.positions.leftCols(2) += u.leftCols(2);
  if (summary) {
    double final_sq = 0;
    for (const Click& c : cs) {
      Eigen::Vector2d m = Eigen::Vector2d::Zero();
      for (int v : c.vertices) m += out.positions.row(v).head<2>().transpose();
      final_sq += (m / static_cast<double>(c.vertices.size()) - c.pixel).squaredNorm();
    }
    summary->correspondences = static_cast<int>(cs.size());
    summary->similarity_rms_px = std::sqrt(sim_sq / static_cast<double>(cs.size()));
    summary->final_rms_px = std::sqrt(final_sq / static_cast<double>(cs.size()));
  }
  return out;
}

std::vector<Correspondence> read_correspondences(std::string_view text, std::string_view source) {
  const std::string src(source);
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) throw Error("not valid JSON", src);
  if (j.is_object() && j.contains("points")) j = j["points"];
  if (!j.is_object()) throw Error("expected an object {\"8.3\": [x, y], \"12\": [x, y], …}", src);
  std::vector<Correspondence> out;
  for (const auto& [key, value] : j.items()) {
    Correspondence c;
    if (key.find('.') != std::string::npos) {
      if (!find_fdp(key)) throw Error("unknown FDP point '" + key + "'", src);
      c.fdp = key;
    } else {
      try {
        std::size_t used = 0;
        c.vertex = std::stoi(key, &used);
        if (used != key.size() || c.vertex < 0) throw std::invalid_argument(key);
      } catch (const std::exception&) {
        throw Error(
            "key '" + key + "' is neither an FDP point (\"8.3\") nor a vertex index (\"12\")", src);
      }
    }
    if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number())
      throw Error("'" + key + "' needs a position [x, y] in pixels", src);
    c.pixel = {value[0].get<double>(), value[1].get<double>()};
    if (!c.pixel.allFinite()) throw Error("'" + key + "' position is not finite", src);
    out.push_back(c);
  }
  if (out.size() < 2) throw Error("needs at least 2 correspondences (5–8 work well)", src);
  return out;
}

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
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::equalizeHist(grey, grey);
  // Detect at a working resolution of about 640 pixels wide; scale back.
  const double k = std::min(1.0, 640.0 / grey.cols);
  cv::Mat small;
  cv::resize(grey, small, {}, k, k, cv::INTER_AREA);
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
