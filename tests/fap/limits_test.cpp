// The limits that protect memory and time: each names the file, the size found, the
// limit and the option that raises it, and each reader checks before it allocates.
#include "fapkit/base/limits.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "error_message.h"
#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/fap/ops.h"
#include "scoped_limits.h"

namespace fapkit {
namespace {

using test::message_of;

std::string mask_with(int fap) {
  std::string m;
  for (int i = 1; i <= kNumFaps; ++i) m += i == fap ? "1 " : "0 ";
  return m + "\n";
}

TEST(Limits, DefaultsAreGenerousButFinite) {
  const Limits d;
  EXPECT_EQ(d.frames, 1'000'000);
  EXPECT_EQ(d.vertices, 1'000'000);
  EXPECT_EQ(d.image_side, 16'384);
  EXPECT_EQ(d.file_bytes, std::uint64_t{1} << 30);
}

TEST(Limits, MessagesNameFileSizeLimitAndOption) {
  Limits l;
  l.frames = 10;
  l.vertices = 5;
  l.image_side = 100;
  l.file_bytes = 3;
  const test::ScopedLimits scoped(l);
  EXPECT_EQ(message_of([] { check_frames(11, "a.fap", 7); }),
            "a.fap:7: too many frames (11; the limit is 10, raise it with --max-frames)");
  EXPECT_NO_THROW(check_frames(10, "a.fap"));
  EXPECT_EQ(message_of([] { check_vertices(6, "m.json"); }),
            "m.json: too many vertices (6; the limit is 5, raise it with --max-vertices)");
  EXPECT_EQ(message_of([] { check_image_size(100, 101, "p.png"); }),
            "p.png: image too large (100x101; the limit is 100 pixels per side, raise it with "
            "--max-image-size)");
  EXPECT_EQ(message_of([] { check_image_size(0, 10, "p.png"); }),
            "p.png: image size 0x10 is not positive");
  {
    Limits huge = l;  // sides within the limit, their product past what an int64 holds
    huge.image_side = std::int64_t{1} << 40;
    huge.image_pixels = std::int64_t{1} << 60;
    const test::ScopedLimits wide(huge);
    EXPECT_EQ(
        message_of([] { check_image_size(std::int64_t{1} << 35, std::int64_t{1} << 35, "q"); }),
        "q: image too large (34359738368x34359738368; the limit is 1152921504606846976 "
        "pixels, raise it with --max-image-pixels)");
    EXPECT_NO_THROW(check_image_size(std::int64_t{1} << 30, std::int64_t{1} << 30, "q"));
  }
  EXPECT_EQ(message_of([] { check_file_bytes(4, "f"); }),
            "f: file too large (4 bytes; the limit is 3 bytes, raise it with --max-file-size)");
}

TEST(Limits, FapReaderStopsAtTheFrameLimit) {
  const std::string m = mask_with(3);
  const std::string text = "2.1 x 25 3\n" + m + "0 1\n" + m + "1 2\n" + m + "2 3\n";
  Limits l;
  l.frames = 2;
  {
    const test::ScopedLimits scoped(l);
    EXPECT_EQ(message_of([&] { read_fap(text, "t.fap"); }),
              "t.fap:7: too many frames (3; the limit is 2, raise it with --max-frames)");
  }
  l.frames = 3;
  const test::ScopedLimits scoped(l);
  EXPECT_EQ(read_fap(text, "t.fap").frames.size(), 3u);
}

TEST(Limits, ReadFileRefusesLargerFilesWithoutReadingThem) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("fapkit_limits_" + std::to_string(::getpid()) + ".txt");
  std::ofstream(path) << "0123456789";
  Limits l;
  l.file_bytes = 9;
  {
    const test::ScopedLimits scoped(l);
    EXPECT_EQ(
        message_of([&] { read_file(path); }),
        path.string() +
            ": file too large (10 bytes; the limit is 9 bytes, raise it with --max-file-size)");
  }
  EXPECT_EQ(read_file(path), "0123456789");
  std::filesystem::remove(path);
}

// A header claiming a frame rate of 1e-6 stretches 2 frames over 23 days: resampling
// it to 1000 fps would allocate 2·10^9 frames; the limit refuses it first.
TEST(Limits, ResamplingCannotExplodeTheFrameCount) {
  const std::string m = mask_with(3);
  const FapStream s = read_fap("2.1 slow 0.01 2\n" + m + "0 1\n" + m + "1 2\n", "slow.fap");
  EXPECT_EQ(message_of([&] { resample(s, 1e6); }),
            "resampling 'slow' to 1e+06 fps: too many frames (200000000; the limit is 1000000, "
            "raise it with "
            "--max-frames)");
  EXPECT_EQ(resample(s, 0.02).frames.size(), 4u);
}

}  // namespace
}  // namespace fapkit
