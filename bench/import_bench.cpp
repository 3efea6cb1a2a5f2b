// Bring your own tracker at scale: a 10 000-frame OpenFace 2.0 CSV (FeatureExtraction's
// full 714-column layout, 6.7 minutes at 25 fps) read, imported onto the built-in face and
// encoded to FAPs — in memory, and through the files `fapkit import` and `fapkit encode`
// write and read. The baseline is reading the CSV alone.
//   build/release/bench/fapkit_import_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "../tests/support/truth_landmarks.h"
#include "fapkit/analysis/encode.h"
#include "fapkit/analysis/landmark_import.h"
#include "fapkit/converters/landmark_formats.h"
#include "fapkit/face/model_io.h"
#include "fapkit/base/file_io.h"
#include "fapkit/pipeline/encode.h"
#include "fapkit/pipeline/import.h"

namespace {

using namespace fapkit;
namespace fs = std::filesystem;

constexpr int kFrames = 10000;

// A talking, nodding face: the built-in neutral's landmarks with the mouth opening and the
// brows moving at speech rates, the head turning, AU intensities alongside.
const std::string& csv_text() {
  static const std::string text = [] {
    const FaceModel& model = builtin_face();
    const Points2 neutral = test::frontal_pixels(model);
    const Landmarks68 base = test::truth_landmarks(neutral, model);
    LandmarkTrack t;
    t.fps = 25;
    for (int f = 0; f < kFrames; ++f) {
      const double s = f / 25.0;
      LandmarkFrame lf;
      lf.number = f + 1;
      lf.time_s = s;
      lf.confidence = 0.95;
      Landmarks68 p = base;
      const double jaw = 6 * (0.5 + 0.5 * std::sin(2 * M_PI * 3 * s));
      for (int i : {5, 6, 7, 8, 9, 10, 11, 55, 56, 57, 58, 59, 65, 66, 67}) p[i].y() += jaw;
      for (int i = 17; i <= 26; ++i) p[i].y() -= 3 * std::sin(2 * M_PI * 0.5 * s);
      for (Eigen::Vector2d& q : p) q += Eigen::Vector2d(4 * std::sin(s), 2 * std::cos(s));
      lf.points = p;
      lf.head = Eigen::Vector3d(0.05 * std::sin(s), 0.2 * std::sin(0.3 * s), 0.03 * std::cos(s));
      lf.gaze = Eigen::Vector2d(0.1 * std::sin(0.7 * s), 0.05 * std::cos(0.7 * s));
      lf.action_units.fill(0);
      lf.action_units[15] = jaw / 3;
      t.frames.push_back(lf);
    }
    return write_openface_csv(t, /*full=*/true);
  }();
  return text;
}

void BM_ReadCsv(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(read_openface_csv(csv_text(), "bench.csv"));
  state.SetItemsProcessed(state.iterations() * kFrames);
}
BENCHMARK(BM_ReadCsv)->Unit(benchmark::kMillisecond)->MinTime(2);

void BM_ImportAndEncode(benchmark::State& state) {
  const FaceModel& model = builtin_face();
  for (auto _ : state) {
    const DynamicModel m =
        track_from_landmarks(read_openface_csv(csv_text(), "bench.csv"), model, "builtin");
    benchmark::DoNotOptimize(encode_dynamic_model(m, model));
  }
  state.SetItemsProcessed(state.iterations() * kFrames);
}
BENCHMARK(BM_ImportAndEncode)->Unit(benchmark::kMillisecond)->MinTime(2);

// The track file between the two verbs: written by import, read by encode.
void BM_WriteTrack(benchmark::State& state) {
  const FaceModel& model = builtin_face();
  const DynamicModel m =
      track_from_landmarks(read_openface_csv(csv_text(), "bench.csv"), model, "builtin");
  for (auto _ : state) benchmark::DoNotOptimize(write_dynamic_model(m, &model));
  state.SetItemsProcessed(state.iterations() * kFrames);
}
BENCHMARK(BM_WriteTrack)->Unit(benchmark::kMillisecond)->MinTime(2);

void BM_ReadTrack(benchmark::State& state) {
  const FaceModel& model = builtin_face();
  const std::string text = write_dynamic_model(
      track_from_landmarks(read_openface_csv(csv_text(), "bench.csv"), model, "builtin"), &model);
  for (auto _ : state) benchmark::DoNotOptimize(read_dynamic_model(text));
  state.SetItemsProcessed(state.iterations() * kFrames);
  state.counters["MB"] = static_cast<double>(text.size()) / 1e6;
}
BENCHMARK(BM_ReadTrack)->Unit(benchmark::kMillisecond)->MinTime(2);

// What `fapkit import --openface bench.csv -o track.json && fapkit encode --track
// track.json -o bench.fap` do, file to file.
void BM_ImportAndEncodeFiles(benchmark::State& state) {
  const fs::path dir = fs::temp_directory_path() / "fapkit_import_bench";
  fs::create_directories(dir);
  write_file_atomic(dir / "bench.csv", csv_text());
  pipeline::ImportOptions io;
  io.input = (dir / "bench.csv").string();
  io.output = (dir / "track.json").string();
  pipeline::EncodeOptions eo;
  eo.track = io.output;
  eo.output = (dir / "bench.fap").string();
  for (auto _ : state) {
    pipeline::run_import(io);
    pipeline::run_encode(eo);
  }
  state.SetItemsProcessed(state.iterations() * kFrames);
  fs::remove_all(dir);
}
BENCHMARK(BM_ImportAndEncodeFiles)->Unit(benchmark::kMillisecond)->MinTime(2);

}  // namespace

// FAPKIT_BENCH_CSV=path: also writes the CSV there, to time the verbs themselves:
//   time (fapkit import --openface path -o t.json && fapkit encode --track t.json -o t.fap)
int main(int argc, char** argv) {
  if (const char* path = std::getenv("FAPKIT_BENCH_CSV")) write_file_atomic(path, csv_text());
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
