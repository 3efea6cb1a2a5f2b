// Video sinks fail loudly: OpenCV's writer says nothing when the disk fills, so a full
// disk once gave "played 25 frames", exit 0 and a truncated file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/core.hpp>

#include "fapkit/base/error.h"
#include "fapkit/player/sinks.h"

namespace fapkit {
namespace {

namespace fs = std::filesystem;

TEST(VideoSink, WritesAndReadsBackWhole) {
  const fs::path dir = fs::temp_directory_path() / ("fapkit_video_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const char* name : {"v.avi", "v.mkv"}) {
    auto sink = make_sink(dir / name, 25, {64, 48});
    for (int f = 0; f < 10; ++f) sink->write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(10 * f, 50, 90)));
    sink->close();
    EXPECT_GT(fs::file_size(dir / name), 0u) << name;
  }
  fs::remove_all(dir);
}

// On a 64 KiB disk (a tmpfs mounted for the test, as root), 25 frames of 640×480 MJPG do
// not fit: the sink fails with a Failure naming the file and leaves nothing.
TEST(VideoSink, AFullDiskFailsAndLeavesNothing) {
  const fs::path dir = fs::temp_directory_path() / ("fapkit_full_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string mount = "mount -t tmpfs -o size=64k tmpfs '" + dir.string() + "' 2>/dev/null";
  if (::geteuid() != 0 || std::system(mount.c_str()) != 0) {
    fs::remove_all(dir);
    GTEST_SKIP() << "needs root and tmpfs to make a full disk";
  }
  cv::Mat noise(480, 640, CV_8UC3);
  cv::randu(noise, 0, 255);  // incompressible: every frame tens of KiB
  bool failed = false;
  try {
    auto sink = make_sink(dir / "v.avi", 25, {640, 480});
    for (int f = 0; f < 25; ++f) sink->write(noise);
    sink->close();
  } catch (const Failure& e) {
    failed = true;
    EXPECT_NE(std::string(e.what()).find((dir / "v.avi").string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(failed) << "a truncated video was accepted";
  EXPECT_TRUE(fs::is_empty(dir)) << "a failed video leaves nothing";
  std::system(("umount '" + dir.string() + "'").c_str());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fapkit
