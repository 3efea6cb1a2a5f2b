// Wavefront OBJ export of a face model (or any shape with its topology).
#pragma once

#include <filesystem>
#include <string>

#include "fapkit/face/model.h"

namespace fapkit {

// Vertices of `shape` (N × 3; the model's neutral shape when empty), UVs when the model
// has them, faces 1-based. FDP points are listed as comments: `# fdp 8.3 v 132`.
std::string write_obj(const FaceModel& model, const Vertices& shape = {});
void write_obj_file(const std::filesystem::path& path, const FaceModel& model,
                    const Vertices& shape = {});

}  // namespace fapkit
