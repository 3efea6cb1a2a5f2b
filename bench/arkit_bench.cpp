// Face capture in at scale (#30): a 10 000-row Live Link Face CSV (the app's 63 columns,
// 5.6 minutes at 30 frames/s, head and eye angles) read, turned into FAPs, and written as
// a .fap through `fapkit convert --from-arkit`; and a 10 000-frame stream back to ARKit
// weights (`convert --arkit`, a bounded least squares per frame). The baseline is reading
// the CSV's numbers alone (strtod over every cell).
//   build/release/bench/fapkit_arkit_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "fapkit/converters/arkit.h"
#include "fapkit/converters/arkit_capture.h"
#include "fapkit/base/file_io.h"
#include "fapkit/pipeline/fap_files.h"

namespace {

using namespace fapkit;
namespace fs = std::filesystem;

constexpr int kRows = 10000;

const std::string& csv_text() {
  static const std::string text = [] {
    std::string t = "Timecode,BlendShapeCount";
    for (const ArkitShape& s : arkit_shapes()) {
      std::string n(s.name);
      n[0] = static_cast<char>(n[0] - 'a' + 'A');
      t += "," + n;
    }
    t += ",HeadYaw,HeadPitch,HeadRoll,LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,"
         "RightEyePitch,RightEyeRoll\n";
    char buf[64];
    for (int r = 0; r < kRows; ++r) {
      const int f60 = 2 * r;
      const double s = r / 30.0;
      std::snprintf(buf, sizeof buf, "13:%02d:%02d:%02d.%03d,61", f60 / 3600 % 60, f60 / 60 % 60,
                    f60 % 60, 500 + r % 7);
      t += buf;
      for (std::size_t k = 0; k < 52; ++k) {
        const double w = 0.5 + 0.5 * std::sin(0.7 * static_cast<double>(k) + s * (1 + 0.1 * static_cast<double>(k)));
        std::snprintf(buf, sizeof buf, ",%.10f", k % 3 == 0 ? w : 0.0);
        t += buf;
      }
      std::snprintf(buf, sizeof buf, ",%.10f,%.10f,%.10f", 0.3 * std::sin(0.2 * s), 0.1 * std::sin(0.3 * s), 0.05 * std::cos(0.4 * s));
      t += buf;
      std::snprintf(buf, sizeof buf, ",%.10f,%.10f,0,%.10f,%.10f,0\n", 0.2 * std::sin(s), 0.1 * std::cos(s), 0.2 * std::sin(s), 0.1 * std::cos(s));
      t += buf;
    }
    return t;
  }();
  return text;
}

void BM_ReadNumbersOnly(benchmark::State& state) {
  const std::string& text = csv_text();
  for (auto _ : state) {
    double sum = 0;
    const char* p = text.c_str() + text.find('\n') + 1;
    while (*p) {
      char* end = nullptr;
      sum += std::strtod(p, &end);
      p = end == p ? p + 1 : end;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kRows);
}
BENCHMARK(BM_ReadNumbersOnly)->Unit(benchmark::kMillisecond);

void BM_ReadLiveLinkCsv(benchmark::State& state) {
  const std::string& text = csv_text();
  for (auto _ : state) benchmark::DoNotOptimize(read_arkit_capture(text, "take.csv"));
  state.SetItemsProcessed(state.iterations() * kRows);
}
BENCHMARK(BM_ReadLiveLinkCsv)->Unit(benchmark::kMillisecond);

void BM_LiveLinkCsvToFaps(benchmark::State& state) {
  const std::string& text = csv_text();
  for (auto _ : state)
    benchmark::DoNotOptimize(faps_from_arkit(read_arkit_capture(text, "take.csv"), 0, "take.csv"));
  state.SetItemsProcessed(state.iterations() * kRows);
}
BENCHMARK(BM_LiveLinkCsvToFaps)->Unit(benchmark::kMillisecond);

// What `fapkit convert --from-arkit take.csv take.fap` does: the file in, the .fap out.
void BM_ConvertFromArkitFiles(benchmark::State& state) {
  const fs::path dir = fs::temp_directory_path() / "fapkit_arkit_bench";
  fs::create_directories(dir);
  write_file_atomic(dir / "take.csv", csv_text());
  for (auto _ : state) {
    fs::remove(dir / "take.fap");
    pipeline::ConvertOptions o;
    o.from_arkit = true;
    o.inputs = {(dir / "take.csv").string()};
    o.output = (dir / "take.fap").string();
    benchmark::DoNotOptimize(pipeline::run_convert(o));
  }
  state.SetItemsProcessed(state.iterations() * kRows);
  fs::remove_all(dir);
}
BENCHMARK(BM_ConvertFromArkitFiles)->Unit(benchmark::kMillisecond);

void BM_FapsToArkitCsv(benchmark::State& state) {
  const FapStream s = faps_from_arkit(read_arkit_capture(csv_text(), "take.csv"), 0, "take.csv").stream;
  for (auto _ : state) benchmark::DoNotOptimize(write_arkit_csv(s));
  state.SetItemsProcessed(state.iterations() * kRows);
}
BENCHMARK(BM_FapsToArkitCsv)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
