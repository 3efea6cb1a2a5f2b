// `fapkit analyze`: the paper's §4 — a dataset's dynamic models → per expression the
// representative (generalized median) model, its .fap stream, a Fig. 5-like picture, and
// the dispersion table (paper Table 1) with and without trimming.
//
// OUT/<expression>/representative.json  the representative as a fapkit.track file, in the
//                                       nominal frame (kNominal* below)
// OUT/<expression>.fap                  its FAP stream (PCHIP over `duration_s` at `fps`)
// OUT/<expression>_frames.png           its 5 frames as wireframes
// OUT/dispersion.csv, dispersion.md     the table; OUT/analysis.json everything else
// OUT/roundtrip.md                      with the dataset's prototypes: each .fap against its
//                                       prototype, FAP by FAP
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "fapkit/analysis/roundtrip.h"
#include "fapkit/analysis/statistics.h"
#include "fapkit/base/progress.h"

namespace fapkit::pipeline {

struct AnalyzeOptions {
  std::filesystem::path manifest, out;
  AnalysisOptions analysis;
  double fps = 25, duration_s = 2;
};

struct ExpressionResult {
  ClassAnalysis analysis;
  std::vector<std::string> ids;          // model ids in the class, in analysis order
  std::vector<std::string> trimmed_ids;  // trimmed in at least one displacement set
  std::vector<std::string> planted_outliers;
  bool has_prototype = false;  // the dataset names one: `round_trip` holds the comparison
  FapRoundTrip round_trip;     // the .fap against the prototype, FAP by FAP
  std::filesystem::path fap, picture, representative;
};

struct AnalyzeSummary {
  std::vector<ExpressionResult> expressions;
  int models = 0, from_truth = 0;  // items analysed from ground truth (no track)
  double seconds = 0;
};

AnalyzeSummary run_analyze(const AnalyzeOptions& options, const Progress& progress = {});

// The nominal frame of the representatives: normalised x × ES0 px about the centre.
inline constexpr int kNominalWidthPx = 640, kNominalHeightPx = 480;
inline constexpr double kNominalEs0Px = 100;       // pixels per normalised x unit
inline constexpr double kNominalCentreXPx = 320;   // where x = 0 lands
inline constexpr double kNominalEyeLineYPx = 170;  // where the neutral eye line lands

// The representative in the nominal frame, as a track file's dynamic model.
DynamicModel to_nominal(const NormalizedModel& m);

}  // namespace fapkit::pipeline
