#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "fapkit/fap/error.h"
#include "fapkit/fap/fap_io.h"

namespace fapkit {
namespace {

FapStream random_stream(unsigned seed, int frames) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> bit(0, 3);
  std::uniform_real_distribution<float> value(-1000, 1000);
  FapStream s;
  s.name = "random stream";
  s.fps = 12.5;
  for (int i = 0; i < frames; ++i) {
    FapFrame f;
    f.number = i * 40;
    for (int fap = 3; fap <= kNumFaps; ++fap)
      if (bit(rng) == 0) f.set(fap, i % 2 ? value(rng) : std::round(value(rng)));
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

TEST(FapWriter, KeepsAnExplicitZeroMasked) {
  FapStream s;
  FapFrame f;
  f.set(3, 0);
  s.frames.push_back(f);
  const FapStream back = read_fap(write_fap(s));
  EXPECT_TRUE(back.frames[0].has(3));  // Xface's writer would lose it
}

TEST(FapWriter, SanitisesNewlinesInTheName) {
  FapStream s;
  s.name = "two\nlines";
  EXPECT_EQ(read_fap(write_fap(s)).name, "two lines");
}

TEST(FapWriter, FileWriteIsAtomicAndFailsCleanly) {
  const auto dir = std::filesystem::temp_directory_path() / ("fapkit_writer_test_" + std::to_string(::getpid()));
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
