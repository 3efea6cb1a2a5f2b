// The expression profiles: the FACS unit sets through the AU table (known answers), and a
// user's profile file read, merged and refused.
#include "fapkit/face/expression_profiles.h"

#include <gtest/gtest.h>

#include <map>

#include "error_message.h"
#include "fapkit/base/error.h"
#include "fapkit/fap/human_range.h"

namespace fapkit {
namespace {

std::map<int, double> as_map(const std::vector<std::pair<int, double>>& v) {
  return {v.begin(), v.end()};
}

TEST(ExpressionProfiles, AreTheFacsUnitsAtFourThroughTheAuTable) {
  const auto& all = expression_profiles();
  ASSERT_EQ(all.size(), 6u);
  const char* names[] = {"anger", "disgust", "fear", "joy", "sadness", "surprise"};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(all[i].name, names[i]);
  // Joy, 6 + 12 at 4 of 5: AU 12's corners 600 × 0.8, AU 6's cheeks 250 × 0.8 and lower
  // lids 300 × 0.8; nothing parts the lips or drops the jaw.
  const auto joy = as_map(find_expression_profile("joy").faps);
  EXPECT_DOUBLE_EQ(joy.at(12), 480);
  EXPECT_DOUBLE_EQ(joy.at(59), 480);
  EXPECT_DOUBLE_EQ(joy.at(41), 200);
  EXPECT_DOUBLE_EQ(joy.at(21), 240);
  EXPECT_EQ(joy.count(5), 0u);
  EXPECT_EQ(joy.count(3), 0u);
  // Fear: the inner brows up by AU 1 (+240) and down by AU 4 (−160): +80.
  const auto fear = as_map(find_expression_profile("fear").faps);
  EXPECT_DOUBLE_EQ(fear.at(31), 80);
  EXPECT_EQ(fear.count(3), 0u);        // AU 25 parts the lips; the jaw stays
  EXPECT_DOUBLE_EQ(fear.at(5), -200);  // AU 25's lower lip
  EXPECT_DOUBLE_EQ(fear.at(6), 240);   // AU 20
  // Sadness pulls the corners down; surprise opens the jaw and lifts the lids.
  EXPECT_LT(as_map(find_expression_profile("sadness").faps).at(12), 0);
  EXPECT_LT(as_map(find_expression_profile("surprise").faps).at(19), 0);
  for (const ExpressionProfile& e : all) EXPECT_FALSE(e.source.empty()) << e.name;
  const std::string text = expression_profiles_text(all);
  EXPECT_NE(text.find("joy: AU 6@4+12@4 ="), std::string::npos) << text;
  EXPECT_EQ(test::message_of([] { find_expression_profile("glee"); }),
            "unknown expression 'glee' (expected anger, disgust, fear, joy, sadness, surprise)");
}

TEST(ExpressionProfiles, AUsersFileReplacesAndJoins) {
  const auto p = read_expression_profiles(
      R"({"format": "fapkit.expressions", "version": 1, "expressions": {
            "joy": {"units": {"12": 5}, "source": "mine"},
            "smirk": {"faps": {"12": 300, "59": 320}}}})",
      "mine.json");
  ASSERT_EQ(p.size(), 7u);
  EXPECT_EQ(p[3].name, "joy");
  EXPECT_EQ(p[3].source, "mine");
  EXPECT_DOUBLE_EQ(as_map(p[3].faps).at(12), 600);
  EXPECT_EQ(as_map(p[3].faps).count(41), 0u);
  EXPECT_EQ(p[6].name, "smirk");
  EXPECT_TRUE(p[6].units.empty());
  EXPECT_DOUBLE_EQ(as_map(p[6].faps).at(59), 320);
  EXPECT_EQ(p[0].faps, expression_profiles()[0].faps);  // anger untouched
}

TEST(ExpressionProfiles, BadFilesSayWhatIsWrong) {
  auto error = [](const std::string& expressions) {
    return test::message_of([&] {
      read_expression_profiles(
          R"({"format": "fapkit.expressions", "version": 1, "expressions": )" + expressions + "}",
          "p.json");
    });
  };
  EXPECT_EQ(error(R"({"joy": {"units": {"13": 2}}})"),
            "p.json: expression \"joy\": AU 13 is not in the AU table (1 2 4 5 6 7 9 10 12 14 15 "
            "17 20 23 25 26 45)");
  EXPECT_EQ(error(R"({"joy": {"units": {"12": 6}}})"),
            "p.json: expression \"joy\", AU 12: intensity 6 is outside 0..5");
  EXPECT_EQ(error(R"({"joy": {"faps": {"12": 5000}}})"),
            "p.json: expression \"joy\", FAP 12: 5000 is outside a human face's range -650..650");
  EXPECT_EQ(error(R"({"joy": {"faps": {"49": 100}}})"),
            "p.json: expression \"joy\", FAP 49: expressions use FAPs 3..68 but not 48..50 (head "
            "rotation)");
  EXPECT_EQ(error(R"({"joy": {"faps": {"x": 1}}})"),
            "p.json: expression \"joy\": \"x\" is not a FAP number");
  EXPECT_EQ(error(R"({"joy": {"faps": {"12": "a"}}})"),
            "p.json: expression \"joy\", FAP 12 must be a number");
  EXPECT_EQ(error(R"({"joy": {"units": {"12": 1}, "faps": {"12": 1}}})"),
            "p.json: expression \"joy\" needs exactly one of \"units\" and \"faps\"");
  EXPECT_EQ(error(R"({"joy": {"faps": {}}})"),
            "p.json: expression \"joy\": \"faps\" must be a non-empty object");
  EXPECT_EQ(error(R"({"../x": {"faps": {"12": 1}}})"),
            "p.json: expression name \"../x\" must be 1–64 characters without spaces, dots or "
            "slashes");
  EXPECT_EQ(error("{}"), "p.json: \"expressions\" must be a non-empty object of named profiles");
  EXPECT_EQ(test::message_of([] { read_expression_profiles("{", "p.json"); }),
            "p.json:1: not valid JSON: syntax error while parsing object key - unexpected end of "
            "input; expected string literal");
  EXPECT_EQ(
      test::message_of([] { read_expression_profiles(R"({"format": "fapkit.face"})", "p.json"); }),
      "p.json: expected a JSON object with \"format\": \"fapkit.expressions\" (expression "
      "profiles)");
}

}  // namespace
}  // namespace fapkit
