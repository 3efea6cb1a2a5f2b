// `fapkit import`: another tool's landmark track → a fapkit.track of the fitted model
// (fapkit/analysis/landmark_import.h), and the fitted neutral face beside it when asked.
// No image library: the landmarks are the input.
#pragma once

#include <string>

#include "fapkit/analysis/landmark_import.h"
#include "fapkit/base/progress.h"
#include "fapkit/pipeline/options.h"

namespace fapkit::pipeline {

enum class LandmarkSource {
  OpenFace,   // OpenFace 2.0 CSV
  Landmarks,  // 68-point CSV or JSON (fapkit/converters/landmark_formats.h)
};

struct ImportOptions {
  std::string input;
  LandmarkSource source = LandmarkSource::OpenFace;
  int face_id = -1;        // OpenFace: the face to take; < 0: the file's only face
  double fps = 0;          // > 0: overrides the file's (OpenFace: from its timestamps; else 25)
  std::string output;      // the track (.json)
  std::string fitted;      // when not empty: the fitted neutral face (.json)
  std::string expression;  // labels stored in the track (for analyze manifests)
  std::string person;
  ModelSpec model;
  LandmarkImportOptions import;
};

struct ImportSummary {
  LandmarkImportReport report;
  int nodes = 0;
  double fps = 0;
  bool has_head = false, has_gaze = false;
};

ImportSummary run_import(const ImportOptions& options, const Progress& progress = {});

}  // namespace fapkit::pipeline
