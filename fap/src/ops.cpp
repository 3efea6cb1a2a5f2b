#include "fapkit/fap/ops.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "fapkit/base/error.h"
#include "fapkit/base/limits.h"

namespace fapkit {

namespace {

// PCHIP slopes (Fritsch–Carlson) of FAP `fap` at its key frames, in value per input frame.
std::vector<double> pchip_slopes(const FapStream& in, int fap, const std::vector<std::size_t>& keys) {
  std::vector<double> slope(keys.size(), 0);
  const std::size_t n = keys.size();
  if (n < 2) return slope;
  std::vector<double> h(n - 1), delta(n - 1);
  for (std::size_t j = 0; j + 1 < n; ++j) {
    h[j] = static_cast<double>(keys[j + 1] - keys[j]);
    delta[j] = (in.frames[keys[j + 1]].get(fap) - in.frames[keys[j]].get(fap)) / h[j];
  }
  slope[0] = delta[0];
  slope[n - 1] = delta[n - 2];
  for (std::size_t j = 1; j + 1 < n; ++j) {
    if (delta[j - 1] * delta[j] <= 0) continue;
    const double w1 = 2 * h[j] + h[j - 1], w2 = h[j] + 2 * h[j - 1];
    slope[j] = (w1 + w2) / (w1 / delta[j - 1] + w2 / delta[j]);
  }
  // Monotone ends: no slope against the first or last secant.
  for (std::size_t e : {std::size_t{0}, n - 1}) {
    const double d = delta[e == 0 ? 0 : n - 2];
    if (slope[e] * d <= 0) slope[e] = 0;
  }
  return slope;
}

// FAP 1 and 2 (viseme, expression) of `out`: the latest input frame at or before `last`
// that carries them.
void hold_viseme_and_expression(const FapStream& in, std::size_t last, FapFrame& out) {
  for (std::size_t i = last + 1; i-- > 0;) {
    if (in.frames[i].has(1) && !out.has(1)) {
      out.mask.set(0);
      out.viseme = in.frames[i].viseme;
    }
    if (in.frames[i].has(2) && !out.has(2)) {
      out.mask.set(1);
      out.expression = in.frames[i].expression;
    }
    if (out.has(1) && out.has(2)) break;
  }
}

}  // namespace

FapStream resample(const FapStream& in, double fps, double duration_s, Interpolation interpolation) {
  if (!(fps > 0)) throw Error("resample: fps must be > 0");
  if (!(in.fps > 0)) throw Error("resample: the input stream has no frame rate");
  FapStream out;
  out.name = in.name;
  out.fps = fps;
  if (in.frames.empty()) return out;
  const double duration = duration_s > 0 ? duration_s : in.duration_s();
  const double frames = std::max(1.0, std::round(duration * fps));
  char rate[32];
  std::snprintf(rate, sizeof rate, "%g", fps);
  check_frames(frames < 9e18 ? static_cast<std::int64_t>(frames) : std::numeric_limits<std::int64_t>::max(),
               "resampling '" + in.name + "' to " + rate + " fps");
  const auto n_out = static_cast<std::size_t>(frames);
  out.frames.resize(n_out);
  for (std::size_t k = 0; k < n_out; ++k) out.frames[k].number = static_cast<std::int64_t>(k);

  // Input time of output frame k, in input frame indices.
  auto input_index = [&](std::size_t k) { return static_cast<double>(k) / fps * in.fps; };

  // Per FAP: the input frames that carry it, then linear interpolation between them.
  std::vector<std::size_t> keys;
  for (int fap = 3; fap <= kNumFaps; ++fap) {
    keys.clear();
    for (std::size_t i = 0; i < in.frames.size(); ++i)
      if (in.frames[i].has(fap)) keys.push_back(i);
    if (keys.empty()) continue;
    const bool held_to_end = keys.back() + 1 == in.frames.size();
    const std::vector<double> slope = interpolation == Interpolation::Pchip
                                          ? pchip_slopes(in, fap, keys)
                                          : std::vector<double>(keys.size(), 0);
    std::size_t j = 0;  // keys[j] <= t < keys[j + 1]
    for (std::size_t k = 0; k < n_out; ++k) {
      const double t = input_index(k);
      if (t < static_cast<double>(keys.front())) continue;
      if (t > static_cast<double>(keys.back()) && !held_to_end) continue;
      while (j + 1 < keys.size() && static_cast<double>(keys[j + 1]) <= t) ++j;
      double v = in.frames[keys[j]].get(fap);
      if (j + 1 < keys.size()) {
        const double a = static_cast<double>(keys[j]), b = static_cast<double>(keys[j + 1]);
        const double y1 = in.frames[keys[j + 1]].get(fap), hj = b - a, w = (t - a) / hj;
        if (interpolation == Interpolation::Pchip) {
          const double w2 = w * w, w3 = w2 * w;
          v = (2 * w3 - 3 * w2 + 1) * v + (w3 - 2 * w2 + w) * hj * slope[j] + (-2 * w3 + 3 * w2) * y1 +
              (w3 - w2) * hj * slope[j + 1];
        } else {
          v = (1 - w) * v + w * y1;
        }
      }
      out.frames[k].set(fap, static_cast<float>(v));
    }
  }
  for (std::size_t k = 0; k < n_out; ++k)
    hold_viseme_and_expression(in, std::min(in.frames.size() - 1, static_cast<std::size_t>(input_index(k))),
                               out.frames[k]);
  return out;
}

FapStream fill_from_counterparts(const FapStream& in) {
  FapStream out = in;
  // Three passes, each reading the state the previous one left: other lip contour,
  // mirror side, other lip contour again (so FAP 7 can come from 53 via 6 or 54).
  const auto passes = {lip_contour_fap, mirror_fap, lip_contour_fap};
  for (FapFrame& f : out.frames) {
    for (auto counterpart : passes) {
      const FapFrame before = f;
      for (int fap = 3; fap <= kNumFaps; ++fap) {
        const int c = counterpart(fap);
        if (!f.has(fap) && c && before.has(c)) f.set(fap, before.get(c));
      }
    }
  }
  return out;
}

}  // namespace fapkit
