// A dynamic facial expression model (paper §1): the frames of one sequence, each a
// grid of node positions, with per-node tracked/lost flags and labels.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "fapkit/face/model.h"

namespace fapkit {

struct DynamicModel {
  std::string model = "builtin";  // model spec (topology)
  std::string person, expression, sequence;
  double fps = 25;
  int image_width = 0, image_height = 0;
  std::vector<Points2> frames;  // per frame, N × 2 node positions (pixels, y down)
  std::vector<std::vector<unsigned char>>
      lost;                   // per frame, per node: 1 = lost (placed by deformation)
  std::vector<int> anchored;  // frames where the tracker was pulled to detected landmarks

  int node_count() const { return frames.empty() ? 0 : static_cast<int>(frames[0].rows()); }
};

// JSON: {"format": "fapkit.track", "version": 1, "model", "person", "expression",
//        "sequence", "fps", "image_size", "frames": [{"positions": [[x, y], …],
//        "lost": [0, 1, …], "fdp": {"8.3": [x, y], …}}, …], "anchored": [frame, …]?}
// The FDP positions are written for other tools (FAP extraction needs them); reading
// uses "positions". `model` supplies the FDP map when writing; it may be null.
std::string write_dynamic_model(const DynamicModel& m, const FaceModel* model);
DynamicModel read_dynamic_model(std::string_view text, std::string_view source = "<memory>");
DynamicModel read_dynamic_model_file(const std::filesystem::path& path);

}  // namespace fapkit
