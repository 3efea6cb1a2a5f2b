// A dataset of expression sequences: the manifest `fapkit synth` writes and `fapkit analyze`
// reads.
//
// {"format": "fapkit.dataset", "version": 1, "fps", "image_size": [w, h], "prototypes"?,
//  "items": [{"id", "person", "expression", "outlier", "frames", "truth", "fitted_truth",
//             "track"?}]} — paths relative to the manifest's folder.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace fapkit {

struct DatasetItem {
  std::string id, person, expression;
  bool outlier = false;
  std::string frames, truth, fitted_truth, track;
};

struct Dataset {
  double fps = 25;
  int image_width = 0, image_height = 0;  // pixels; 0 when the manifest does not say
  std::vector<DatasetItem> items;
  std::filesystem::path root;  // folder the paths are relative to
  std::string prototypes;      // folder of <expression>.fap prototype streams; may be empty
};

Dataset read_dataset(const std::filesystem::path& manifest);
// The same from text; `root` is the folder the paths are relative to.
Dataset parse_dataset(std::string_view text, const std::filesystem::path& root,
                      std::string_view source);
void write_dataset(const std::filesystem::path& manifest, const Dataset& dataset);

}  // namespace fapkit
