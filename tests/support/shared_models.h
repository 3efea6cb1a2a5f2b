// The face models tests check on: the built-in face, and Candide-3 when ../shared has it.
#pragma once

#include <cstdio>
#include <filesystem>
#include <vector>

#include "fapkit/face/model_io.h"
#include "shared_data.h"

namespace fapkit::test {

// The built-in face, and Candide-3 when ../shared has it (a note says when it does not).
inline std::vector<FaceModel> builtin_and_candide() {
  std::vector<FaceModel> models = {builtin_face()};
  const std::filesystem::path candide = shared_dir() / "models" / "candide3.wfm";
  if (std::filesystem::exists(candide))
    models.push_back(load_face_model(candide.string()));
  else
    std::printf("note: Candide-3 not checked: needs %s (../shared/models)\n", candide.c_str());
  return models;
}

}  // namespace fapkit::test
