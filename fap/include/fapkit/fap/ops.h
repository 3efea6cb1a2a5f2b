// Explicit operations on FAP streams: resampling and filling from counterparts.
#pragma once

#include "fapkit/fap/stream.h"

namespace fapkit {

enum class Interpolation {
  Linear,  // straight lines between the frames that carry a FAP
  Pchip,   // monotone piecewise cubic (Fritsch–Carlson): smooth, no overshoot past the keys
};

// Resamples to `fps` over `duration_s` seconds (≤ 0: the stream's own duration).
// Frame k of the input sits at time k / fps_in. Each FAP is interpolated linearly
// between the nearest input frames that carry it, and is masked in an output frame
// when that frame's time lies within the span of the input frames carrying it
// (times past the last input frame hold the last frame). FAP 1 and 2 take the value
// of the latest input frame at or before the time (they are not interpolable).
// Output frames are numbered 0, 1, 2, …
FapStream resample(const FapStream& stream, double fps, double duration_s = 0,
                   Interpolation interpolation = Interpolation::Linear);

// Fills each frame's unmasked FAPs from a masked counterpart, as players do, in three
// passes that each see the previous one's result: the same motion on the other lip
// contour (inner 4..13 ↔ outer 51..60), the mirror FAP on the face's other side
// (6 ↔ 7, 19 ↔ 20, …), the other lip contour again. A mirrored FAP takes the same
// value: the table's directions make mirror pairs symmetric.
FapStream fill_from_counterparts(const FapStream& stream);

}  // namespace fapkit
