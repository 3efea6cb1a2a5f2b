#include "fapkit/converters/arkit.h"

#include <gtest/gtest.h>

#include <set>

namespace fapkit {
namespace {

TEST(Arkit, FiftyTwoUniqueShapesInArkitsOrder) {
  const auto& s = arkit_shapes();
  ASSERT_EQ(s.size(), 52u);
  std::set<std::string_view> names;
  for (const auto& x : s) names.insert(x.name);
  EXPECT_EQ(names.size(), 52u);
  EXPECT_EQ(s.front().name, "eyeBlinkLeft");
  EXPECT_EQ(s[17].name, "jawOpen");
  EXPECT_EQ(s.back().name, "tongueOut");
}

TEST(Arkit, KnownAnswers) {
  auto weight = [](const FapFrame& f, std::string_view name) {
    const auto w = arkit_weights(f);
    for (std::size_t i = 0; i < 52; ++i)
      if (arkit_shapes()[i].name == name) return w[i];
    return -1.f;
  };
  FapFrame f;
  f.set(3, 300);    // open_jaw: half of 600
  f.set(19, 1024);  // left upper lid fully shut
  f.set(20, -200);  // right lid raised: half-wide
  f.set(59, 600);   // left corner up, beyond full: clamped
  f.set(60, -125);  // right corner down: half a frown
  EXPECT_FLOAT_EQ(weight(f, "jawOpen"), 0.5f);
  EXPECT_FLOAT_EQ(weight(f, "eyeBlinkLeft"), 1.f);
  EXPECT_FLOAT_EQ(weight(f, "eyeBlinkRight"), 0.f);
  EXPECT_FLOAT_EQ(weight(f, "eyeWideRight"), 0.5f);
  EXPECT_FLOAT_EQ(weight(f, "mouthSmileLeft"), 1.f);
  EXPECT_FLOAT_EQ(weight(f, "mouthSmileRight"), 0.f);
  EXPECT_FLOAT_EQ(weight(f, "mouthFrownRight"), 0.5f);
  EXPECT_FLOAT_EQ(weight(f, "mouthClose"), 0.f);
}

TEST(Arkit, CsvHasAHeaderAndARowPerFrame) {
  FapStream s;
  s.fps = 25;
  s.frames.resize(3);
  s.frames[2].set(3, 600);
  const std::string csv = write_arkit_csv(s);
  EXPECT_EQ(csv.substr(0, csv.find('\n')).find("frame,time_s,eyeBlinkLeft"), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  EXPECT_NE(csv.find("\n2,0.0800,"), std::string::npos);
}

}  // namespace
}  // namespace fapkit
