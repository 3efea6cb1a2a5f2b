// Player throughput: render only, and render → PNG folder (encoding on worker threads),
// for the built-in model at 512² and 1024². Frames/s is the items_per_second counter.
//   build/release/bench/fapkit_render_bench
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <filesystem>

#include "fapkit/face/animate.h"
#include "fapkit/face/model_io.h"
#include "fapkit/player/play.h"

namespace {

using namespace fapkit;

FapStream animation(int frames) {
  FapStream s;
  s.fps = 25;
  for (int i = 0; i < frames; ++i) {
    FapFrame f;
    const float w = static_cast<float>(i % 25) / 24.f;
    f.set(3, 400 * w);
    f.set(12, 150 * w);
    f.set(13, 150 * w);
    f.set(31, 200 * w);
    f.set(32, 200 * w);
    s.frames.push_back(f);
  }
  return s;
}

class NullSink final : public FrameSink {
 public:
  void write(const cv::Mat& m) override { benchmark::DoNotOptimize(m.data); }
  void close() override {}
  std::string description() const override { return "null"; }
};

// Args: size, anti-aliasing (4x multisampling: 1), the full head (1) or the control mesh (0).
RenderOptions options(const benchmark::State& state) {
  RenderOptions o;
  o.width = o.height = static_cast<int>(state.range(0));
  o.antialias = state.range(1) != 0;
  o.head = state.range(2) != 0;
  return o;
}

void BM_RenderOnly(benchmark::State& state) {
  const FaceAnimator animator(builtin_face());
  const RenderOptions o = options(state);
  Renderer renderer(builtin_face(), o);
  const FapStream s = animation(100);
  NullSink sink;
  for (auto _ : state) play(s, animator, renderer, sink, {});
  state.SetItemsProcessed(state.iterations() * 100);
}

void BM_RenderToPng(benchmark::State& state) {
  const FaceAnimator animator(builtin_face());
  const RenderOptions o = options(state);
  Renderer renderer(builtin_face(), o);
  const FapStream s = animation(100);
  const auto dir = std::filesystem::temp_directory_path() / "fapkit_render_bench";
  for (auto _ : state) {
    auto sink = make_png_sink(dir);
    play(s, animator, renderer, *sink, {});
  }
  std::filesystem::remove_all(dir);
  state.SetItemsProcessed(state.iterations() * 100);
}

void cases(benchmark::internal::Benchmark* b) {
  b->ArgNames({"size", "aa", "head"});
  for (const auto& a : std::vector<std::vector<std::int64_t>>{
           {512, 1, 1}, {512, 0, 1}, {512, 0, 0}, {1024, 1, 1}, {1024, 0, 0}})
    b->Args(a);
  b->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
}
BENCHMARK(BM_RenderOnly)->Apply(cases);
BENCHMARK(BM_RenderToPng)->Apply(cases);

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // as the CLI does (DESIGN.md: llvmpipe page faults)
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
