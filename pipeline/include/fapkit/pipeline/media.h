// The verbs that read or write images and video live in shared libraries of their own, so
// that a program that uses only the others (the fapkit binary running info, convert,
// encode, export …) never loads OpenCV, OSMesa or dlib — about 250 shared libraries and a
// quarter of a second at start:
//   libfapkit_pipeline_play   play (OSMesa, ISA-L for PNG; videoio only when it writes a video);
//   libfapkit_pipeline_media  fit, track, synth, analyze, demo, landmarks, resynth (OpenCV, dlib,
//                             OSMesa).
// Link fapkit::pipeline_play / fapkit::pipeline_media and call run_play, run_fit …
// directly; or open the libraries at run time and take their entry points (the CLI does,
// cli/src/media.cpp).
#pragma once

#include "fapkit/pipeline/analyze.h"
#include "fapkit/pipeline/demo.h"
#include "fapkit/pipeline/fit.h"
#include "fapkit/pipeline/landmarks.h"
#include "fapkit/pipeline/play.h"
#include "fapkit/pipeline/resynth.h"
#include "fapkit/pipeline/synth.h"
#include "fapkit/pipeline/track.h"

namespace fapkit::pipeline {

struct MediaVerbs {
  int version;  // kMediaVerbsVersion of the library's build
  FitSummary (*fit)(const FitOptions&, const Progress&);
  TrackSummary (*track)(const TrackOptions&, const Progress&);
  SynthSummary (*synth)(const SynthOptions&, const Progress&);
  AnalyzeSummary (*analyze)(const AnalyzeOptions&, const Progress&);
  DemoSummary (*demo)(const DemoOptions&, const StageProgress&);
  LandmarksSummary (*landmarks)(const LandmarksOptions&, const Progress&);
  ResynthSummary (*resynth)(const ResynthOptions&, const Progress&);
};

// Bumped when a struct above changes; a library of another version is refused.
inline constexpr int kMediaVerbsVersion = 5;

using PlayVerb = PlaySummary (*)(const PlayOptions&, const Progress&);

}  // namespace fapkit::pipeline

// The libraries' C entry points (dlsym names "fapkit_media_verbs", "fapkit_play_verb").
extern "C" const fapkit::pipeline::MediaVerbs* fapkit_media_verbs();
extern "C" fapkit::pipeline::PlayVerb fapkit_play_verb();
