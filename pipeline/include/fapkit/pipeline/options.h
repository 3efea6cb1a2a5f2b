// What several verbs' options share.
#pragma once

#include <string>

#include "fapkit/face/model.h"
#include "fapkit/base/progress.h"

namespace fapkit::pipeline {

// A face model as the user names it: "builtin", a fapkit .json model or a Candide-3 .wfm
// (with its FDP map, by default <stem>_fdp.tsv beside it).
struct ModelSpec {
  std::string model = "builtin";
  std::string fdp_map;
  FaceModel load() const;
};

}  // namespace fapkit::pipeline
