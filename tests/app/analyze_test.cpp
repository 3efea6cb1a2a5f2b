// The analysis on a synthetic population with planted outliers: trimming must find them.
#include "fapkit/app/analyze_run.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include "fapkit/fap/fap_io.h"

namespace fapkit {
namespace {

namespace fs = std::filesystem;

TEST(AnalyzeRun, TrimmingRemovesThePlantedOutliersAndWritesTheTable) {
  const fs::path dir = fs::temp_directory_path() / ("fapkit_analyze_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  SynthRunOptions so;
  so.dir = dir / "data";
  so.synth.persons = 10;
  so.synth.expressions = {"joy", "anger"};
  so.size = {320, 240};
  so.texture_size = 128;
  const SynthRunSummary synth = run_synth(so);
  ASSERT_EQ(synth.sequences, 20);
  ASSERT_EQ(synth.outliers, 2);  // 10 % of each class
  AnalyzeRunOptions ao;
  ao.manifest = so.dir / "manifest.json";
  ao.out = dir / "out";
  std::vector<std::pair<int, int>> ticks;
  const AnalyzeRunSummary s = run_analyze(ao, [&](int done, int total) { ticks.emplace_back(done, total); });
  ASSERT_EQ(s.expressions.size(), 2u);
  // Progress: 20 items then 2 classes, against a total known from the start.
  ASSERT_EQ(ticks.size(), 22u);
  for (std::size_t i = 0; i < ticks.size(); ++i) EXPECT_EQ(ticks[i], std::make_pair(static_cast<int>(i) + 1, 22));
  EXPECT_EQ(s.from_truth, 20);
  for (const ExpressionResult& r : s.expressions) {
    SCOPED_TRACE(r.analysis.expression);
    ASSERT_EQ(r.planted_outliers.size(), 1u);
    EXPECT_NE(std::find(r.trimmed_ids.begin(), r.trimmed_ids.end(), r.planted_outliers[0]), r.trimmed_ids.end());
    EXPECT_LE(r.analysis.objective_exact, r.analysis.objective_greedy + 1e-12);
    const FapStream f = read_fap_file(r.fap);
    EXPECT_EQ(f.frames.size(), 51u);  // 2 s at 25 fps, both ends
  }
  for (const char* f : {"dispersion.csv", "dispersion.md", "analysis.json", "joy_frames.png", "anger/representative.json"})
    EXPECT_TRUE(fs::exists(ao.out / f)) << f;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fapkit
