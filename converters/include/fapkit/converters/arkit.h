// FAP → ARKit-52 blendshape weights, so that tools built on ARKit / MediaPipe
// blendshapes can use fapkit's streams.
//
// A documented mapping, not a standard one: each ARKit shape is driven by one or more
// FAP directions, each contributing max(0, sign × value) / full, and the sum is clamped
// to [0, 1]. `full` is the FAP value at which the shape is fully on (e.g. jawOpen at
// open_jaw = 600 MNS units; eyeBlink at close_t_eyelid = 1024 IRISD units, lids shut).
// ARKit's Left/Right are the face's own sides, as MPEG-4's l/r. Shapes with no FAP
// counterpart (mouthClose, mouthDimple*, mouthPress*, mouthRoll*) stay 0.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "fapkit/fap/stream.h"

namespace fapkit {

struct ArkitTerm {
  int fap;
  int sign;     // +1: positive FAP values drive the shape, −1: negative ones
  double full;  // |value| at which this term alone gives weight 1
};

struct ArkitShape {
  std::string_view name;
  std::vector<ArkitTerm> terms;  // empty: no FAP counterpart
};

// The 52 shapes in ARKit's documented order, with their FAP terms.
const std::vector<ArkitShape>& arkit_shapes();

// Weights of one frame, in arkit_shapes() order.
std::array<float, 52> arkit_weights(const FapFrame& frame);

// CSV: `frame,time_s,eyeBlinkLeft,…,tongueOut`, one row per frame.
std::string write_arkit_csv(const FapStream& stream);

}  // namespace fapkit
