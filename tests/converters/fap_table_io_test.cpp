#include "fapkit/converters/fap_table_io.h"

#include <gtest/gtest.h>

#include "error_message.h"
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
  EXPECT_THROW(read_fap_json(R"({"format":"fapkit.fap","frames":[{"faps":{"open_jaw":"x"}}]})"),
               Error);
}

// Numbers are read as the .fap reader reads them, not cast: a frame number 2.5 was 2, a
// viseme field 1e30 a float-to-int overflow, a FAP value 1e300 an infinite float.
TEST(FapJson, NumbersAreCheckedNotCast) {
  auto message = [](const std::string& frame) {
    return test::message_of(
        [&] { read_fap_json(R"({"format":"fapkit.fap","frames":[)" + frame + "]}", "s.json"); });
  };
  EXPECT_EQ(message(R"({"number":2.5})"),
            "s.json: frame 0: number: expected a whole number within ±2^53, found 2.5");
  EXPECT_EQ(message(R"({"viseme":{"viseme_blend":1e30}})"),
            "s.json: frame 0: viseme_blend: expected a whole number within ±2^53, found 1e+30");
  EXPECT_EQ(
      message(R"({"expression":{"expression_select1":4e9}})"),
      "s.json: frame 0: expression_select1: expected an integer within ±1e9, found 4000000000.0");
  EXPECT_EQ(message(R"({"faps":{"open_jaw":1e300}})"),
            "s.json: frame 0: FAP 'open_jaw': expected a number within ±1e9, found 1e+300");
  const FapStream ok = read_fap_json(
      R"({"format":"fapkit.fap","frames":[{"number":40,"expression":{"expression_select1":3},"faps":{"open_jaw":-120}}]})",
      "s.json");
  ASSERT_EQ(ok.frames.size(), 1u);
  EXPECT_EQ(ok.frames[0].number, 40);
  EXPECT_EQ(ok.frames[0].expression.select1, 3);
  EXPECT_FLOAT_EQ(ok.frames[0].get(3), -120.f);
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
