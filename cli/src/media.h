// The image and video verbs, from the libraries opened on first use
// (fapkit/pipeline/media.h): the other verbs start without OpenCV, OSMesa and dlib.
#pragma once

#include "fapkit/pipeline/media.h"

namespace fapkit::cli {

// fit, track, synth, analyze, demo: libfapkit_pipeline_media. Throws fapkit::Failure
// naming where it looked when the library cannot be opened.
const pipeline::MediaVerbs& media_verbs();

// play: libfapkit_pipeline_play.
pipeline::PlayVerb play_verb();

}  // namespace fapkit::cli
