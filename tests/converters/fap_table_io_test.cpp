#include "fapkit/converters/fap_table_io.h"

#include <gtest/gtest.h>

#include "fapkit/base/error.h"
#include "fapkit/fap/fap_io.h"
#include "shared_data.h"

namespace fapkit {
namespace {

FapStream sample() {
  FapStream s;
  s.name = "sample, with comma";
  s.fps = 12.5;
  FapFrame a;
  a.number = 0;
  a.set(3, 0);  // explicit zero stays masked
  a.set(53, -12.25f);
  a.mask.set(0);
  a.viseme = {3, 4, 20, 1};
  FapFrame b;
  b.number = 1;
  b.set(68, 7);
  b.mask.set(1);
  b.expression = {1, 63, 0, 0, 1, 0};
  s.frames = {a, b};
  return s;
}

TEST(FapCsv, RoundTripsMasksAndStructuredFields) {
  const FapStream s = sample();
  const std::string csv = write_fap_csv(s);
  EXPECT_NE(csv.find("frame,viseme_select1"), std::string::npos);
  EXPECT_EQ(read_fap_csv(csv), s);
}

TEST(FapCsv, ErrorsNameTheLine) {
  try {
    read_fap_csv("frame,a,b\n", "x.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.line(), 1);
    EXPECT_EQ(e.file(), "x.csv");
  }
  std::string csv = write_fap_csv(sample());
  csv.replace(csv.rfind("7"), 1, "x");
  EXPECT_THROW(read_fap_csv(csv, "x.csv"), Error);
}

TEST(FapJson, RoundTrips) {
  const FapStream s = sample();
  EXPECT_EQ(read_fap_json(write_fap_json(s)), s);
}

TEST(FapJson, RejectsOtherDocuments) {
  EXPECT_THROW(read_fap_json("{\"format\": \"other\"}"), Error);
  EXPECT_THROW(read_fap_json("not json"), Error);
  EXPECT_THROW(read_fap_json(R"({"format":"fapkit.fap","frames":[{"faps":{"nope":1}}]})"), Error);
  EXPECT_THROW(read_fap_json(R"({"format":"fapkit.fap","frames":[{"faps":{"open_jaw":"x"}}]})"), Error);
}

TEST(FapJson, RealSampleThroughAllFormats) {
  const auto path = test::shared_dir() / "samples/fap/xface/anger.fap";
  FAPKIT_REQUIRE_SHARED(path);
  const FapStream s = read_fap_file(path);
  EXPECT_EQ(read_fap_json(write_fap_json(s)), s);
  EXPECT_EQ(read_fap_csv(write_fap_csv(s)), s);
}

}  // namespace
}  // namespace fapkit
