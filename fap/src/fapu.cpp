#include "fapkit/fap/fapu.h"

#include <cmath>
#include <string>

#include "fapkit/base/error.h"

namespace fapkit {
namespace {

double distance(const Point3& a, const Point3& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   (a.z - b.z) * (a.z - b.z));
}

}  // namespace

double Fapu::unit(FapUnit u) const {
  switch (u) {
    case FapUnit::MNS: return mns0 / 1024;
    case FapUnit::MW: return mw0 / 1024;
    case FapUnit::ENS: return ens0 / 1024;
    case FapUnit::ES: return es0 / 1024;
    case FapUnit::IRISD: return irisd0 / 1024;
    case FapUnit::AU: return 1e-5;
    case FapUnit::None: return 0;
  }
  return 0;
}

Fapu Fapu::from_points(const std::function<std::optional<Point3>(std::string_view)>& point) {
  auto need = [&](std::string_view name) {
    std::optional<Point3> p = point(name);
    if (!p) throw Error("FAPU needs FDP point " + std::string(name) + ", which the face lacks");
    return *p;
  };
  Fapu f;
  const Point3 left_pupil = need("3.5"), right_pupil = need("3.6");
  f.es0 = distance(left_pupil, right_pupil);
  if (point("3.1") && point("3.3")) {
    f.irisd0 = distance(need("3.1"), need("3.3"));
  } else {
    f.irisd0 = distance(need("3.2"), need("3.4"));
  }
  const Point3 nose = need("9.15");
  const double eye_line_y = (left_pupil.y + right_pupil.y) / 2;
  f.ens0 = std::abs(eye_line_y - nose.y);
  f.mns0 = std::abs(nose.y - need("2.2").y);
  f.mw0 = distance(need("8.3"), need("8.4"));
  return f;
}

}  // namespace fapkit
