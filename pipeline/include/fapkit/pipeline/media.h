// The verbs that read or write images and video (fit, track, synth, analyze, play, demo)
// live in their own shared library, libfapkit_pipeline_media, so that a program that uses
// only the others (the fapkit binary running info, convert, encode, export …) never loads
// OpenCV, OSMesa or dlib — about 250 shared libraries and a quarter of a second at start.
// Link fapkit::pipeline_media and call run_fit … directly; or open the library at run time
// and take this table from it (the CLI does, cli/src/media.cpp).
#pragma once

#include "fapkit/pipeline/analyze.h"
#include "fapkit/pipeline/demo.h"
#include "fapkit/pipeline/fit.h"
#include "fapkit/pipeline/play.h"
#include "fapkit/pipeline/synth.h"
#include "fapkit/pipeline/track.h"

namespace fapkit::pipeline {

struct MediaVerbs {
  int version;  // kMediaVerbsVersion of the library's build
  FitSummary (*fit)(const FitOptions&, const Progress&);
  TrackSummary (*track)(const TrackOptions&, const Progress&);
  SynthSummary (*synth)(const SynthOptions&, const Progress&);
  AnalyzeSummary (*analyze)(const AnalyzeOptions&, const Progress&);
  PlaySummary (*play)(const PlayOptions&, const Progress&);
  DemoSummary (*demo)(const DemoOptions&, const StageProgress&);
};

// Bumped when a struct above changes; a library of another version is refused.
inline constexpr int kMediaVerbsVersion = 1;

}  // namespace fapkit::pipeline

// The library's one C entry point (dlsym name "fapkit_media_verbs").
extern "C" const fapkit::pipeline::MediaVerbs* fapkit_media_verbs();
