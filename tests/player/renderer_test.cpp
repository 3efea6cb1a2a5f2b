// The OSMesa player: golden images and behaviours a broken renderer gets wrong.
// FAPKIT_UPDATE_GOLDEN=1 rewrites the golden images in tests/golden/.
#include "fapkit/player/renderer.h"

#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/converters/arkit_capture.h"
#include "fapkit/face/animate.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/player/play.h"
#include "fapkit/player/sinks.h"
#include "shared_data.h"
#include "shared_models.h"

namespace fapkit {
namespace {

namespace fs = std::filesystem;

FapFrame frame(std::initializer_list<std::pair<int, float>> faps) {
  FapFrame f;
  for (auto [fap, v] : faps) f.set(fap, v);
  return f;
}

cv::Mat render(const FapFrame& f, int size = 256, bool wireframe = false) {
  const FaceAnimator a(builtin_face());
  RenderOptions o;
  o.width = o.height = size;
  o.wireframe = wireframe;
  Renderer r(builtin_face(), o);
  return r.render(a.shape(f));
}

double psnr(const cv::Mat& a, const cv::Mat& b) { return cv::PSNR(a, b); }

void check_golden(const std::string& name, const cv::Mat& image) {
  const fs::path path = test::source_dir() / "tests" / "golden" / name;
  if (std::getenv("FAPKIT_UPDATE_GOLDEN")) {
    cv::imwrite(path.string(), image);
    GTEST_SKIP() << "rewrote " << path;
  }
  const cv::Mat golden = cv::imread(path.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(golden.empty()) << "missing golden image " << path
                               << " (run with FAPKIT_UPDATE_GOLDEN=1)";
  ASSERT_EQ(golden.size(), image.size());
  // llvmpipe versions may differ in the last bit of rasterisation: a tolerance, not equality.
  EXPECT_GT(psnr(golden, image), 35.0) << name;
}

// Mean grey level in a square around `p` (pixels).
double mean_around(const cv::Mat& img, Eigen::Vector2d p, int half) {
  const cv::Rect r(static_cast<int>(p.x()) - half, static_cast<int>(p.y()) - half, 2 * half + 1,
                   2 * half + 1);
  cv::Mat grey;
  cv::cvtColor(img(r & cv::Rect(0, 0, img.cols, img.rows)), grey, cv::COLOR_BGR2GRAY);
  return cv::mean(grey)[0];
}

TEST(Renderer, ReportsLlvmpipeAndRendersTheRequestedSize) {
  RenderOptions o;
  o.width = 320;
  o.height = 200;
  Renderer r(builtin_face(), o);
  // What Mesa itself reports: the software rasteriser (llvmpipe, or softpipe where LLVM
  // is missing) and a real version number, not the "?" put in for a missing string.
  const std::string gl = r.gl_renderer();
  EXPECT_TRUE(gl.find("llvmpipe") != std::string::npos || gl.find("softpipe") != std::string::npos)
      << gl;
  EXPECT_EQ(gl.find('?'), std::string::npos) << gl;
  EXPECT_NE(gl.find(", OpenGL "), std::string::npos) << gl;
  EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(gl[gl.find(", OpenGL ") + 9]))) << gl;
  const cv::Mat img = r.render(builtin_face().vertices);
  EXPECT_EQ(img.cols, 320);
  EXPECT_EQ(img.rows, 200);
  EXPECT_EQ(img.type(), CV_8UC3);
}

TEST(Renderer, GoldenNeutral) { check_golden("builtin_neutral_128.png", render({}, 128)); }

TEST(Renderer, GoldenSmileWireframe) {
  check_golden("builtin_smile_wire_128.png",
               render(frame({{3, 300}, {12, 150}, {13, 150}, {59, 180}, {60, 180}}), 128, true));
}

TEST(Renderer, OpenJawDarkensTheMouth) {
  const FaceModel& m = builtin_face();
  RenderOptions o;
  o.width = o.height = 256;
  Renderer r(m, o);
  const FaceAnimator a(m);
  const Vertices open = a.shape(frame({{3, 600}, {4, 100}}));
  // The mouth centre, where it is with the jaw open.
  const Eigen::Vector3d centre = (*m.fdp_position("2.2", open) + *m.fdp_position("2.3", open)) / 2;
  const Eigen::Vector2d px = r.project(centre);
  const double closed_grey = mean_around(r.render(m.vertices), px, 3);
  const double open_grey = mean_around(r.render(open), px, 3);
  EXPECT_LT(open_grey, 60) << "the mouth interior is dark";
  EXPECT_GT(closed_grey, open_grey + 60);
}

TEST(Renderer, ClosedEyelidsCoverTheEyes) {
  const FaceModel& m = builtin_face();
  RenderOptions o;
  o.width = o.height = 256;
  Renderer r(m, o);
  const FaceAnimator a(m);
  const cv::Mat open = r.render(m.vertices);
  const cv::Mat closed = r.render(a.shape(frame({{19, 1024}, {20, 1024}})));
  for (const char* pupil : {"3.5", "3.6"}) {
    const Eigen::Vector2d px = r.project(*m.fdp_position(pupil));
    EXPECT_LT(mean_around(open, px, 1), 50) << pupil << ": the open eye shows a dark pupil";
    EXPECT_GT(mean_around(closed, px, 1), 100) << pupil << ": the closed lid is skin";
  }
}

TEST(Renderer, ALeftSideFapChangesTheImagesRightHalfOnly) {
  const cv::Mat neutral = render({});
  const cv::Mat moved = render(frame({{53, 250}, {59, 250}, {31, 250}, {33, 250}}));
  cv::Mat diff;
  cv::absdiff(neutral, moved, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  const int half = diff.cols / 2;
  const int left = cv::countNonZero(diff(cv::Rect(0, 0, half - 2, diff.rows)) > 8);
  const int right =
      cv::countNonZero(diff(cv::Rect(half + 2, 0, diff.cols - half - 2, diff.rows)) > 8);
  EXPECT_GT(right, 100) << "the face's left is the viewer's right";
  EXPECT_LT(left, right / 20) << left << " vs " << right;
}

// #16's figures, on the full head at 512².
struct HeadView {
  const FaceModel& m = builtin_face();
  const FaceAnimator a{m};
  RenderOptions o = [] {
    RenderOptions r;
    r.width = r.height = 512;
    return r;
  }();
  Renderer r{m, o};
  cv::Mat at(const FapFrame& f) { return r.render(a.shape(f)); }
};

// Pixels that are teeth: bright and nearly grey.
int teeth_pixels(const cv::Mat& img, const cv::Rect& box) {
  int n = 0;
  for (int y = box.y; y < box.y + box.height; ++y)
    for (int x = box.x; x < box.x + box.width; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      const int lo = std::min({p[0], p[1], p[2]}), hi = std::max({p[0], p[1], p[2]});
      n += lo > 150 && hi - lo < 45;
    }
  return n;
}

// The mouth of `shape` in the image: between the inner lip corners, from the upper to the
// lower inner lip.
cv::Rect mouth_box(const HeadView& v, const Vertices& shape) {
  const Eigen::Vector2d l = v.r.project(*v.m.fdp_position("2.4", shape)),
                        rc = v.r.project(*v.m.fdp_position("2.5", shape)),
                        up = v.r.project(*v.m.fdp_position("2.2", shape)),
                        lo = v.r.project(*v.m.fdp_position("2.3", shape));
  return {cv::Point(static_cast<int>(rc.x()), static_cast<int>(up.y()) - 2),
          cv::Point(static_cast<int>(l.x()), static_cast<int>(lo.y()) + 2)};
}

TEST(HeadRendering, OpenJawShowsTeeth) {
  HeadView v;
  const Vertices open = v.a.shape(frame({{3, 600}}));
  const cv::Rect box = mouth_box(v, open);
  const int open_teeth = teeth_pixels(v.r.render(open), box);
  const int closed_teeth = teeth_pixels(v.at({}), box);
  std::printf("teeth-bright pixels in the mouth (%dx%d px): open jaw 600 %d, closed %d\n",
              box.width, box.height, open_teeth, closed_teeth);
  EXPECT_GT(open_teeth, 100);
  EXPECT_EQ(closed_teeth, 0) << "closed lips hide the teeth";
}

// Lips barely apart (a pixel or two at 512²) leave the teeth in their shadow: lit anyway,
// they drew a white line where a person's mouth shows a dark one.
TEST(HeadRendering, LipsBarelyApartKeepTheTeethInShadow) {
  HeadView v;
  const Vertices ajar = v.a.shape(frame({{4, -40}, {5, -40}}));
  const cv::Rect box = mouth_box(v, ajar);
  const double gap =
      (v.r.project(*v.m.fdp_position("2.3", ajar)) - v.r.project(*v.m.fdp_position("2.2", ajar)))
          .norm();
  const int ajar_teeth = teeth_pixels(v.r.render(ajar), box);
  std::printf("lips %.1f px apart: %d teeth-bright pixels\n", gap, ajar_teeth);
  EXPECT_GT(gap, 1.5) << "the lips part";
  EXPECT_EQ(ajar_teeth, 0);
}

// An open mouth shows teeth and the dark cavity out to its corners, never skin. The cavity
// was as wide as the neutral mouth: each corner of an open mouth showed a triangle of skin
// inside the lips (here 41 and 22 px on the built-in head and Candide-3), and Xface's
// anger.fap read as fear where its mouth opened (angry 0.57 over its apex, now 0.65).
TEST(HeadRendering, AnOpenMouthShowsNoSkinInside) {
  // The mouth of Xface's anger.fap at frame 24: jaw open, lips apart, corners stretched.
  FapFrame f;
  f.set(3, 314);
  for (int fap : {4, 8, 9}) f.set(fap, -89);
  for (int fap : {51, 55, 56}) f.set(fap, -78);
  for (int fap : {5, 10, 11, 52, 57, 58}) f.set(fap, -367);
  for (int fap : {6, 7, 53, 54}) f.set(fap, 68);
  for (const FaceModel& m : test::builtin_and_candide()) {
    SCOPED_TRACE(m.name);
    RenderOptions o;
    o.width = o.height = 512;
    Renderer r(m, o);
    const Vertices open = FaceAnimator(m).shape(f);
    const cv::Mat img = r.render(open);
    auto at = [&](const char* fdp) { return r.project(*m.fdp_position(fdp, open)); };
    // Within the lips' outer contour, 2 px off its anti-aliased edge: lips, teeth, cavity.
    std::vector<cv::Point> contour;
    for (const char* p : {"8.4", "8.6", "8.1", "8.5", "8.3", "8.7", "8.2", "8.8"})
      contour.emplace_back(static_cast<int>(std::lround(at(p).x())),
                           static_cast<int>(std::lround(at(p).y())));
    cv::Mat inside = cv::Mat::zeros(img.size(), CV_8U);
    cv::fillPoly(inside, std::vector<std::vector<cv::Point>>{contour}, 255);
    cv::erode(inside, inside, cv::Mat(), cv::Point(-1, -1), 2);
    // Skin: a colour near the cheek's beside either corner (a sixth of the mouth's width
    // out), yellower than the lips (green above blue; theirs are level) and not the teeth's
    // grey. Opened by 3x3: the one-pixel blends of lip and teeth along the lips' inner edge
    // do not count.
    auto colour_at = [&](const Eigen::Vector2d& q) {
      const cv::Vec3b c = img.at<cv::Vec3b>(static_cast<int>(q.y()), static_cast<int>(q.x()));
      return cv::Vec3i(c[0], c[1], c[2]);
    };
    const Eigen::Vector2d left = at("8.3"), right = at("8.4");
    const cv::Vec3i cheeks[2] = {colour_at(left + (left - right) / 6),
                                 colour_at(right + (right - left) / 6)};
    cv::Mat skin = cv::Mat::zeros(img.size(), CV_8U);
    int opening = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        if (!inside.at<std::uint8_t>(y, x)) continue;
        ++opening;
        const cv::Vec3b b = img.at<cv::Vec3b>(y, x);
        const cv::Vec3i p(b[0], b[1], b[2]);
        const bool grey = std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) < 45;
        for (const cv::Vec3i& c : cheeks)
          if (!grey && p[1] - p[0] > 12 && cv::norm(p - c) < 40) skin.at<std::uint8_t>(y, x) = 255;
      }
    cv::morphologyEx(skin, skin, cv::MORPH_OPEN, cv::Mat());
    const int skin_pixels = cv::countNonZero(skin);
    std::printf("%s: %d of %d pixels within the open lips are skin\n", m.name.c_str(), skin_pixels,
                opening);
    ASSERT_GT(opening, 1000) << "the mouth is open";
    EXPECT_LE(skin_pixels, 5);
  }
}

TEST(HeadRendering, RaisedBrowsChangeTheBrowArea) {
  HeadView v;
  const cv::Mat neutral = v.at({});
  const cv::Mat raised =
      v.at(frame({{31, 300}, {32, 300}, {33, 300}, {34, 300}, {35, 300}, {36, 300}}));
  cv::Mat diff;
  cv::absdiff(neutral, raised, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  for (const char* brow : {"4.3", "4.4"}) {
    const Eigen::Vector2d p = v.r.project(*v.m.fdp_position(brow));
    const cv::Rect area(static_cast<int>(p.x()) - 30, static_cast<int>(p.y()) - 20, 60, 40);
    const int changed = cv::countNonZero(diff(area) > 25);
    std::printf("brow %s: %d of %d pixels changed by more than 25 grey levels\n", brow, changed,
                area.area());
    EXPECT_GT(changed, 150) << brow;
  }
  const Eigen::Vector2d mouth = v.r.project(*v.m.fdp_position("2.2"));
  EXPECT_EQ(cv::countNonZero(diff(cv::Rect(static_cast<int>(mouth.x()) - 40,
                                           static_cast<int>(mouth.y()) - 20, 80, 40)) > 8),
            0)
      << "the mouth stays";
}

// A real Live Link Face take played on the built-in head: the frames where its curves
// peak show what the curves say (#30). Jaw open shows the teeth, the smile lifts the lip
// corners, the blink covers the pupils, the brow raise moves the brows and not the mouth.
TEST(HeadRendering, ArkitTakeShowsWhatItsCurvesSay) {
  const auto path = test::shared_dir() / "samples/arkit/livelinkface_rom.csv";
  FAPKIT_REQUIRE_SHARED(path);
  const ArkitCapture c = read_arkit_capture(read_file(path), path.string());
  const FapStream s = faps_from_arkit(c, 0, path.string()).stream;
  // The frame where `score` of the weights is highest.
  auto peak = [&](auto score) {
    double best = -1;
    std::size_t at = 0;
    for (const ArkitSample& x : c.samples) {
      const double v = score(x.weights);
      if (v > best)
        best = v,
        at = static_cast<std::size_t>(std::llround((x.time_s - c.samples[0].time_s) * s.fps));
    }
    return std::pair(at, best);
  };
  auto w = [](const ArkitWeights& x, std::string_view name) {
    return static_cast<double>(x[static_cast<std::size_t>(arkit_shape_index(name))]);
  };
  const auto jaw =
      peak([&](const ArkitWeights& x) { return w(x, "jawOpen") - w(x, "mouthClose"); });
  const auto smile =
      peak([&](const ArkitWeights& x) { return w(x, "mouthSmileLeft") + w(x, "mouthSmileRight"); });
  const auto blink =
      peak([&](const ArkitWeights& x) { return w(x, "eyeBlinkLeft") + w(x, "eyeBlinkRight"); });
  const auto brow = peak([&](const ArkitWeights& x) {
    return w(x, "browInnerUp") + w(x, "browOuterUpLeft") + w(x, "browOuterUpRight");
  });
  std::printf(
      "peaks: jaw open %.2f at frame %zu, smile %.2f at %zu, blink %.2f at %zu, brows %.2f at "
      "%zu\n",
      jaw.second, jaw.first, smile.second / 2, smile.first, blink.second / 2, blink.first,
      brow.second / 3, brow.first);
  ASSERT_GT(jaw.second, 0.5);
  ASSERT_GT(smile.second / 2, 0.6);
  ASSERT_GT(blink.second / 2, 0.9);
  ASSERT_GT(brow.second / 3, 0.6);
  HeadView v;
  const cv::Mat neutral = v.at({});
  // Jaw open: teeth between the lips.
  {
    const Vertices open = v.a.shape(s.frames[jaw.first]);
    const int teeth = teeth_pixels(v.r.render(open), mouth_box(v, open));
    std::printf("jaw-open frame: %d teeth-bright pixels in the mouth\n", teeth);
    EXPECT_GT(teeth, 100);
  }
  // Smile: the outer lip corners rise in the image, and the lips' pixels there change.
  {
    const Vertices smiled = v.a.shape(s.frames[smile.first]);
    for (const char* corner : {"8.3", "8.4"}) {
      const double rise = v.r.project(*v.m.fdp_position(corner)).y() -
                          v.r.project(*v.m.fdp_position(corner, smiled)).y();
      std::printf("smile frame: corner %s rises %.1f px\n", corner, rise);
      EXPECT_GT(rise, 4) << corner;
    }
    cv::Mat diff;
    cv::absdiff(neutral, v.r.render(smiled), diff);
    cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
    for (const char* corner : {"8.3", "8.4"}) {
      const Eigen::Vector2d p = v.r.project(*v.m.fdp_position(corner));
      EXPECT_GT(cv::countNonZero(diff(cv::Rect(static_cast<int>(p.x()) - 15,
                                               static_cast<int>(p.y()) - 15, 30, 30)) > 25),
                60)
          << corner;
    }
  }
  // Blink: skin over both pupils.
  {
    const cv::Mat closed = v.at(s.frames[blink.first]);
    for (const char* pupil : {"3.5", "3.6"}) {
      const Eigen::Vector2d px = v.r.project(*v.m.fdp_position(pupil));
      EXPECT_LT(mean_around(neutral, px, 2), 50) << pupil << ": the open eye shows a dark pupil";
      EXPECT_GT(mean_around(closed, px, 2), 100) << pupil << ": the blink's lid is skin";
    }
  }
  // Brow raise: the brow areas change.
  {
    cv::Mat diff;
    cv::absdiff(neutral, v.at(s.frames[brow.first]), diff);
    cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
    for (const char* b : {"4.3", "4.4"}) {
      const Eigen::Vector2d p = v.r.project(*v.m.fdp_position(b));
      const int changed = cv::countNonZero(
          diff(cv::Rect(static_cast<int>(p.x()) - 30, static_cast<int>(p.y()) - 20, 60, 40)) > 25);
      std::printf("brow-raise frame: brow %s, %d pixels changed\n", b, changed);
      EXPECT_GT(changed, 150) << b;
    }
  }
}

// The centroid (pixels) of the pupil-dark pixels around an FDP point.
Eigen::Vector2d pupil_centroid(const cv::Mat& img, const Eigen::Vector2d& around) {
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (int y = static_cast<int>(around.y()) - 22; y <= static_cast<int>(around.y()) + 22; ++y)
    for (int x = static_cast<int>(around.x()) - 30; x <= static_cast<int>(around.x()) + 30; ++x)
      if (grey.at<std::uint8_t>(y, x) < 25) sum += Eigen::Vector2d(x, y), ++n;
  return n ? Eigen::Vector2d(sum / n) : Eigen::Vector2d(-1e6, -1e6);
}

TEST(HeadRendering, YawLeftEyeballMovesTheLeftPupilOnly) {
  HeadView v;
  const cv::Mat neutral = v.at({}), turned = v.at(frame({{23, 30000}}));
  const Eigen::Vector2d lp = v.r.project(*v.m.fdp_position("3.5")),
                        rp = v.r.project(*v.m.fdp_position("3.6"));
  const Eigen::Vector2d left = pupil_centroid(turned, lp) - pupil_centroid(neutral, lp);
  const Eigen::Vector2d right = pupil_centroid(turned, rp) - pupil_centroid(neutral, rp);
  std::printf(
      "yaw_l_eyeball 30000: left pupil centroid moves (%.2f, %.2f) px, right (%.2f, %.2f)\n",
      left.x(), left.y(), right.x(), right.y());
  // 0.3 rad on a 0.22-ES0 eyeball at 134 px per ES0: about 8.7 px, to the image's right
  // (the face's left is +x).
  EXPECT_GT(left.x(), 7.0);
  EXPECT_LT(std::abs(left.y()), 1.0);
  EXPECT_LT(right.norm(), 0.25);
}

TEST(HeadRendering, At45DegreesOfYawTheSilhouetteKeepsItsArea) {
  HeadView v;
  auto area = [&](const cv::Mat& img) {
    const auto& bg = v.o.background;
    const cv::Vec3b b(static_cast<std::uint8_t>(bg[2] * 255 + 0.5),
                      static_cast<std::uint8_t>(bg[1] * 255 + 0.5),
                      static_cast<std::uint8_t>(bg[0] * 255 + 0.5));
    int n = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
        n += std::abs(p[0] - b[0]) + std::abs(p[1] - b[1]) + std::abs(p[2] - b[2]) > 6;
      }
    return n;
  };
  const int frontal = area(v.at({}));
  const int yawed = area(v.at(frame({{49, 78540}})));  // π/4 in 1e-5 rad
  std::printf("silhouette: frontal %d px, 45 deg of yaw %d px (%.0f %%)\n", frontal, yawed,
              100.0 * yawed / frontal);
  EXPECT_GE(yawed, 0.8 * frontal);
}

TEST(Renderer, TexturesComeFromThePhoto) {
  const FaceModel& m = builtin_face();
  RenderOptions o;
  o.width = o.height = 128;
  Renderer r(m, o);
  cv::Mat photo(64, 64, CV_8UC3, cv::Scalar(255, 0, 0));  // pure blue (BGR)
  r.set_texture(photo, m.uvs_top_down());
  const cv::Mat img = r.render(m.vertices);
  const cv::Vec3b c = img.at<cv::Vec3b>(img.rows / 2, img.cols / 2);
  EXPECT_GT(c[0], 240);
  EXPECT_LT(c[1], 15);
  EXPECT_LT(c[2], 15);
  EXPECT_THROW(r.set_texture(photo, {}), Error);
}

// The photo a fitted face plays over loses the face under the mesh (filled from around
// it), keeps every pixel elsewhere, and the face at rest still covers what was filled.
TEST(Renderer, TheBackgroundPhotoLosesTheFaceUnderTheMesh) {
  cv::Mat photo(200, 200, CV_8UC3, cv::Scalar(90, 120, 160));
  cv::circle(photo, {100, 95}, 10, cv::Scalar(0, 0, 0), -1);  // an eye
  const std::vector<Eigen::Vector2d> uv = {{0.25, 0.25}, {0.75, 0.25}, {0.5, 0.8}};
  const cv::Mat before = photo.clone();
  const cv::Mat bg = background_without_face(photo, uv, {{0, 1, 2}});
  ASSERT_EQ(bg.size(), photo.size());
  ASSERT_EQ(bg.type(), photo.type());
  const cv::Vec3b eye = bg.at<cv::Vec3b>(95, 100);
  EXPECT_NEAR(eye[0], 90, 8);
  EXPECT_NEAR(eye[1], 120, 8);
  EXPECT_NEAR(eye[2], 160, 8);
  cv::Mat mask = cv::Mat::zeros(photo.size(), CV_8U);
  const std::array<cv::Point, 3> tri = {cv::Point(50, 50), cv::Point(150, 50), cv::Point(100, 160)};
  cv::fillConvexPoly(mask, tri.data(), 3, 255);
  cv::Mat diff;
  cv::absdiff(photo, bg, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::countNonZero(diff & ~mask), 0) << "nothing outside the face changes";
  EXPECT_EQ(cv::norm(photo, before, cv::NORM_INF), 0) << "the photo itself is left alone";
  EXPECT_EQ(background_without_face(photo, uv, {}).data, photo.data) << "no mesh: the photo";
}

TEST(Renderer, BadOptionsAreRefused) {
  RenderOptions o;
  o.width = 100000;
  EXPECT_THROW(Renderer(builtin_face(), o), Error);
}

class SinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fapkit_sink_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

FapStream jaw_stream(int frames) {
  FapStream s;
  s.fps = 25;
  for (int i = 0; i < frames; ++i) s.frames.push_back(frame({{3, static_cast<float>(40 * i)}}));
  return s;
}

TEST_F(SinkTest, PngFolderHoldsEveryFrameAndFramesDiffer) {
  const FaceAnimator a(builtin_face());
  RenderOptions o;
  o.width = o.height = 96;
  Renderer r(builtin_face(), o);
  auto sink = make_png_sink(dir_ / "frames");
  PlayOptions po;
  po.contact_every = 3;
  const PlaySummary s = play(jaw_stream(10), a, r, *sink, po);
  EXPECT_EQ(s.frames, 10);
  EXPECT_EQ(s.kept.size(), 4u);
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "frames")) n += e.path().extension() == ".png";
  EXPECT_EQ(n, 10);
  const cv::Mat first = cv::imread((dir_ / "frames/frame_00000.png").string());
  const cv::Mat last = cv::imread((dir_ / "frames/frame_00009.png").string());
  EXPECT_LT(psnr(first, last), 40);
  // Nothing but the folder: the temporary was renamed.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), {}), 1);
  const cv::Mat sheet = contact_sheet(s.kept, s.kept_numbers, 2, 64);
  EXPECT_EQ(sheet.cols, 2 * (64 + 4) + 4);
}

TEST_F(SinkTest, AFolderNamedWithATrailingSlashIsThatFolder) {
  const FaceAnimator a(builtin_face());
  RenderOptions o;
  o.width = o.height = 64;
  Renderer r(builtin_face(), o);
  for (int run = 0; run < 2; ++run) {  // made, then replaced
    auto sink = make_png_sink((dir_ / "frames").string() + "/");
    EXPECT_EQ(play(jaw_stream(3 + run), a, r, *sink, {}).frames, 3 + run);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "frames"), {}), 3 + run);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir_), {}), 1);
  }
}

TEST_F(SinkTest, PngFolderRefusesToReplaceOtherFiles) {
  std::ofstream(dir_ / "notes.txt") << "mine";
  EXPECT_THROW(make_png_sink(dir_), Error);
  EXPECT_TRUE(fs::exists(dir_ / "notes.txt"));
}

TEST_F(SinkTest, VideoContainersReadBack) {
  const FaceAnimator a(builtin_face());
  RenderOptions o;
  o.width = o.height = 128;
  Renderer r(builtin_face(), o);
  for (const char* ext : {".mp4", ".avi", ".mkv"}) {
    SCOPED_TRACE(ext);
    const fs::path out = dir_ / (std::string("v") + ext);
    auto sink = make_video_sink(out, 25, {128, 128});
    play(jaw_stream(12), a, r, *sink, {});
    ASSERT_TRUE(fs::exists(out));
    cv::VideoCapture cap(out.string(), cv::CAP_FFMPEG);
    ASSERT_TRUE(cap.isOpened());
    int n = 0;
    cv::Mat f;
    while (cap.read(f)) ++n;
    EXPECT_EQ(n, 12);
  }
  EXPECT_THROW(make_video_sink(dir_ / "v.webm", 25, {128, 128}), Error);
}

TEST(Player, EveryRealSampleFilePlaysOnBothModels) {
  const fs::path samples = test::shared_dir() / "samples" / "fap";
  const fs::path candide = test::shared_dir() / "models" / "candide3.wfm";
  FAPKIT_REQUIRE_SHARED(samples);
  FAPKIT_REQUIRE_SHARED(candide);
  const FaceModel cand = load_face_model(candide.string());
  struct Case {
    const FaceModel* model;
    AnimationMode mode;
  };
  for (const Case& c :
       {Case{&builtin_face(), AnimationMode::Deformation}, Case{&cand, AnimationMode::Deformation},
        Case{&cand, AnimationMode::AnimationUnits}}) {
    const FaceAnimator a(*c.model, c.mode);
    RenderOptions o;
    o.width = o.height = 64;
    Renderer r(*c.model, o);
    for (const auto& e : fs::recursive_directory_iterator(samples)) {
      if (e.path().extension() != ".fap") continue;
      SCOPED_TRACE(e.path().string() + " on " + c.model->name);
      const FapStream s = read_fap_file(e.path());
      double spread = 0;
      for (const FapFrame& f : s.frames) {
        const Vertices v = a.shape(f);
        ASSERT_TRUE(v.allFinite());
        spread = std::max(spread, (v - c.model->vertices).cwiseAbs().maxCoeff());
        const cv::Mat img = r.render(v);
        ASSERT_EQ(img.rows, 64);
      }
      EXPECT_LT(spread, 10 * c.model->fapu().es0) << "animation stays on the scale of the face";
    }
  }
}

}  // namespace
}  // namespace fapkit
