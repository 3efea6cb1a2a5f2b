// libfapkit_pipeline_media's entry point (fapkit/pipeline/media.h).
#include "fapkit/pipeline/media.h"

extern "C" const fapkit::pipeline::MediaVerbs* fapkit_media_verbs() {
  using namespace fapkit::pipeline;
  static const MediaVerbs verbs{kMediaVerbsVersion, run_fit,  run_track,    run_synth,
                                run_analyze,        run_demo, run_landmarks,
                                run_resynth};
  return &verbs;
}
