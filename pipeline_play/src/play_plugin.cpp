// libfapkit_pipeline_play's entry point (fapkit/pipeline/media.h).
#include "fapkit/pipeline/media.h"

extern "C" fapkit::pipeline::PlayVerb fapkit_play_verb() { return fapkit::pipeline::run_play; }
