// The analysis of one class at scale (paper §4.2–4.4: distances, trimming, exact and
// greedy generalized medians, MAD) for N = 100 … 5000 models of the built-in face
// (143 nodes, 5 frames): seconds per class.
//   build/release/bench/fapkit_analysis_bench
#include <benchmark/benchmark.h>

#include <random>

#include "fapkit/analysis/statistics.h"
#include "fapkit/face/model_io.h"

namespace {

using namespace fapkit;

// N models: one expression's motion with per-model intensity and noise, 10 % of them
// another motion (the outliers trimming is for).
std::vector<NormalizedModel> population(int n) {
  const FaceModel& face = builtin_face();
  const Points2 neutral = face.vertices.leftCols(2);
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  Points2 motion(neutral.rows(), 2), other(neutral.rows(), 2);
  for (Eigen::Index v = 0; v < neutral.rows(); ++v) {
    motion.row(v) << 0.02 * g(rng), 0.05 * g(rng);
    other.row(v) << 0.05 * g(rng), 0.02 * g(rng);
  }
  std::vector<NormalizedModel> out(n);
  for (int i = 0; i < n; ++i) {
    NormalizedModel& m = out[i];
    m.id = "m" + std::to_string(i);
    m.expression = "joy";
    const Points2& dir = i % 10 == 9 ? other : motion;
    const double strength = 0.8 + 0.4 * (i % 7) / 6.0;
    for (int f = 0; f < kNormalizedFrames; ++f) {
      Points2 p = neutral + (strength * f / (kNormalizedFrames - 1.0)) * dir;
      for (Eigen::Index v = 0; v < p.rows(); ++v)
        p.row(v) += 0.003 * Eigen::RowVector2d(g(rng), g(rng));
      m.frames.push_back(p);
    }
  }
  return out;
}

void BM_AnalyzeClass(benchmark::State& state) {
  const auto models = population(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(analyze_class(models, {}).mad);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_AnalyzeClass)
    ->Arg(100)
    ->Arg(1000)
    ->Arg(2000)
    ->Arg(5000)
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
