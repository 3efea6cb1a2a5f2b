#include "fapkit/fap/fapu.h"

#include <gtest/gtest.h>

#include <map>
#include <string>

#include "fapkit/base/error.h"

namespace fapkit {
namespace {

std::map<std::string, Point3, std::less<>> hand_face() {
  return {{"3.5", {1, 0, 0}},   {"3.6", {-1, 0, 0}},    {"3.1", {1, 0.1, 0}},
          {"3.3", {1, -0.1, 0}}, {"9.15", {0, -1.5, 0.5}}, {"2.2", {0, -2.1, 0.2}},
          {"8.3", {0.8, -2.2, 0}}, {"8.4", {-0.8, -2.2, 0}}};
}

std::function<std::optional<Point3>(std::string_view)> lookup(
    const std::map<std::string, Point3, std::less<>>& m) {
  return [&m](std::string_view n) -> std::optional<Point3> {
    auto it = m.find(n);
    if (it == m.end()) return std::nullopt;
    return it->second;
  };
}

TEST(Fapu, MeasuresTheFiveDistances) {
  const auto face = hand_face();
  const Fapu f = Fapu::from_points(lookup(face));
  EXPECT_DOUBLE_EQ(f.es0, 2.0);
  EXPECT_DOUBLE_EQ(f.irisd0, 0.2);
  EXPECT_DOUBLE_EQ(f.ens0, 1.5);
  EXPECT_NEAR(f.mns0, 0.6, 1e-12);
  EXPECT_DOUBLE_EQ(f.mw0, 1.6);
  EXPECT_DOUBLE_EQ(f.unit(FapUnit::ES), 2.0 / 1024);
  EXPECT_DOUBLE_EQ(f.unit(FapUnit::AU), 1e-5);
}

TEST(Fapu, FallsBackToTheRightEyeForIrisd) {
  auto face = hand_face();
  face.erase("3.1");
  face["3.2"] = {-1, 0.2, 0};
  face["3.4"] = {-1, -0.1, 0};
  EXPECT_NEAR(Fapu::from_points(lookup(face)).irisd0, 0.3, 1e-12);
}

TEST(Fapu, NamesTheMissingPoint) {
  auto face = hand_face();
  face.erase("9.15");
  try {
    Fapu::from_points(lookup(face));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("9.15"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fapkit
