// The camera the synthetic sequences are rendered with (ES0 ≈ 110 px at 640×480): the
// built-in face framed with a margin, another model framed alike by its own extent.
#pragma once

#include "fapkit/face/model_io.h"
#include "fapkit/player/renderer.h"

namespace fapkit::pipeline {

RenderOptions synth_camera(int width_px, int height_px, const FaceModel& model = builtin_face());

}  // namespace fapkit::pipeline
