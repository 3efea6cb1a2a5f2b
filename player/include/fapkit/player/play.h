// Playing a FAP stream: resample to the output rate, animate, render, hand each frame
// to a sink.
#pragma once

#include <functional>
#include <vector>

#include "fapkit/face/animate.h"
#include "fapkit/base/progress.h"
#include "fapkit/fap/stream.h"
#include "fapkit/player/renderer.h"
#include "fapkit/player/sinks.h"

namespace fapkit {

// Called after each frame with (frames done, frames in all).
struct PlayOptions {
  double fps = 0;         // output rate; 0 = the stream's own
  int contact_every = 0;  // keep every k-th frame for a contact sheet (0: none)
};

struct PlaySummary {
  int frames = 0;
  double seconds = 0;         // wall time of the whole run
  double fps_achieved = 0;    // frames / seconds
  std::vector<cv::Mat> kept;  // frames kept for the contact sheet
  std::vector<int> kept_numbers;
};

// A sequence of shapes to show, one per output frame (from a FAP stream, or an
// animation computed elsewhere).
PlaySummary play_shapes(const std::vector<Vertices>& shapes, Renderer& renderer, FrameSink& sink,
                        const PlayOptions& options, const Progress& progress = {});

PlaySummary play(const FapStream& stream, const FaceAnimator& animator, Renderer& renderer,
                 FrameSink& sink, const PlayOptions& options, const Progress& progress = {});

}  // namespace fapkit
