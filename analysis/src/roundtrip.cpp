#include "fapkit/analysis/roundtrip.h"

#include <cmath>

#include "fapkit/base/error.h"

namespace fapkit {

double fap_peak(const FapStream& s, int fap) {
  double peak = 0;
  for (const FapFrame& f : s.frames)
    if (f.has(fap) && std::abs(f.get(fap)) > std::abs(peak)) peak = f.get(fap);
  return peak;
}

FapRoundTrip compare_with_prototype(const FapStream& representative, const FapStream& prototype) {
  FapRoundTrip r;
  for (int fap = 3; fap <= kNumFaps; ++fap) {
    const double p = fap_peak(prototype, fap);
    if (p == 0) continue;
    FapComparison c;
    c.fap = fap;
    c.prototype = p;
    c.peak = fap_peak(representative, fap);
    c.relative_error = std::abs(c.peak - p) / std::abs(p);
    c.flipped = c.peak * p < 0;
    r.mean_relative_error += c.relative_error;
    r.flipped += c.flipped;
    r.faps.push_back(c);
  }
  if (!r.faps.empty()) r.mean_relative_error /= static_cast<double>(r.faps.size());
  return r;
}

std::vector<PointMotion> followed_motion(const DynamicModel& tracked, const DynamicModel& truth,
                                         const FaceModel& model, double min_px) {
  if (tracked.node_count() != truth.node_count() || tracked.node_count() != model.vertex_count())
    throw Error("the track, its ground truth and the model differ in node count");
  const std::size_t frames = std::min(tracked.frames.size(), truth.frames.size());
  std::vector<PointMotion> out;
  for (const auto& [name, vertices] : model.fdp) {
    const std::vector<int>& vs =
        vertices;  // (a structured binding cannot be captured before C++20 in clang 14)
    auto at = [&](const Points2& p) {
      Eigen::Vector2d s = Eigen::Vector2d::Zero();
      for (int v : vs) s += p.row(v).transpose();
      return Eigen::Vector2d(s / static_cast<double>(vs.size()));
    };
    const Eigen::Vector2d t0 = at(truth.frames[0]), k0 = at(tracked.frames[0]);
    double best = 0;
    std::size_t apex = 0;
    for (std::size_t f = 1; f < frames; ++f) {
      const double d = (at(truth.frames[f]) - t0).norm();
      if (d > best) best = d, apex = f;
    }
    if (best <= min_px) continue;
    const Eigen::Vector2d d_true = at(truth.frames[apex]) - t0,
                          d_tracked = at(tracked.frames[apex]) - k0;
    out.push_back({name, best, d_tracked.dot(d_true) / d_true.squaredNorm()});
  }
  return out;
}

}  // namespace fapkit
