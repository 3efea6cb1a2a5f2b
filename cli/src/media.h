// The image and video verbs, from libfapkit_pipeline_media opened on first use: the verbs
// that do not need them start without OpenCV, OSMesa and dlib (fapkit/pipeline/media.h).
#pragma once

#include "fapkit/pipeline/media.h"

namespace fapkit::cli {

// Throws fapkit::Failure naming what was looked for when the library cannot be opened.
const pipeline::MediaVerbs& media_verbs();

}  // namespace fapkit::cli
