// `fapkit encode` (a track → .fap), `apply` (a .fap → a fitted face) and `clone` (a
// person's track → a fitted face): the paper's §4 encoding and §5 synthesis on files.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "fapkit/analysis/encode.h"
#include "fapkit/base/progress.h"

namespace fapkit::pipeline {

struct EncodeOptions {
  std::string track;   // dynamic model (fapkit track, or a representative.json)
  std::string model;   // empty: the one the track names
  std::string output;  // .fap, .csv or .json
  fapkit::EncodeOptions encoding;
};
struct EncodeSummary {
  std::size_t frames = 0, faps = 0;
  std::vector<std::string> warnings;  // the writer's, then one per FAP bounded
  std::vector<RangeBinding> bound;    // where estimates left the human range
};
EncodeSummary run_encode(const EncodeOptions& options, const Progress& progress = {});

struct ApplyOptions {
  std::string fap;     // .fap, .csv or .json stream
  std::string face;    // target fitted face (fapkit fit)
  std::string output;  // animation JSON
  bool values_x20 = false;
};
struct AnimationSummary {
  std::size_t frames = 0;
};
AnimationSummary run_apply(const ApplyOptions& options, const Progress& progress = {});

struct CloneOptions {
  std::string source;  // the tracked person (fapkit track)
  std::string face;    // target fitted face
  std::string output;  // animation JSON
};
AnimationSummary run_clone(const CloneOptions& options, const Progress& progress = {});

}  // namespace fapkit::pipeline
