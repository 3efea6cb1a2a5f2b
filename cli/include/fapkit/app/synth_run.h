// `fapkit synth`: the synthetic population rendered with the player, saved with its
// ground truth and a manifest.
//
// Layout of DIR: manifest.json; per sequence <id>/frames/frame_%05d.png (640×480 by
// default, with camera noise), <id>/truth.json (a fapkit.track dynamic model of the
// true node positions) and <id>/fitted_truth.json (the true neutral placement).
#pragma once

#include <filesystem>
#include <functional>
#include <opencv2/core.hpp>
#include <string>

#include "fapkit/analysis/synth.h"
#include "fapkit/face/model_io.h"
#include "fapkit/player/renderer.h"

namespace fapkit {

struct SynthRunOptions {
  std::filesystem::path dir;
  SynthOptions synth;
  cv::Size size{640, 480};
  double fps = 25;
  double noise_sigma = 2.0;  // camera noise, grey levels
  int texture_size = 512;
  // The face model the persons are made from and rendered with (a .wfm or model JSON);
  // empty: the built-in face. A population of another model guards against grading the
  // tracker on its own model.
  std::filesystem::path model;
};

struct SynthRunSummary {
  int sequences = 0, frames = 0, outliers = 0;
  double seconds = 0;
};

using Progress = std::function<void(int, int)>;

SynthRunSummary run_synth(const SynthRunOptions& options, const Progress& progress = {});

// The manifest: {"format": "fapkit.dataset", "version": 1, "fps", "image_size", "prototypes"?,
//   "items": [{"id", "person", "expression", "outlier", "frames", "truth", "fitted_truth",
//              "track"?}]} — paths relative to the manifest's folder.
struct DatasetItem {
  std::string id, person, expression;
  bool outlier = false;
  std::string frames, truth, fitted_truth, track;
};
struct Dataset {
  double fps = 25;
  cv::Size size;
  std::vector<DatasetItem> items;
  std::filesystem::path root;  // folder the paths are relative to
  std::string
      prototypes;  // folder of <expression>.fap prototype streams (synth writes one); may be empty
};
Dataset read_dataset(const std::filesystem::path& manifest);
// The same from text; `root` is the folder the paths are relative to.
Dataset parse_dataset(std::string_view text, const std::filesystem::path& root,
                      std::string_view source);
void write_dataset(const std::filesystem::path& manifest, const Dataset& dataset);

// The camera the synthetic sequences are rendered with (ES0 ≈ 110 px at 640×480).
RenderOptions synth_camera(cv::Size size, const FaceModel& model = builtin_face());

}  // namespace fapkit
