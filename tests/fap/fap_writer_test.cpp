#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "fapkit/base/error.h"
#include "fapkit/fap/fap_io.h"

namespace fapkit {
namespace {

FapStream random_stream(unsigned seed, int frames) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> bit(0, 3);
  std::uniform_real_distribution<float> value(-1000, 1000);
  FapStream s;
  s.name = "random_stream";
  s.fps = 12;
  for (int i = 0; i < frames; ++i) {
    FapFrame f;
    f.number = i * 40;
    for (int fap = 3; fap <= kNumFaps; ++fap)
      if (bit(rng) == 0) f.set(fap, std::round(value(rng)));
    if (i % 3 == 0) {
      f.mask.set(0);
      f.viseme = {i % 15, 2, 40, 1};
    }
    if (i % 4 == 0) {
      f.mask.set(1);
      f.expression = {1, 63, 2, 10, 1, 0};
    }
    s.frames.push_back(f);
  }
  return s;
}

TEST(FapWriter, WritesStandard21) {
  FapStream s;
  s.name = "jaw";
  s.fps = 25;
  FapFrame f;
  f.set(3, 512);
  s.frames.push_back(f);
  const std::string text = write_fap(s);
  EXPECT_EQ(text.substr(0, text.find('\n')), "2.1 jaw 25 1");
  EXPECT_NE(text.find("\n0 512\n"), std::string::npos);
}

TEST(FapWriter, RoundTripsExactly) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const FapStream s = random_stream(seed, 50);
    const FapStream back = read_fap(write_fap(s));
    EXPECT_EQ(back, s) << "seed " << seed;
  }
}

// A rate the reader refuses is not written: the file would be one no reader takes.
TEST(FapWriter, RefusesARateNoReaderTakes) {
  FapStream s = random_stream(4, 2);
  for (double fps : {2.5e-5, 0.0, -25.0, 2e6, std::nan("")}) {
    s.fps = fps;
    EXPECT_THROW(write_fap(s), Error) << fps;
  }
  s.fps = kMinFapFps;
  EXPECT_DOUBLE_EQ(read_fap(write_fap(s)).fps, kMinFapFps);
}

TEST(FapWriter, KeepsAnExplicitZeroMasked) {
  FapStream s;
  FapFrame f;
  f.set(3, 0);
  s.frames.push_back(f);
  const FapStream back = read_fap(write_fap(s));
  EXPECT_TRUE(back.frames[0].has(3));  // Xface's writer would lose it
}

TEST(FapWriter, TheNameIsOneToken) {
  FapStream s;
  s.name = "two\nlines  and\tspaces ";
  EXPECT_EQ(read_fap(write_fap(s)).name, "two_lines_and_spaces");
  s.name = " \r ";
  EXPECT_EQ(read_fap(write_fap(s)).name, "fapkit");
  EXPECT_EQ(fap_header_name("", "my clip"), "my_clip");
}

TEST(FapWriter, ValuesAreWrittenAsIntegers) {
  FapStream s;
  s.name = "x";
  FapFrame f;
  f.set(3, 0.08f);
  f.set(4, -0.31357673f);
  f.set(5, 2.5f);
  f.set(6, -2.5f);
  f.set(7, 1e12f);
  s.frames.push_back(f);
  const std::string text = write_fap(s);
  EXPECT_EQ(text.substr(text.rfind('\n', text.size() - 2) + 1), "0 0 0 3 -3 2147483647\n");
  EXPECT_EQ(fap_values_rounded(s), 4);
  EXPECT_EQ(fap_integer(-0.4f), 0);
}

TEST(FapWriter, FpsIsAnIntegerWhenItIsOne) {
  FapStream s;
  s.name = "x";
  s.fps = 25.0;
  EXPECT_EQ(write_fap(s).substr(0, 11), "2.1 x 25 0\n");
  EXPECT_TRUE(fap_write_warnings(s).empty());
  s.fps = 29.97;
  EXPECT_EQ(write_fap(s).substr(0, 14), "2.1 x 29.97 0\n");
  ASSERT_EQ(fap_write_warnings(s).size(), 1u);
  EXPECT_NE(fap_write_warnings(s)[0].find("29.97"), std::string::npos);
}

TEST(FapWriter, AnUnnamedStreamIsNamedAfterItsFile) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("fapkit_writer_name_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  FapStream s;
  write_fap_file(dir / "my clip.fap", s);
  EXPECT_EQ(read_fap_file(dir / "my clip.fap").name, "my_clip");
  std::filesystem::remove_all(dir);
}

TEST(FapWriter, FileWriteIsAtomicAndFailsCleanly) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("fapkit_writer_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const FapStream s = random_stream(7, 3);
  write_fap_file(dir / "a.fap", s);
  EXPECT_EQ(read_fap_file(dir / "a.fap"), s);
  EXPECT_THROW(write_fap_file(dir / "missing" / "b.fap", s), Error);
  // Nothing but the one file: no temporary left behind.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fapkit
