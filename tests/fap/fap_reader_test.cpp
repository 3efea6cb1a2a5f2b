#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fapkit/base/error.h"
#include "fapkit/fap/fap_io.h"

namespace fapkit {
namespace {

// A 68-bit mask line with the given FAPs set.
std::string mask(std::initializer_list<int> faps, int tokens = 68) {
  std::string s;
  for (int i = 1; i <= tokens; ++i) {
    bool on = false;
    for (int f : faps) on |= f == i;
    s += on ? "1" : "0";
    s += i < tokens ? " " : "\n";
  }
  return s;
}

std::string error_of(const std::string& text) {
  try {
    read_fap(text, "t.fap");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(FapReader, ReadsAStandardFile) {
  FapReadReport r;
  const FapStream s = read_fap(
      "2.1 smile 25 2\n" + mask({3, 53}) + "0 120 -30\n" + mask({3}) + "1 60\n", "t.fap", {}, &r);
  EXPECT_EQ(r.version, "2.1");
  EXPECT_TRUE(r.had_header);
  EXPECT_EQ(s.name, "smile");
  EXPECT_EQ(s.fps, 25);
  ASSERT_EQ(s.frames.size(), 2u);
  EXPECT_TRUE(s.frames[0].has(3));
  EXPECT_TRUE(s.frames[0].has(53));
  EXPECT_EQ(s.frames[0].get(3), 120);
  EXPECT_EQ(s.frames[0].get(53), -30);
  EXPECT_FALSE(s.frames[1].has(53));  // masks change per frame
  EXPECT_EQ(s.frames[1].get(53), 0);
  EXPECT_EQ(s.frames[1].number, 1);
  EXPECT_EQ(r.numbering, FrameNumbering::ZeroBased);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(FapReader, AcceptsCrlfTabsTrailingSpacesNoFinalNewline) {
  std::string m = mask({3, 4});
  m.pop_back();
  const FapStream s = read_fap("2.0 x 10 1\r\n" + m + "  \r\n0\t5\t-7  ");
  ASSERT_EQ(s.frames.size(), 1u);
  EXPECT_EQ(s.frames[0].get(4), -7);
}

TEST(FapReader, AcceptsCommentsAnywhere) {
  const FapStream s = read_fap("# made by hand\n2.1 x 25 1\n# between\n" + mask({3}) +
                               "   # indented\n\n0 9\n# end");
  ASSERT_EQ(s.frames.size(), 1u);
  EXPECT_EQ(s.frames[0].get(3), 9);
}

TEST(FapReader, NameWithSpacesOrWindowsPath) {
  EXPECT_EQ(read_fap("2.1 AU Interpolation_1111.fap 25 1\n" + mask({3}) + "0 1\n").name,
            "AU Interpolation_1111.fap");
  EXPECT_EQ(read_fap("2.1 C:\\Users\\a b\\x 25 1\n" + mask({3}) + "0 1\n").name,
            "C:\\Users\\a b\\x");
  EXPECT_EQ(read_fap("2.1 25 1\n" + mask({3}) + "0 1\n").name, "");
}

TEST(FapReader, AcceptsHeaderlessStream) {
  FapReadReport r;
  const FapStream s = read_fap(mask({3}) + "0 1\n" + mask({3}) + "1 2\n", "t", {}, &r);
  EXPECT_FALSE(r.had_header);
  ASSERT_EQ(s.frames.size(), 2u);
  EXPECT_EQ(s.frames[1].get(3), 2);
}

TEST(FapReader, IgnoresTokensPastThe68th) {
  FapReadReport r;
  std::string m = mask({3});
  m.insert(m.size() - 1, " 1");
  const FapStream s = read_fap("2.1 x 25 1\n" + m + "0 4\n", "t", {}, &r);
  EXPECT_EQ(s.frames[0].mask.count(), 1u);
  EXPECT_EQ(r.warnings.size(), 1u);
}

TEST(FapReader, Fap1And2SingleOrMultiField) {
  // FAP 1 one value, FAP 2 one value.
  FapStream s = read_fap("2.1 x 25 1\n" + mask({1, 2, 3}) + "0 7 3 100\n");
  EXPECT_EQ(s.frames[0].viseme.select1, 7);
  EXPECT_EQ(s.frames[0].expression.select1, 3);
  EXPECT_EQ(s.frames[0].get(3), 100);
  // FAP 1 four fields, FAP 2 six fields.
  s = read_fap("2.1 x 25 1\n" + mask({1, 2, 3}) + "0 1 2 30 1 4 40 5 50 1 0 100\n");
  EXPECT_EQ(s.frames[0].viseme, (Viseme{1, 2, 30, 1}));
  EXPECT_EQ(s.frames[0].expression, (Expression{4, 40, 5, 50, 1, 0}));
  EXPECT_EQ(s.frames[0].get(3), 100);
  // FAP 1 four fields, FAP 2 one.
  s = read_fap("2.1 x 25 1\n" + mask({1, 2}) + "0 1 2 30 1 6\n");
  EXPECT_EQ(s.frames[0].viseme.blend, 30);
  EXPECT_EQ(s.frames[0].expression.select1, 6);
  // Only FAP 2, six fields.
  s = read_fap("2.1 x 25 1\n" + mask({2}) + "0 1 63 0 0 1 1\n");
  EXPECT_EQ(s.frames[0].expression.intensity1, 63);
}

TEST(FapReader, AcceptsFloats) {
  const FapStream s = read_fap("2.1 x 25 1\n" + mask({3, 4}) + "0 12.5 -3e1\n");
  EXPECT_FLOAT_EQ(s.frames[0].get(3), 12.5f);
  EXPECT_FLOAT_EQ(s.frames[0].get(4), -30.f);
}

TEST(FapReader, Times20Switch) {
  FapReadOptions o;
  o.values_x20 = true;
  const FapStream s = read_fap("2.0 x 5 1\n" + mask({3}) + "0 -7716\n", "t", o);
  EXPECT_FLOAT_EQ(s.frames[0].get(3), -385.8f);
}

TEST(FapReader, DetectsFrameNumbering) {
  auto numbering = [](const std::string& body) {
    FapReadReport r;
    read_fap("2.1 x 25 3\n" + body, "t", {}, &r);
    return r.numbering;
  };
  const std::string m = mask({3});
  EXPECT_EQ(numbering(m + "1 0\n" + m + "2 0\n" + m + "3 0\n"), FrameNumbering::OneBased);
  EXPECT_EQ(numbering(m + "0 0\n" + m + "40 0\n" + m + "80 0\n"), FrameNumbering::Milliseconds);
  EXPECT_EQ(numbering(m + "0 0\n" + m + "0 0\n" + m + "0 0\n"), FrameNumbering::Constant);
  EXPECT_EQ(numbering(m + "5 0\n" + m + "3 0\n" + m + "9 0\n"), FrameNumbering::Irregular);
}

TEST(FapReader, WarnsWhenDeclaredCountDiffers) {
  FapReadReport r;
  read_fap("2.1 x 25 5\n" + mask({3}) + "0 0\n", "t", {}, &r);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("declares 5"), std::string::npos);
}

TEST(FapReader, AbsurdDeclaredCountDoesNotAllocate) {
  const FapStream s = read_fap("2.1 x 25 2147483648\n" + mask({3}) + "0 0\n");
  EXPECT_EQ(s.frames.size(), 1u);
  EXPECT_LT(s.frames.capacity(), 100u);
}

TEST(FapReader, ErrorsNameFileLineAndWhatWasExpected) {
  EXPECT_EQ(
      error_of("2.1 x 25 1\n" + mask({3, 4}) + "0 1\n"),
      "t.fap:3: expected 3 tokens on the value line (frame number, then 2 FAP values), found 2");
  EXPECT_EQ(
      error_of("2.1 x 25 1\n" + mask({3}) + "0 1 2\n"),
      "t.fap:3: expected 2 tokens on the value line (frame number, then 1 FAP values), found 3");
  EXPECT_EQ(error_of("2.1 x 25 1\n0 1 0\n0 1\n"),
            "t.fap:2: expected a mask line of 68 bits (0 or 1), found 3 tokens");
  EXPECT_EQ(error_of("2.1 x 25 1\n" + mask({3}) + "0 abc\n"),
            "t.fap:3: expected a number for FAP 3 (open_jaw), found 'abc'");
  EXPECT_EQ(error_of("2.1 x 25 1\n" + mask({3}) + "0 nan\n"),
            "t.fap:3: expected a number for FAP 3 (open_jaw), found 'nan'");
  EXPECT_EQ(error_of("2.1 x 25 1\n" + mask({3})),
            "t.fap:2: mask line without a value line after it (truncated file?)");
  EXPECT_EQ(error_of("hello world\n"),
            "t.fap:1: expected a header '<version> <name> <fps> <frames>' or a mask line of 68 "
            "bits, found 'hello world'");
  EXPECT_EQ(error_of("2.1 x 0 1\n"),
            "t.fap:1: expected a frame rate within 0.01..1e6 as the header's second-to-last field, found '0'");
  EXPECT_EQ(error_of("2.1 x 25 -1\n"),
            "t.fap:1: expected a frame count (integer ≥ 0) as the header's last field, found '-1'");
  EXPECT_EQ(error_of("abc x 25 1\n"),
            "t.fap:1: expected a header '<version> <name> <fps> <frames>' or a mask line of 68 "
            "bits, found 'abc x 25 1'");
  std::string bad = mask({3});
  bad[0] = '2';
  EXPECT_EQ(error_of("2.1 x 25 1\n" + bad + "0 1\n"),
            "t.fap:2: expected mask bit 0 or 1 for FAP 1, found '2'");
  EXPECT_EQ(error_of("2.1 x 25 1\n" + mask({1}) + "0 1 2\n"),
            "t.fap:3: expected 1 plus the FAP 1/2 fields tokens on the value line (frame number, "
            "then 0 FAP values), found 3");
}

TEST(FapReader, EmptyInputIsAnError) {
  EXPECT_EQ(error_of(""), "t.fap: empty: no header and no frames");
  EXPECT_EQ(error_of("# only a comment\n\n"), "t.fap: empty: no header and no frames");
  // A header that declares no frames is a stream, not an empty file.
  EXPECT_TRUE(read_fap("2.1 x 25 0\n").frames.empty());
}

// Stray lines before or between frames (a lone number, a timestamp, a word) are skipped
// with a warning naming the line; the frames around them are read.
TEST(FapReader, StrayLinesAreSkippedWithAWarning) {
  const std::string text =
      "2.1 x 25 2\n"
      "100\n" +
      mask({3}) +
      "0 5\n"
      "00:00:00.040\n"
      "next\n" +
      mask({3}) + "1 7\n";
  FapReadReport r;
  const FapStream s = read_fap(text, "t.fap", {}, &r);
  ASSERT_EQ(s.frames.size(), 2u);
  EXPECT_EQ(s.frames[0].get(3), 5);
  EXPECT_EQ(s.frames[1].get(3), 7);
  EXPECT_EQ(r.skipped_lines, (std::vector<std::int64_t>{2, 5, 6}));
  ASSERT_EQ(r.warnings.size(), 3u);
  EXPECT_EQ(r.warnings[1],
            "line 5: skipped, neither a header, a mask nor a value line: '00:00:00.040'");
  // Before a headerless stream too.
  EXPECT_EQ(read_fap("stray\n" + mask({3}) + "0 5\n", "t.fap", {}, &r).frames.size(), 1u);
  EXPECT_EQ(r.skipped_lines, (std::vector<std::int64_t>{1}));
  // Strict mode refuses them.
  FapReadOptions strict;
  strict.strict = true;
  try {
    read_fap(text, "t.fap", strict);
    FAIL() << "strict mode accepted a stray line";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "t.fap:2: expected a header, a mask line of 68 bits or a value line, found '100'");
  }
}

TEST(FapReader, StreamOverloadMatchesTextOverload) {
  const std::string text = "2.1 x 25 1\n" + mask({3}) + "0 5\n";
  std::istringstream in(text);
  EXPECT_EQ(read_fap(in, "s"), read_fap(text));
}

TEST(FapReader, MissingFileNamesIt) {
  try {
    read_fap_file("/nonexistent/x.fap");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/x.fap: cannot open for reading");
  }
}

}  // namespace
}  // namespace fapkit

namespace fapkit {
namespace {

// Inputs the fuzzer found (fuzz/fap_reader_fuzz.cpp): each must read, and round-trip.
TEST(FapReaderRegressions, FuzzFindingsRoundTrip) {
  const auto dir = std::filesystem::path(FAPKIT_SOURCE_DIR) / "tests" / "fap" / "regressions";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    SCOPED_TRACE(e.path().string());
    std::ifstream in(e.path(), std::ios::binary);
    const std::string text{std::istreambuf_iterator<char>(in), {}};
    // Each file here is an input the reader once mishandled and must accept; what it
    // accepts, written and read again, writes the same text.
    FapStream s;
    ASSERT_NO_THROW(s = read_fap(text, "r"));
    const std::string once = write_fap(s);
    EXPECT_EQ(write_fap(read_fap(once, "again")), once);
    EXPECT_EQ(read_fap(once, "again").frames.size(), s.frames.size());
    ++n;
  }
  EXPECT_GE(n, 1);
}

TEST(FapReader, CarriageReturnsInANameAreDropped) {
  std::string m(135, ' ');
  for (int i = 0; i < 68; ++i) m[2 * i] = i == 2 ? '1' : '0';
  EXPECT_EQ(read_fap("2.1 a\r\rb # c 25 1\n" + m + "\n0 1\n").name, "ab # c");
}

}  // namespace
}  // namespace fapkit
