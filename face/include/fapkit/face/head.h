// The head a player shows and an exporter writes, built at load from a face model.
//
// A face model (the built-in one, Candide-3) is a control mesh: the wireframe the method
// fits, tracks and animates. Around it this builds what people look at:
//
// - the face, refined by `subdivisions` steps of the butterfly scheme (interpolating: every
//   control vertex, so every FDP point, stays where it is; its new vertices are fixed
//   linear combinations of the control vertices, so the FAP displacement fields refine
//   with it), the eye openings as patches of their own;
// - a closed skull, ear suggestions and a neck stub joined to the face's outline
//   (`closed_head`, for models whose outline is a single loop around the face);
// - eyeballs behind the lids that turn with the pupils (FAPs 23–26) about their centres and
//   move along z with 27–28;
// - upper teeth fixed to the skull, lower teeth and a tongue riding the jaw (the chin's
//   FDP point 2.1, which FAPs 3, 14 and 15 move), and a mouth cavity whose floor follows
//   the jaw.
//
// Every head vertex is `from_control · control + offset` in the head's own frame; the
// eyeballs add their rotation. `shape()` takes a control shape in any head pose: it finds
// the pose from the skull anchors (the vertices no expression moves), builds the head in
// the head's frame and puts it back. So one map serves the player (shapes) and the glTF
// exporter (neutral and per-FAP targets).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "fapkit/face/model.h"

namespace fapkit {

// What a head triangle is part of: decides its look and when it is drawn.
enum class HeadPart : std::uint8_t {
  Skin,        // the face's skin (photo-textured on fitted faces)
  Lip,         // the face's lips
  EyeOpening,  // the control mesh's eye triangles: drawn only with a photo (the real eyes)
  Scalp,       // skull, ears and neck: drawn only without a photo
  Eyeball,     // drawn only without a photo
  Teeth,
  Tongue,
  Mouth,  // the cavity behind the lips
};

// Whether the part's pixels come from the face's photo when there is one (else from
// the head's own colours).
inline bool photo_part(HeadPart p) {
  return p == HeadPart::Skin || p == HeadPart::Lip || p == HeadPart::EyeOpening;
}
// Whether the part is drawn with (`photo` true) or without a photo texture.
inline bool drawn_with(HeadPart p, bool photo) {
  if (p == HeadPart::EyeOpening) return photo;
  if (p == HeadPart::Scalp || p == HeadPart::Eyeball) return !photo;
  return true;
}

struct HeadOptions {
  int subdivisions = 1;     // butterfly steps: each multiplies the face's triangles by 4
  bool closed_head = true;  // skull, ears and neck (when the outline allows)
};

struct HeadMesh {
  // Head vertex = from_control · control vertices + offset (head frame), then eyeballs.
  Eigen::SparseMatrix<double, Eigen::RowMajor> from_control;
  Vertices offset;
  Vertices neutral;  // the head on the neutral control shape
  std::vector<Triangle> triangles;
  std::vector<HeadPart> parts;  // per triangle
  // Every triangle counter-clockwise seen from outside (the cavity from inside): back
  // faces may be culled. False when the model's own winding is inconsistent.
  bool consistent = false;
  // Per vertex: the colour under white light (linear RGB in [0, 1]) and the UV of the
  // head's skin atlas (v down, see head_skin_atlas).
  std::vector<std::array<float, 3>> colours;
  std::vector<Eigen::Vector2d> atlas_uvs;
  int face_vertices = 0;  // the first ones: the refined face (skin, lips, eye openings)

  // The eyeballs: their vertices, centre and radius in the neutral, the control vertices
  // of the pupil (its FDP point) that turn them.
  struct Eye {
    std::vector<int> vertices;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double radius = 0;
    std::vector<int> pupil;
    Eigen::Vector3d pupil_neutral = Eigen::Vector3d::Zero();
  };
  std::vector<Eye> eyes;
  double gaze_radius = 0;  // the model's eyeball radius: pupil shift / radius = angle

  double iris_fraction = 0;  // the iris radius over the eyeball radius (for the atlas)

  std::vector<int> anchors;  // control vertices that give the head's pose
  Vertices anchor_neutral;

  int vertex_count() const { return static_cast<int>(neutral.rows()); }
  // The head for a control shape (the model's topology, any head pose).
  Vertices shape(const Vertices& control) const;
  // The model's per-vertex UVs (v down) carried onto the head; zero on parts that have none.
  std::vector<Eigen::Vector2d> carry_uvs(const std::vector<Eigen::Vector2d>& control_uvs) const;
  // Where the skin is compressed, per face vertex (the first face_vertices of `head_shape`,
  // a shape() of this head): the mean shortening of its skin edges against the neutral,
  // max(0, 1 − length / neutral length), averaged once more with its neighbours'. 0 at
  // rest and where the skin stretches; about 0.1–0.3 where a smile bunches the cheek
  // against the nasolabial line or a frown gathers the brows. The player darkens it: the
  // folds and wrinkles compressed skin makes.
  std::vector<float> compression(const Vertices& head_shape) const;

  // The nasolabial folds, one per side: a band of skin from beside the nose wing (FDP 9.1,
  // 9.2) down and out past the lip corner (8.3, 8.4), which deepens as the corner rises
  // towards the nose (a smile's zygomatic pull, a raised upper lip), measured as the
  // corner's distance from the line through both nose wings, shorter than at rest.
  struct Fold {
    int wing = -1, corner = -1;  // control vertices
    double rest = 0;             // the corner's distance from the wings' line, neutral
    std::vector<float> weight;   // per face vertex, 0..1: how much of the band it is
  };
  std::vector<Fold> nasolabial;  // empty when the model lacks the four FDP points
  // Per face vertex, how deep the folds are on a control shape (any head pose), 0..1:
  // nothing until the corner has come 6 % closer to the wings' line, full at 14 %.
  std::vector<float> nasolabial_depth(const Vertices& control) const;
};

HeadMesh build_head(const FaceModel& model, const HeadOptions& options = {});

// The skin atlas the head's atlas_uvs point into: size × size RGB, rows top-down. The
// face's skin (colour variation, cheeks, lips, brows painted where the model's FDP points
// put them, so they move with the skin), an iris for the eyeballs and a white patch for
// the parts coloured by their vertices.
std::vector<std::uint8_t> head_skin_atlas(const FaceModel& model, const HeadMesh& head,
                                          int size = 1024);

// Where the atlas keeps its parts (u across, v down, in [0, 1]): the face's own UVs are
// squeezed into u ∈ [0, kAtlasFaceWidth); the iris square and the white patch sit in the
// strip to the right.
inline constexpr double kAtlasFaceWidth = 0.875;
inline constexpr double kAtlasStrip = 1 - kAtlasFaceWidth;  // the strip's width and a square's side
inline constexpr double kAtlasPad = 0.03;  // around the face, painted too (filtering reaches it)
// A model UV (v up, [0, 1]²) → the atlas (v down).
inline Eigen::Vector2d atlas_face_uv(const Eigen::Vector2d& uv) {
  const double u = std::clamp(uv.x(), 0.0, 1.0), v = std::clamp(uv.y(), 0.0, 1.0);
  return {kAtlasPad + (kAtlasFaceWidth - 2 * kAtlasPad) * u,
          kAtlasPad + (1 - 2 * kAtlasPad) * (1 - v)};
}

}  // namespace fapkit
