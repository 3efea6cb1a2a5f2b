// ARKit-52 blendshape weights ↔ MPEG-4 FAPs, one table both ways, so that captures made
// with Apple's ARKit (Epic's Live Link Face) or MediaPipe's FaceLandmarker become FAP
// streams, and fapkit's streams drive tools built on those 52 shapes.
//
// A documented mapping, not a standard one. Each shape at weight 1 sets a few FAPs (its
// `terms`, in their FAPU); weights add, so a frame's FAPs are Σ weight × terms, bounded
// by the human range (fapkit/fap/human_range.h). Which FAPs a shape moves follows what
// Apple documents of the shape and the FACS action unit it corresponds to (the same
// correspondences as fapkit/face/action_units.h); the sizes are fapkit's, within a face's
// range. ARKit's Left/Right are the face's own sides, as MPEG-4's l/r. Notes:
//   eyeLook*    FAPs 23–26; at weight 1, in 0.631 rad, out 0.577, down 0.611, up 0.416:
//               the slopes of Live Link Face's eye angles against these shapes in a real
//               take (correlation 0.999 for yaw, 0.996 for pitch). A capture's own eye
//               angles, where it has them, set FAPs 23–26 instead (arkit_capture.h).
//   mouthLeft   both outer corners (53/54) move 200 MW/1024 the same way, the inner ones
//               (6/7) half as far: the mouth shifts, it does not stretch.
//   mouthRoll*  the outer lip line moves onto the inner one (the red of the lip rolls in);
//   mouthPress* the inner lip lines meet at the side: 2-D outlines of 3-D motions.
//   tongueOut   thrust_tongue_tip (45), shown by heads that have a tongue.
// Every shape has counterparts, so none is dropped.
//
// FAP → weights inverts the table: per frame, the weights in [0, 1] whose FAPs come
// closest to the frame's (fapkit/face/unit_table.h: bounded least squares, each FAP row
// scaled by its largest entry, a ridge of 0.003 choosing between shapes that cancel, such
// as eyeLookIn and eyeLookOut; it lowers every weight by 0.3 %). The inverse is exact for
// one shape alone and for the basic expressions' mixes, except at the lip corners: nine
// shapes (smile, frown, stretch and dimple of each side, and mouthLeft/Right) move eight
// FAPs (53/54, 6/7, 59/60, 12/13), so one mix of them has the FAPs of another, and the
// inverse returns the one with the smaller weights. On a real Live Link Face take every
// shape's curve comes back with correlation ≥ 0.95 (tests/converters/arkit_test.cpp).
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "fapkit/face/unit_table.h"
#include "fapkit/fap/stream.h"

namespace fapkit {

struct ArkitShape {
  std::string_view name;        // ARKit's camelCase name
  std::vector<UnitTerm> terms;  // the FAP values at weight 1
};

// The 52 shapes in ARKit's documented order (eyeBlinkLeft … tongueOut).
const std::vector<ArkitShape>& arkit_shapes();
// Index of `name` in arkit_shapes(), case-insensitive (Live Link Face writes PascalCase,
// MediaPipe camelCase); -1 if it is none of them.
int arkit_shape_index(std::string_view name);

using ArkitWeights = std::array<float, 52>;

// The FAPs of one frame's weights (NaN counts as 0): every FAP the table uses masked,
// rounded, and bounded by the human range; `bounded`, if given, is increased by the values
// the range cut.
FapFrame arkit_faps(const ArkitWeights& weights, int* bounded = nullptr);

// The weights of one frame's FAPs, in arkit_shapes() order. `warm` carries the previous
// frame's answer (faster); pass an empty vector for the first.
ArkitWeights arkit_weights(const FapFrame& frame, Eigen::VectorXd& warm);
ArkitWeights arkit_weights(const FapFrame& frame);

// CSV: `frame,time_s,eyeBlinkLeft,…,tongueOut`, one row per frame.
std::string write_arkit_csv(const FapStream& stream);

}  // namespace fapkit
