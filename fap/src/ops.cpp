#include "fapkit/fap/ops.h"

#include <algorithm>
#include <cmath>

#include "fapkit/fap/error.h"

namespace fapkit {

FapStream resample(const FapStream& in, double fps, double duration_s) {
  if (!(fps > 0)) throw Error("resample: fps must be > 0");
  if (!(in.fps > 0)) throw Error("resample: the input stream has no frame rate");
  FapStream out;
  out.name = in.name;
  out.fps = fps;
  if (in.frames.empty()) return out;
  const double duration = duration_s > 0 ? duration_s : in.duration_s();
  const auto n_out = static_cast<std::size_t>(std::max(1.0, std::round(duration * fps)));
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
    std::size_t j = 0;  // keys[j] <= t < keys[j + 1]
    for (std::size_t k = 0; k < n_out; ++k) {
      const double t = input_index(k);
      if (t < static_cast<double>(keys.front())) continue;
      if (t > static_cast<double>(keys.back()) && !held_to_end) continue;
      while (j + 1 < keys.size() && static_cast<double>(keys[j + 1]) <= t) ++j;
      float v = in.frames[keys[j]].get(fap);
      if (j + 1 < keys.size()) {
        const double a = static_cast<double>(keys[j]), b = static_cast<double>(keys[j + 1]);
        const double w = (t - a) / (b - a);
        v = static_cast<float>((1 - w) * v + w * in.frames[keys[j + 1]].get(fap));
      }
      out.frames[k].set(fap, v);
    }
  }
  // FAP 1 and 2: the latest carrying input frame at or before t.
  for (std::size_t k = 0; k < n_out; ++k) {
    const auto last = std::min(in.frames.size() - 1, static_cast<std::size_t>(input_index(k)));
    for (std::size_t i = last + 1; i-- > 0;) {
      if (in.frames[i].has(1) && !out.frames[k].has(1)) {
        out.frames[k].mask.set(0);
        out.frames[k].viseme = in.frames[i].viseme;
      }
      if (in.frames[i].has(2) && !out.frames[k].has(2)) {
        out.frames[k].mask.set(1);
        out.frames[k].expression = in.frames[i].expression;
      }
      if (out.frames[k].has(1) && out.frames[k].has(2)) break;
    }
  }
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
