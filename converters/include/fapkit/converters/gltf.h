// glTF 2.0 export (tinygltf): the face as a mesh with one morph target per FAP
// direction and an animation of the morph weights, for Blender, three.js and engines.
//
// - Base mesh: the neutral face (positions, normals, UVs, triangles), double-sided, in
//   metres (the eye distance ES0 = 63 mm), textured with the photo — its own bytes in a
//   GLB buffer view, not re-encoded.
// - Targets: bidirectional FAPs split into `<name>_pos` / `<name>_neg` so that weights
//   stay in [0, 1]; each target is the FAP's displacement field times the largest
//   value the stream uses in that direction (or the standard's range with all_targets).
//   Names in mesh.extras.targetNames. Sparse accessors where they are smaller.
// - Animation: morph weights at the stream's frame times (LINEAR), every frame with
//   `bake`, else only the keyframes needed to stay within `tolerance`; head rotation
//   (FAPs 48–50) as a rotation channel of a pivot node at FDP 7.1.
// - FDP points as named empty nodes ("FDP 8.3") under the face.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "fapkit/face/animate.h"
#include "fapkit/face/head.h"
#include "fapkit/fap/stream.h"

namespace fapkit {

struct MorphAnimation {
  std::string name = "face";
  Vertices neutral;  // model units, +y up
  std::vector<Triangle> triangles;
  std::vector<Eigen::Vector2d> uv_top_down;  // per vertex, may be empty
  std::vector<std::string> target_names;
  std::vector<Vertices> targets;  // displacements at weight 1
  double fps = 25;
  std::vector<std::vector<float>> weights;    // frames × targets, in [0, 1]
  std::vector<Eigen::Quaterniond> rotations;  // per frame; empty: no head motion
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  std::map<std::string, Eigen::Vector3d> points;  // FDP points of the neutral
  double units_per_es0 = 1;                       // the neutral's ES0, for metres
  // The full head's look (with_head): per-vertex colours (COLOR_0) and the skin atlas
  // (RGB, atlas_px², rows top-down) that uv_top_down points into.
  std::vector<std::array<float, 3>> colours;
  std::vector<std::uint8_t> atlas_rgb;
  int atlas_px = 0;
  // Per triangle, whether it takes the photo texture (empty: all do); the others are
  // written as a second primitive, coloured by COLOR_0 alone.
  std::vector<bool> photo_triangles;
};

// From a FAP stream on an animator's model (stream null: the static model, no animation).
MorphAnimation fap_morph_animation(const FaceAnimator& animator, const FapStream* stream,
                                   bool all_targets = false);
// The 52 ARKit shapes as targets (fapkit/converters/arkit.h: each shape's displacement is
// Σ its terms' value × FAP field), named as ARKit names them, and the stream's ARKit
// weights per frame; for tools that expect those names. What the shapes cannot express of
// a stream is not in the file.
MorphAnimation arkit_morph_animation(const FaceAnimator& animator, const FapStream* stream);
// From explicit per-frame shapes (fapkit.anim): one target per frame, weights one-hot.
MorphAnimation frame_morph_animation(const FaceModel& model, const std::vector<Vertices>& frames,
                                     double fps);

// The full head of a model as glTF writes it (fapkit/face/head.h), made once for any
// number of streams: with `photo`, the refined face keeps the photo (the control UVs
// carried over) and the teeth, tongue and cavity are a second primitive coloured by their
// vertices; without, skull, eyes and all, the UVs the head's atlas, painted here and
// embedded as the texture.
struct GltfHead {
  HeadMesh mesh;
  bool photo = false;
  std::vector<std::uint8_t> atlas_rgb;  // without a photo: atlas_px², RGB
  int atlas_px = 0;
};
GltfHead gltf_head(const FaceModel& model, bool photo);

// The same animation on that head: each target becomes the head's displacement at that
// target (the eyeballs' turn included).
MorphAnimation with_head(const MorphAnimation& control, const GltfHead& head);

struct GltfOptions {
  bool bake = false;         // one keyframe per frame
  double tolerance = 0.002;  // keyframe reduction: max weight error
  double metres_per_es0 = 0.063;
  std::string texture;  // a PNG or JPEG photo; empty: the head's atlas, or a skin colour
};

struct GltfSummary {
  int vertices = 0, triangles = 0, targets = 0, frames = 0, keyframes = 0, sparse_targets = 0;
  std::uintmax_t bytes = 0;
};

// Writes `.glb` (binary) or `.gltf` (JSON, buffers as data URIs) by extension, atomically.
GltfSummary write_gltf(const std::filesystem::path& path, const MorphAnimation& animation,
                       const GltfOptions& options = {});

// Keyframe reduction: the frames to keep so that linear interpolation between them
// reproduces every weight within `tolerance` (first and last always kept).
std::vector<int> reduce_keyframes(const std::vector<std::vector<float>>& weights, double tolerance);

}  // namespace fapkit
