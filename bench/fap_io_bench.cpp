// .fap parse and write throughput on a large generated file (~55 MB), against a naive
// std::istream >> reader in the same run.
//   build/release/bench/fapkit_bench --benchmark_filter=Fap
#include <benchmark/benchmark.h>

#include <random>
#include <sstream>

#include "fapkit/fap/fap_io.h"

namespace {

const std::string& big_file() {
  static const std::string text = [] {
    std::mt19937 rng(42);
    std::uniform_int_distribution<int> value(-600, 600);
    fapkit::FapStream s;
    s.name = "bench";
    s.fps = 25;
    s.frames.resize(120'000);
    for (std::size_t i = 0; i < s.frames.size(); ++i) {
      s.frames[i].number = static_cast<std::int64_t>(i);
      for (int fap = 3; fap <= fapkit::kNumFaps; ++fap)
        s.frames[i].set(fap, static_cast<float>(value(rng)));
    }
    return fapkit::write_fap(s);
  }();
  return text;
}

// The reader a first attempt would write: getline, then operator>> on each line.
fapkit::FapStream naive_read(const std::string& text) {
  std::istringstream in(text);
  fapkit::FapStream s;
  std::string line, version;
  std::getline(in, line);
  std::istringstream header(line);
  std::int64_t count = 0;
  header >> version >> s.name >> s.fps >> count;
  while (std::getline(in, line)) {
    std::istringstream mask_line(line);
    fapkit::FapFrame f;
    for (int i = 0; i < fapkit::kNumFaps; ++i) {
      int bit = 0;
      mask_line >> bit;
      f.mask[i] = bit != 0;
    }
    if (!std::getline(in, line)) break;
    std::istringstream values(line);
    values >> f.number;
    for (int i = 2; i < fapkit::kNumFaps; ++i)
      if (f.mask[i]) values >> f.values[i];
    s.frames.push_back(f);
  }
  return s;
}

void BM_FapReadNaiveIstream(benchmark::State& state) {
  const std::string& text = big_file();
  for (auto _ : state) benchmark::DoNotOptimize(naive_read(text));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

void BM_FapRead(benchmark::State& state) {
  const std::string& text = big_file();
  for (auto _ : state) benchmark::DoNotOptimize(fapkit::read_fap(text));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

void BM_FapWrite(benchmark::State& state) {
  const fapkit::FapStream s = fapkit::read_fap(big_file());
  for (auto _ : state) benchmark::DoNotOptimize(fapkit::write_fap(s));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * big_file().size()));
}

BENCHMARK(BM_FapReadNaiveIstream)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_FapRead)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_FapWrite)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace
