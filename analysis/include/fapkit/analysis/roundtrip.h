// The method's round trip, measured: what comes out of tracking and analysis against
// what went into the synthetic population.
//
// FAPs: a representative stream against its expression's prototype, FAP by FAP — the
// peak (the signed value of largest magnitude over the frames) of each FAP the prototype
// moves, its relative error |peak − prototype| / |prototype|, and whether its sign flipped.
//
// Motion: per FDP point, how much of its true motion a track follows — the tracked
// displacement from frame 0 projected on the true one, divided by the true one's
// length, at the frame where the point truly moves most.
#pragma once

#include <string>
#include <vector>

#include "fapkit/analysis/dynamic_model.h"
#include "fapkit/face/model.h"
#include "fapkit/fap/stream.h"

namespace fapkit {

struct FapComparison {
  int fap = 0;
  double prototype = 0, peak = 0;
  double relative_error = 0;  // |peak − prototype| / |prototype|
  bool flipped = false;       // peak and prototype of opposite signs
};

struct FapRoundTrip {
  std::vector<FapComparison> faps;  // the prototype's FAPs, by number
  double mean_relative_error = 0;
  int flipped = 0;
};

// The signed value of largest magnitude of `fap` over the frames (0 where never masked).
double fap_peak(const FapStream& stream, int fap);
FapRoundTrip compare_with_prototype(const FapStream& representative, const FapStream& prototype);

struct PointMotion {
  std::string fdp;
  double true_px = 0;   // length of the true displacement at its largest
  double followed = 0;  // tracked displacement projected on it, / its length (1 = all of it)
};

// The FDP points of `model` that truly move by more than `min_px` in `truth`.
std::vector<PointMotion> followed_motion(const DynamicModel& tracked, const DynamicModel& truth,
                                         const FaceModel& model, double min_px = 2.0);

}  // namespace fapkit
