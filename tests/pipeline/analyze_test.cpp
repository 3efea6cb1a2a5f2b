// The analysis on a synthetic population with planted outliers: trimming must find them.
#include "fapkit/pipeline/analyze.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "error_message.h"
#include "fapkit/base/file_io.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/pipeline/synth.h"
#include "shared_data.h"
#include "strict_fap_reader.h"

namespace fapkit {
namespace {

namespace fs = std::filesystem;

TEST(AnalyzeRun, TrimmingRemovesThePlantedOutliersAndWritesTheTable) {
  const fs::path dir = fs::temp_directory_path() / ("fapkit_analyze_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  pipeline::SynthOptions so;
  so.dir = (dir / "data").string();
  so.persons = 10;
  so.expressions = {"joy", "anger"};
  so.width_px = 320;
  so.height_px = 240;
  so.texture_size_px = 128;
  const pipeline::SynthSummary synth = pipeline::run_synth(so);
  ASSERT_EQ(synth.sequences, 20);
  ASSERT_EQ(synth.outliers, 2);  // 10 % of each class
  pipeline::AnalyzeOptions ao;
  ao.manifest = fs::path(so.dir) / "manifest.json";
  ao.out = dir / "out";
  std::vector<std::pair<int, int>> ticks;
  const pipeline::AnalyzeSummary s =
      pipeline::run_analyze(ao, [&](int done, int total) { ticks.emplace_back(done, total); });
  ASSERT_EQ(s.expressions.size(), 2u);
  // Progress: 20 items then 2 classes, against a total known from the start.
  ASSERT_EQ(ticks.size(), 22u);
  for (std::size_t i = 0; i < ticks.size(); ++i)
    EXPECT_EQ(ticks[i], std::make_pair(static_cast<int>(i) + 1, 22));
  EXPECT_EQ(s.from_truth, 20);
  for (const pipeline::ExpressionResult& r : s.expressions) {
    SCOPED_TRACE(r.analysis.expression);
    ASSERT_EQ(r.planted_outliers.size(), 1u);
    EXPECT_NE(std::find(r.trimmed_ids.begin(), r.trimmed_ids.end(), r.planted_outliers[0]),
              r.trimmed_ids.end());
    EXPECT_LE(r.analysis.objective_exact, r.analysis.objective_greedy + 1e-12);
    const FapStream f = read_fap_file(r.fap);
    EXPECT_EQ(f.frames.size(), 51u);  // 2 s at 25 fps, both ends
    test::expect_players_read(r.fap);
  }
  for (const char* f : {"dispersion.csv", "dispersion.md", "analysis.json", "joy_frames.png",
                        "anger/representative.json"})
    EXPECT_TRUE(fs::exists(ao.out / f)) << f;

  // A manifest without items, and a class whose items use face models of different
  // topologies: each a clear error naming the manifest.
  const std::string manifest = read_file(ao.manifest);
  nlohmann::json j = nlohmann::json::parse(manifest);
  j["items"] = nlohmann::json::array();
  write_file_atomic(dir / "data" / "empty.json", j.dump());
  ao.manifest = dir / "data" / "empty.json";
  EXPECT_EQ(test::message_of([&] { pipeline::run_analyze(ao); }),
            ao.manifest.string() + ": the manifest lists no items: nothing to analyse");
  const fs::path candide = test::shared_dir() / "models" / "candide3.wfm";
  if (fs::exists(candide)) {
    j = nlohmann::json::parse(manifest);
    std::size_t second = 1;  // the second item of the first item's class
    while (j["items"][second]["expression"] != j["items"][0]["expression"]) ++second;
    const fs::path truth = fs::path(so.dir) / j["items"][second]["truth"].get<std::string>();
    // A track of Candide-3 (its neutral, in pixels), in a class of the built-in face.
    DynamicModel other;
    other.model = candide.string();
    other.image_width = 640;
    other.image_height = 480;
    const FaceModel c = load_face_model(other.model);
    for (int f = 0; f < 3; ++f) other.frames.push_back(300 * c.vertices.leftCols(2).array() + 320);
    write_file_atomic(truth, write_dynamic_model(other, &c));
    ao.manifest = fs::path(so.dir) / "manifest.json";
    const std::string message = test::message_of([&] { pipeline::run_analyze(ao); });
    EXPECT_NE(message.find("mixes face models of different topologies"), std::string::npos)
        << message;
  }
  fs::remove_all(dir);
}

// The guard population's ground: persons made and rendered with Candide-3, their true
// nodes analysed and encoded with Candide-3, give back the prototypes.
TEST(AnalyzeRun, ACandidePopulationFromTruthGivesBackThePrototypes) {
  const fs::path candide = test::shared_dir() / "models" / "candide3.wfm";
  if (!fs::exists(candide)) GTEST_SKIP() << "needs " << candide << " (../shared/models)";
  const fs::path dir = fs::temp_directory_path() / ("fapkit_guard_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  pipeline::SynthOptions so;
  so.dir = (dir / "data").string();
  so.model = candide.string();
  so.persons = 4;
  so.expressions = {"surprise", "sadness"};
  so.outlier_share = 0;
  so.width_px = 320;
  so.height_px = 240;
  so.texture_size_px = 128;
  ASSERT_EQ(pipeline::run_synth(so).sequences, 8);
  const DynamicModel truth =
      read_dynamic_model_file(fs::path(so.dir) / "p00_surprise" / "truth.json");
  EXPECT_EQ(truth.model, fs::absolute(candide).string());
  ASSERT_EQ(truth.frames[0].rows(), 113);  // Candide-3's vertices, not the built-in face's
  // Framed like the built-in face: the face spans about half the frame's height.
  const double height = truth.frames[0].col(1).maxCoeff() - truth.frames[0].col(1).minCoeff();
  EXPECT_GT(height, 0.35 * 240);
  EXPECT_LT(height, 0.8 * 240);
  pipeline::AnalyzeOptions ao;
  ao.manifest = fs::path(so.dir) / "manifest.json";
  ao.out = dir / "out";
  const pipeline::AnalyzeSummary s = pipeline::run_analyze(ao);
  ASSERT_EQ(s.expressions.size(), 2u);
  for (const pipeline::ExpressionResult& r : s.expressions) {
    SCOPED_TRACE(r.analysis.expression);
    ASSERT_TRUE(r.has_prototype);
    EXPECT_LT(r.round_trip.mean_relative_error, 0.15);
    EXPECT_EQ(r.round_trip.flipped, 0);
  }
  fs::remove_all(dir);
}

// Labels become file names: a manifest whose expression, person or id would leave the
// output folder ("../../escaped" wrote escaped.fap two folders up) is refused, naming it,
// before anything is written.
TEST(AnalyzeRun, LabelsThatWouldLeaveTheOutputFolderAreRefused) {
  const fs::path dir = fs::temp_directory_path() / ("fapkit_labels_" + std::to_string(::getpid()));
  fs::create_directories(dir / "m");
  for (const auto& [key, label] :
       std::vector<std::pair<std::string, std::string>>{{"expression", "../../escaped"},
                                                        {"person", "a/b"},
                                                        {"id", ".hidden"},
                                                        {"expression", "joy\x1B[2J"}}) {
    nlohmann::json item = {
        {"id", "s1"}, {"person", "ann"}, {"expression", "joy"}, {"track", "t.json"}};
    item[key] = label;
    const nlohmann::json manifest = {
        {"format", "fapkit.dataset"}, {"version", 1}, {"fps", 25}, {"items", {item}}};
    write_file_atomic(dir / "m" / "manifest.json", manifest.dump());
    pipeline::AnalyzeOptions o;
    o.manifest = dir / "m" / "manifest.json";
    o.out = dir / "m" / "out";
    const std::string m = test::message_of([&] { pipeline::run_analyze(o); });
    EXPECT_NE(m.find("cannot name a file"), std::string::npos) << m;
    EXPECT_EQ(m.rfind((dir / "m" / "manifest.json").string(), 0), 0u) << m;
    EXPECT_FALSE(fs::exists(dir / "escaped.fap"));
    EXPECT_FALSE(fs::exists(o.out));
  }
  fs::remove_all(dir);
}

// A sequence listed twice, by its id or by its track, would count twice in its class's
// median: refused, naming both.
TEST(AnalyzeRun, ASequenceListedTwiceIsRefused) {
  const fs::path dir = fs::temp_directory_path() / ("fapkit_twice_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto item = [](const char* id, const char* track) {
    return nlohmann::json{{"id", id}, {"person", "ann"}, {"expression", "joy"}, {"track", track}};
  };
  for (const auto& [second, says] : std::vector<std::pair<nlohmann::json, std::string>>{
           {item("s1", "u.json"), "item 's1' is listed twice"},
           {item("s2", "t.json"), "item 's2' has the track of item 's1' (t.json)"}}) {
    const nlohmann::json manifest = {{"format", "fapkit.dataset"},
                                     {"version", 1},
                                     {"fps", 25},
                                     {"items", {item("s1", "t.json"), second}}};
    write_file_atomic(dir / "manifest.json", manifest.dump());
    pipeline::AnalyzeOptions o;
    o.manifest = dir / "manifest.json";
    o.out = dir / "out";
    const std::string m = test::message_of([&] { pipeline::run_analyze(o); });
    EXPECT_NE(m.find(says), std::string::npos) << m;
    EXPECT_FALSE(fs::exists(o.out));
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fapkit
