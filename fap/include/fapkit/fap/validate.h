// Strict checks on a FAP stream beyond what the reader needs to parse it.
#pragma once

#include <string>
#include <vector>

#include "fapkit/fap/fap_io.h"

namespace fapkit {

struct ValidationIssue {
  std::int64_t frame = -1;  // frame index (0-based), -1 for the whole stream
  int fap = 0;              // FAP number, 0 when none
  std::string message;
};

// Values within the standard's intra-frame ranges, FAP 1/2 fields in range, fps > 0,
// frame numbers increasing (0/1-based or milliseconds), declared frame count matching.
// `report` (from the reader) may be null.
std::vector<ValidationIssue> validate(const FapStream& stream, const FapReadReport* report);

}  // namespace fapkit
