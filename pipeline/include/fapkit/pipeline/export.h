// `fapkit export`: a face, static or animated, as .glb/.gltf.
#pragma once

#include <string>

#include "fapkit/converters/gltf.h"
#include "fapkit/pipeline/options.h"

namespace fapkit::pipeline {

struct ExportOptions {
  std::string fap;           // a stream: morph targets + a weight animation
  std::string anim;          // or an animation (apply, clone): one target per frame
  ModelSpec model;           // without `face` or `anim`
  std::string face;          // a fitted face: its neutral shape and photo
  bool all_targets = false;  // every FAP direction, not only the stream's
  bool values_x20 = false;
  GltfOptions gltf;    // gltf.texture empty: the fitted face's photo, if any
  std::string output;  // .glb or .gltf
};
struct ExportSummary {
  GltfSummary gltf;
  double seconds = 0;
};
ExportSummary run_export(const ExportOptions& options, const Progress& progress = {});

}  // namespace fapkit::pipeline
