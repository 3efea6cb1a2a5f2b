// Every real .fap file in ../shared/samples/fap/ parses, with counts and a few values
// checked against the files themselves.
#include <gtest/gtest.h>

#include "fapkit/fap/fap_io.h"
#include "fapkit/fap/validate.h"
#include "shared_data.h"

namespace fapkit {
namespace {

const std::filesystem::path kSamples = test::shared_dir() / "samples" / "fap";

FapStream read_sample(const std::string& rel, FapReadReport* r = nullptr) {
  return read_fap_file(kSamples / rel, {}, r);
}

TEST(FapSamples, EveryFileParsesAndRoundTrips) {
  FAPKIT_REQUIRE_SHARED(kSamples);
  int n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(kSamples)) {
    if (e.path().extension() != ".fap") continue;
    SCOPED_TRACE(e.path().string());
    FapReadReport r;
    const FapStream s = read_fap_file(e.path(), {}, &r);
    EXPECT_FALSE(s.frames.empty());
    EXPECT_EQ(r.declared_frames, static_cast<std::int64_t>(s.frames.size()));
    // Real files hold integer values: written and read back, only the name changes,
    // made one token ("AU Interpolation" -> "AU_Interpolation").
    FapStream expected = s;
    expected.name = fap_header_name(s.name);
    EXPECT_EQ(read_fap(write_fap(s)), expected);
    ++n;
  }
  EXPECT_GE(n, 8);
}

TEST(FapSamples, XfaceJoy) {
  FAPKIT_REQUIRE_SHARED(kSamples);
  FapReadReport r;
  const FapStream s = read_sample("xface/joy.fap", &r);
  EXPECT_EQ(s.name, "C:\\Users\\balci\\Work\\FACE\\exml2fap\\files\\TempFile");
  EXPECT_EQ(s.fps, 25);
  ASSERT_EQ(s.frames.size(), 108u);
  EXPECT_EQ(s.frames[0].mask.count(), 42u);
  EXPECT_EQ(s.frames[0].get(4), 10);
  EXPECT_EQ(s.frames[0].get(8), 10);
  EXPECT_EQ(s.frames[1].get(4), 8);
  EXPECT_EQ(s.frames[1].get(6), 1);
  EXPECT_EQ(s.frames[107].number, 107);
  EXPECT_EQ(r.numbering, FrameNumbering::ZeroBased);
}

TEST(FapSamples, VrengJagVersion20AllFaps) {
  FAPKIT_REQUIRE_SHARED(kSamples);
  FapReadReport r;
  const FapStream s = read_sample("vreng/jag.fap", &r);
  EXPECT_EQ(r.version, "2.0");
  EXPECT_EQ(s.fps, 5);
  ASSERT_EQ(s.frames.size(), 169u);
  EXPECT_EQ(s.frames[0].mask.count(), 66u);
  EXPECT_EQ(s.frames[0].get(3), 57);
  EXPECT_EQ(s.frames[0].get(4), 26);
  EXPECT_EQ(s.frames[0].get(5), -114);
  EXPECT_EQ(s.frames[168].get(3), 271);
  EXPECT_EQ(s.frames[168].get(68), 0);
}

TEST(FapSamples, VrengAngerAndEyes) {
  FAPKIT_REQUIRE_SHARED(kSamples);
  FapStream s = read_sample("vreng/anger.fap");
  ASSERT_EQ(s.frames.size(), 23u);
  EXPECT_EQ(s.frames[1].get(32), -18);
  EXPECT_EQ(s.frames[1].get(38), 9);
  FapReadReport r;
  s = read_sample("vreng/eyes.fap", &r);
  EXPECT_EQ(s.fps, 2);
  EXPECT_EQ(s.frames.size(), 52u);
  EXPECT_EQ(r.numbering, FrameNumbering::OneBased);
}

TEST(FapSamples, VrengFearStartsWithAComment) {
  FAPKIT_REQUIRE_SHARED(kSamples);
  FapReadReport r;
  const FapStream s = read_sample("vreng/S100_fear.fap", &r);
  EXPECT_EQ(s.frames.size(), 14u);
  EXPECT_EQ(r.numbering, FrameNumbering::ZeroBased);
  EXPECT_EQ(s.name, "S100_fearFAPs.txt.fap");
  EXPECT_EQ(s.frames[1].get(51), -17);
  EXPECT_EQ(s.frames[2].get(31), -19);
  EXPECT_EQ(s.frames[2].get(33), 19);
  EXPECT_TRUE(validate(s, &r).empty());
}

TEST(FapSamples, GretaSingleValueFap1And69TokenMask) {
  FAPKIT_REQUIRE_SHARED(kSamples);
  FapReadReport r;
  FapStream s = read_sample("greta/UniqueId_214.fap", &r);
  ASSERT_EQ(s.frames.size(), 1u);
  EXPECT_TRUE(s.frames[0].has(1));
  EXPECT_EQ(r.fap1_fields, 1);
  EXPECT_EQ(r.warnings.size(), 1u);  // the 69th mask token
  s = read_sample("greta/AU Interpolation_1111.fap");
  EXPECT_EQ(s.name, "AU Interpolation_1111.fap");
  EXPECT_EQ(s.frames[0].mask.count(), 4u);
  EXPECT_TRUE(s.frames[0].has(19));
  EXPECT_TRUE(s.frames[0].has(22));
}

}  // namespace
}  // namespace fapkit
