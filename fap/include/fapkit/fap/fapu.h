// Facial Animation Parameter Units, measured on a neutral face.
#pragma once

#include <functional>
#include <optional>
#include <string_view>

#include "fapkit/fap/tables.h"

namespace fapkit {

struct Point3 {
  double x = 0, y = 0, z = 0;
};

// The five FAPU distances of a neutral face, in the face's own units (model units or
// pixels). One FAP unit is the distance / 1024; AU is 1e-5 rad.
struct Fapu {
  double es0 = 0;     // pupil to pupil, 3.5–3.6
  double irisd0 = 0;  // upper to lower eyelid, 3.1–3.3 (3.2–3.4 if the left is missing)
  double ens0 = 0;    // eye line (midpoint of 3.5, 3.6) to nose bottom 9.15, vertically
  double mns0 = 0;    // nose bottom 9.15 to mouth 2.2, vertically
  double mw0 = 0;     // mouth width, 8.3–8.4

  // The displacement (or, for AU, the angle in radians) of one FAP unit of `unit`.
  double unit(FapUnit unit) const;

  // Measures the FAPU from FDP point positions; `point(name)` returns a point or
  // nothing. Throws fapkit::Error naming the first missing point. ENS0 and MNS0 are
  // measured along y (the face is taken upright), the others as 3-D distances.
  static Fapu from_points(const std::function<std::optional<Point3>(std::string_view)>& point);
};

}  // namespace fapkit
