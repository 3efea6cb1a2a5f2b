// What `fapkit info` shows about a stream.
#pragma once

#include <string>
#include <vector>

#include "fapkit/fap/fap_io.h"

namespace fapkit {

struct FapRange {
  int fap = 0;
  float min = 0, max = 0;
  std::int64_t frames = 0;  // frames that carry it
};

struct FapSummary {
  std::string version, name;
  double fps = 0;
  std::int64_t frames = 0;
  double duration_s = 0;
  FrameNumbering numbering = FrameNumbering::Empty;
  std::vector<FapRange> faps;  // used FAPs, increasing number
};

FapSummary summarize(const FapStream& stream, const FapReadReport& report);

}  // namespace fapkit
