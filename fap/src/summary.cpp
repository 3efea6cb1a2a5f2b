#include "fapkit/fap/summary.h"

#include <algorithm>

namespace fapkit {

FapSummary summarize(const FapStream& s, const FapReadReport& report) {
  FapSummary out;
  out.version = report.version;
  out.name = s.name;
  out.fps = s.fps;
  out.frames = static_cast<std::int64_t>(s.frames.size());
  out.duration_s = s.duration_s();
  out.numbering = report.numbering;
  std::array<FapRange, kNumFaps> ranges{};
  for (const FapFrame& f : s.frames) {
    for (int fap = 1; fap <= kNumFaps; ++fap) {
      if (!f.has(fap)) continue;
      FapRange& r = ranges[fap - 1];
      const float v = fap == 1   ? static_cast<float>(f.viseme.select1)
                      : fap == 2 ? static_cast<float>(f.expression.select1)
                                 : f.get(fap);
      if (r.frames == 0) r.min = r.max = v;
      r.min = std::min(r.min, v);
      r.max = std::max(r.max, v);
      ++r.frames;
    }
  }
  for (int fap = 1; fap <= kNumFaps; ++fap) {
    if (ranges[fap - 1].frames == 0) continue;
    ranges[fap - 1].fap = fap;
    out.faps.push_back(ranges[fap - 1]);
  }
  return out;
}

}  // namespace fapkit
