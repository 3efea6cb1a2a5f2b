// Tracking on synthetic sequences with known ground truth.
#include "fapkit/analysis/track.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "fapkit/app/synth_run.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/error.h"

namespace fapkit {
namespace {

namespace fs = std::filesystem;

class TrackTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest runs each test in its own process, in parallel.
    dir_ = fs::temp_directory_path() / ("fapkit_track_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    SynthRunOptions o;
    o.dir = dir_;
    o.synth.persons = 1;
    o.synth.expressions = {"surprise"};
    o.synth.outlier_share = 0;
    run_synth(o);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
};
fs::path TrackTest::dir_;

TEST_F(TrackTest, FollowsTheGroundTruthAndDeformationHelps) {
  const Dataset d = read_dataset(dir_ / "manifest.json");
  ASSERT_EQ(d.items.size(), 1u);
  const fs::path seq = d.root / d.items[0].id;
  const FittedFace init = read_fitted_face_file(seq / "fitted_truth.json");
  const DynamicModel truth = read_dynamic_model_file(seq / "truth.json");
  FrameSource a((seq / "frames").string());
  TrackSummary summary;
  const DynamicModel with = track(a, builtin_face(), init, {}, &summary);
  EXPECT_EQ(with.frames.size(), truth.frames.size());
  EXPECT_TRUE(summary.warnings.empty());
  TrackOptions plain;
  plain.deform = false;
  FrameSource b((seq / "frames").string());
  const DynamicModel without = track(b, builtin_face(), init, plain);
  const auto e_with = tracking_error(with, truth), e_without = tracking_error(without, truth);
  EXPECT_NEAR(e_with[0], 0, 1e-3);  // frame 0 is the fitted neutral
  // The jaw drops tens of pixels; the tracked nodes stay within a couple of pixels.
  const double motion = (truth.frames.back() - truth.frames.front()).rowwise().norm().maxCoeff();
  EXPECT_GT(motion, 20);
  EXPECT_LT(e_with.back(), 2.5);
  EXPECT_LE(e_with.back(), e_without.back());
}

TEST_F(TrackTest, DynamicModelRoundTripsThroughJson) {
  const DynamicModel truth = read_dynamic_model_file(dir_ / "p00_surprise" / "truth.json");
  const DynamicModel back = read_dynamic_model(write_dynamic_model(truth, &builtin_face()));
  ASSERT_EQ(back.frames.size(), truth.frames.size());
  EXPECT_TRUE(back.frames.back().isApprox(truth.frames.back(), 1e-3));
  EXPECT_EQ(back.expression, "surprise");
}

TEST_F(TrackTest, ReportsDuplicatedAndBlackFrames) {
  const fs::path src = dir_ / "p00_surprise" / "frames";
  const fs::path odd = dir_ / "odd";
  fs::create_directories(odd);
  fs::copy_file(src / "frame_00000.png", odd / "a0.png");
  fs::copy_file(src / "frame_00000.png", odd / "a1.png");
  cv::imwrite((odd / "a2.png").string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(0, 0, 0)));
  FrameSource frames(odd.string());
  TrackSummary s;
  track(frames, builtin_face(), read_fitted_face_file(dir_ / "p00_surprise" / "fitted_truth.json"), {}, &s);
  ASSERT_EQ(s.warnings.size(), 3u);
  EXPECT_NE(s.warnings[0].find("a1.png: same as the previous frame"), std::string::npos) << s.warnings[0];
  EXPECT_NE(s.warnings[1].find("a2.png: black frame"), std::string::npos) << s.warnings[1];
  EXPECT_NE(s.warnings[2].find("a2.png: every node lost"), std::string::npos) << s.warnings[2];
}

TEST(Track, ErrorIsEquationOne) {
  DynamicModel a, b;
  Points2 p(2, 2), q(2, 2);
  p << 0, 0, 10, 10;
  q << 3, 4, 10, 10;
  a.frames = {p};
  b.frames = {q};
  EXPECT_DOUBLE_EQ(tracking_error(a, b)[0], 2.5);  // (5 + 0) / 2
}

TEST(Track, BadInputsAreNamed) {
  EXPECT_THROW(FrameSource("/nonexistent/video.mp4"), Error);
  const fs::path empty = fs::temp_directory_path() / ("fapkit_empty_frames_" + std::to_string(::getpid()));
  fs::create_directories(empty);
  EXPECT_THROW(FrameSource(empty.string()), Error);
  fs::remove_all(empty);
  FittedFace f;
  f.positions.resize(3, 3);
  EXPECT_THROW(check_matches(f, builtin_face(), "x.json"), Error);
  EXPECT_THROW(read_fitted_face(R"({"format":"fapkit.fitted","version":1,"image_size":[0,0],"positions":[]})"), Error);
  EXPECT_THROW(read_dynamic_model(R"({"format":"fapkit.track","frames":[{"positions":[[1]]}]})"), Error);
}

}  // namespace
}  // namespace fapkit

namespace fapkit {
namespace {

TEST(FrameSource, ReportsDroppedAndOutOfOrderFrames) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("fapkit_frames_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const cv::Mat img(48, 64, CV_8UC3, cv::Scalar(90, 90, 90));
  for (const char* n : {"f9.png", "f10.png", "f11.png", "f14.png"}) cv::imwrite((dir / n).string(), img);
  FrameSource frames(dir.string());
  ASSERT_EQ(frames.warnings().size(), 2u);
  EXPECT_NE(frames.warnings()[0].find("order of their numbers"), std::string::npos) << frames.warnings()[0];
  EXPECT_NE(frames.warnings()[1].find("f14.png: 2 frame(s) missing"), std::string::npos) << frames.warnings()[1];
  cv::Mat f;
  ASSERT_TRUE(frames.next(f));
  EXPECT_EQ(frames.current_name(), "f9.png");  // by number: 9, 10, 11, 14
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fapkit
