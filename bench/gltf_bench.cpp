// glTF export of a 250-frame animation (10 s at 25 fps, 12 FAPs moving), baked and
// keyframe-reduced. File size is the bytes counter.
//   build/release/bench/fapkit_gltf_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "fapkit/converters/gltf.h"
#include "fapkit/face/model_io.h"

namespace {

using namespace fapkit;

FapStream talking(int frames) {
  FapStream s;
  s.fps = 25;
  for (int i = 0; i < frames; ++i) {
    FapFrame f;
    const double t = i / 25.0;
    for (int fap : {3, 4, 5, 12, 13, 19, 20, 31, 32, 53, 54, 59}) f.set(fap, static_cast<float>(200 * std::sin(t * (1 + fap % 5))));
    f.set(3, static_cast<float>(std::abs(300 * std::sin(3 * t))));
    f.set(49, static_cast<float>(4000 * std::sin(t)));
    s.frames.push_back(f);
  }
  return s;
}

void export_run(benchmark::State& state, bool bake) {
  const FaceAnimator animator(builtin_face());
  const FapStream s = talking(250);
  const auto path = std::filesystem::temp_directory_path() / "fapkit_bench.glb";
  GltfOptions o;
  o.bake = bake;
  GltfSummary g;
  for (auto _ : state) g = write_gltf(path, fap_morph_animation(animator, &s), o);
  state.counters["bytes"] = static_cast<double>(g.bytes);
  state.counters["keyframes"] = g.keyframes;
  std::filesystem::remove(path);
}

void BM_ExportGlb250Baked(benchmark::State& state) { export_run(state, true); }
void BM_ExportGlb250Reduced(benchmark::State& state) { export_run(state, false); }

BENCHMARK(BM_ExportGlb250Baked)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExportGlb250Reduced)->Unit(benchmark::kMillisecond);

}  // namespace
