// `fapkit export`: a face, static or animated, as .glb/.gltf.
#pragma once

#include <string>
#include <vector>

#include "fapkit/converters/gltf.h"
#include "fapkit/pipeline/options.h"

namespace fapkit::pipeline {

struct ExportOptions {
  std::string fap;             // a stream: morph targets + a weight animation
  std::string anim;            // or an animation (apply, clone): one target per frame
  ModelSpec model;             // without `face` or `anim`
  std::string face;            // a fitted face: its neutral shape and photo
  bool all_targets = false;    // every FAP direction, not only the stream's
  bool arkit_targets = false;  // the 52 ARKit shapes as targets instead of the FAP directions
  bool control_mesh = false;   // the model's control mesh instead of the full head
                               // (the head is exported when there is no photo texture)
  bool values_x20 = false;
  GltfOptions gltf;    // gltf.texture empty: the fitted face's photo, if any
  std::string output;  // .glb or .gltf
  // Many streams in one call, instead of `fap` and `output`: every input (.fap/.csv/.json
  // files, or folders of them) on the one model or face → <output_dir>/<stem>.<to>.
  std::vector<std::string> inputs;
  std::string output_dir;
  std::string to = "glb";  // glb or gltf
  int jobs = 1;            // inputs exported at once
};
struct ExportedFile {
  std::string input, output;
  GltfSummary gltf;
  std::string error;  // not empty: this input failed and wrote nothing
};
struct ExportSummary {
  GltfSummary gltf;                 // one input: its export
  std::vector<ExportedFile> files;  // with output_dir, in the input order
  int failed = 0;
  double seconds = 0;
  std::vector<std::string> notes;  // what the user should know (a fitted face's photo gone)
};
ExportSummary run_export(const ExportOptions& options, const Progress& progress = {});

}  // namespace fapkit::pipeline
