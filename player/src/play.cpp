#include "fapkit/player/play.h"

#include <chrono>

#include "fapkit/fap/ops.h"

namespace fapkit {
namespace {

template <typename ShapeAt>
PlaySummary run(int n, ShapeAt shape_at, Renderer& renderer, FrameSink& sink,
                const PlayOptions& options, const Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  PlaySummary summary;
  for (int i = 0; i < n; ++i) {
    const cv::Mat frame = renderer.render(shape_at(i));
    if (options.contact_every > 0 && i % options.contact_every == 0) {
      summary.kept.push_back(frame);
      summary.kept_numbers.push_back(i);
    }
    sink.write(frame);
    if (progress) progress(i + 1, n);
  }
  sink.close();
  summary.frames = n;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.fps_achieved = summary.seconds > 0 ? n / summary.seconds : 0;
  return summary;
}

}  // namespace

PlaySummary play_shapes(const std::vector<Vertices>& shapes, Renderer& renderer, FrameSink& sink,
                        const PlayOptions& options, const Progress& progress) {
  return run(
      static_cast<int>(shapes.size()), [&](int i) -> const Vertices& { return shapes[i]; },
      renderer, sink, options, progress);
}

PlaySummary play(const FapStream& stream, const FaceAnimator& animator, Renderer& renderer,
                 FrameSink& sink, const PlayOptions& options, const Progress& progress) {
  const FapStream s =
      options.fps > 0 && options.fps != stream.fps ? resample(stream, options.fps) : stream;
  return run(
      static_cast<int>(s.frames.size()), [&](int i) { return animator.shape(s.frames[i]); },
      renderer, sink, options, progress);
}

}  // namespace fapkit
