// `fapkit model info` and `model export`: face models.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "fapkit/fap/fapu.h"
#include "fapkit/pipeline/options.h"

namespace fapkit::pipeline {

struct ModelInfoOptions {
  ModelSpec model;
};
struct ModelInfoSummary {
  std::string name;
  int vertices = 0;
  std::size_t triangles = 0, fdp_points = 0;
  int frontal_fdp = 0;                       // frontal FDP points (groups 2–5, 8, 9, 11)
  std::vector<std::string> frontal_missing;  // of those, the ones the model lacks
  Fapu fapu;                                 // in model units
  std::vector<int> animated_faps;            // FAPs that move the model
  bool animation_units = false;              // it also has its own (Candide-3) units
};
ModelInfoSummary run_model_info(const ModelInfoOptions& options, const Progress& progress = {});

struct ModelExportOptions {
  ModelSpec model;
  std::string output;  // .obj or .json (fapkit model)
};
struct ModelExportSummary {
  int vertices = 0;
  std::size_t triangles = 0;
};
ModelExportSummary run_model_export(const ModelExportOptions& options,
                                    const Progress& progress = {});

}  // namespace fapkit::pipeline
