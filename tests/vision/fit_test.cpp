#include "fapkit/vision/fit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "fapkit/base/error.h"
#include "fapkit/face/model_io.h"

namespace fapkit {
namespace {

// A known similarity from model (x, −y) to pixels.
Eigen::Vector2d place(const Eigen::Vector3d& p, double s = 100, double deg = 8,
                      Eigen::Vector2d t = {320, 250}) {
  const double a = deg * M_PI / 180;
  const Eigen::Vector2d q(p.x(), -p.y());
  return s * Eigen::Vector2d(std::cos(a) * q.x() - std::sin(a) * q.y(),
                             std::sin(a) * q.x() + std::cos(a) * q.y()) +
         t;
}

std::vector<Correspondence> clicks_for(const FaceModel& m,
                                       std::initializer_list<const char*> names) {
  std::vector<Correspondence> c;
  for (const char* n : names) c.push_back({n, -1, place(*m.fdp_position(n))});
  return c;
}

TEST(Fit, RecoversAnExactSimilarity) {
  const FaceModel& m = builtin_face();
  FitSummary s;
  const FittedFace f = fit_face(
      m, clicks_for(m, {"3.5", "3.6", "9.15", "2.1", "8.3", "8.4", "4.1"}), 640, 480, {}, &s);
  EXPECT_EQ(s.correspondences, 7);
  EXPECT_LT(s.similarity_rms_px, 1e-6);
  EXPECT_NEAR(f.scale, 100, 1e-6);
  for (int v = 0; v < m.vertex_count(); ++v) {
    const Eigen::Vector2d expected = place(m.vertices.row(v).transpose());
    EXPECT_NEAR((f.positions.row(v).head<2>().transpose() - expected).norm(), 0, 1e-6) << v;
  }
  EXPECT_NEAR(f.positions(0, 2), 100 * m.vertices(0, 2), 1e-9);  // depth scaled too
}

TEST(Fit, DeformationLandsClicksAndMovesNeighboursSmoothly) {
  const FaceModel& m = builtin_face();
  auto clicks = clicks_for(m, {"3.5", "3.6", "9.15", "2.1", "8.3", "8.4"});
  clicks[4].pixel += Eigen::Vector2d(12, -6);  // the face's left mouth corner is elsewhere
  FitSummary s;
  const FittedFace f = fit_face(m, clicks, 640, 480, {}, &s);
  EXPECT_GT(s.similarity_rms_px, 1);
  EXPECT_LT(s.final_rms_px, 1e-6);  // hard pulls: every click reached
  const int corner = m.fdp.at("8.3")[0];
  EXPECT_NEAR((f.positions.row(corner).head<2>().transpose() - clicks[4].pixel).norm(), 0, 1e-6);
  // A neighbour of the corner follows part of the way; the far forehead barely moves.
  const Eigen::Vector2d lip_l = f.positions.row(m.fdp.at("8.7")[0]).head<2>().transpose();
  const Eigen::Vector2d lip_l_sim = place(*m.fdp_position("8.7"));
  const double moved_near = (lip_l - lip_l_sim).norm();
  const double moved_far =
      (f.positions.row(m.fdp.at("11.1")[0]).head<2>().transpose() - place(*m.fdp_position("11.1")))
          .norm();
  EXPECT_GT(moved_near, 0.5);
  EXPECT_LT(moved_far, moved_near);
}

// Clicks a face cannot have are refused, naming the point furthest from the layout, instead
// of a torn mesh reported fitted at 0 px: a mirrored face, the eyes swapped under a right
// mouth, eyes, nose and chin on a line. A point off by 0.3 of the eye separation fits.
TEST(Fit, ClicksThatDoNotKeepAFacesLayoutAreRefused) {
  const FaceModel& m = builtin_face();
  const double es = 100 * m.fapu().es0;  // pixels, at place()'s scale
  auto layout_error = [&](const std::vector<Correspondence>& c) {
    try {
      fit_face(m, c, 640, 480);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  auto mirrored = clicks_for(m, {"3.5", "3.6", "9.15", "2.1", "8.3", "8.4"});
  for (Correspondence& c : mirrored) c.pixel.x() = 640 - c.pixel.x();
  EXPECT_NE(layout_error(mirrored).find("do not keep a face's layout"), std::string::npos);
  auto swapped = clicks_for(m, {"3.5", "3.6", "9.15", "2.1", "8.3", "8.4"});
  std::swap(swapped[0].pixel, swapped[1].pixel);
  EXPECT_NE(layout_error(swapped).find("3.5 is the face's own left eye"), std::string::npos);
  auto line = clicks_for(m, {"3.5", "3.6", "9.15", "2.1"});
  for (std::size_t i = 0; i < line.size(); ++i) line[i].pixel = {200 + 0.5 * es * i, 100};
  EXPECT_NE(layout_error(line).find("lies "), std::string::npos);
  auto off = clicks_for(m, {"3.5", "3.6", "9.15", "2.1", "8.3", "8.4"});
  off[3].pixel.y() += 0.3 * es;  // the chin lower, a longer face
  EXPECT_EQ(layout_error(off), "");
}

TEST(Fit, ReadsCorrespondencesByFdpOrVertex) {
  const auto c = read_correspondences(R"({"points": {"8.3": [10, 20], "12": [30.5, 40]}})");
  ASSERT_EQ(c.size(), 2u);
  const auto& by_fdp = c[0].fdp.empty() ? c[1] : c[0];
  const auto& by_vertex = c[0].fdp.empty() ? c[0] : c[1];
  EXPECT_EQ(by_fdp.fdp, "8.3");
  EXPECT_EQ(by_vertex.vertex, 12);
  EXPECT_DOUBLE_EQ(by_vertex.pixel.x(), 30.5);
  EXPECT_THROW(read_correspondences(R"({"99.9": [1, 2], "8.3": [1, 2]})"), Error);
  EXPECT_THROW(read_correspondences(R"({"abc": [1, 2], "8.3": [1, 2]})"), Error);
  EXPECT_THROW(read_correspondences(R"({"8.3": [1], "8.4": [1, 2]})"), Error);
  EXPECT_THROW(read_correspondences(R"({"8.3": [1, 2]})"), Error);  // one is not enough
  EXPECT_THROW(fit_face(builtin_face(), {{"", 9999, {1, 2}}, {"8.3", -1, {3, 4}}}, 640, 480),
               Error);
}

TEST(Fit, AutoFailsClearlyWithoutAFace) {
  const cv::Mat blank(240, 320, CV_8UC3, cv::Scalar(128, 128, 128));
  double confidence = 0;
  try {
    detect_correspondences(blank, "/usr/share/opencv4/haarcascades", &confidence);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no face found"), std::string::npos) << e.what();
  }
  EXPECT_THROW(detect_correspondences(blank, "/nonexistent", &confidence), Error);
}

}  // namespace
}  // namespace fapkit
