// The face model: a 3-D triangle mesh with UVs, its MPEG-4 feature points, and how
// FAPs drive it.
//
// Units are the model's own ("model units"); FAPU measured on the neutral mesh make
// FAP values comparable across models. Axes are MPEG-4's: +x towards the face's own
// left (the viewer's right), +y up, +z towards the viewer.
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fapkit/fap/fapu.h"

namespace fapkit {

using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;  // N × 3
using Points2 = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;  // N × 2 (image points)
using Triangle = std::array<int, 3>;

enum class Region { Skin, Eye, Lip };

// One vertex a FAP moves, and how far per FAP unit of displacement: the vertex moves by
// value × FAPU-unit × `per_unit` (per_unit = weight × the FAP's direction for the
// built-in model; Candide-3's own animation-unit vectors for Candide).
struct FapDrive {
  int vertex = 0;
  Eigen::Vector3d per_unit = Eigen::Vector3d::Zero();
};

struct FaceModel {
  std::string name;
  Vertices vertices;                 // neutral shape
  std::vector<Triangle> triangles;   // counter-clockwise from the front where consistent
  std::vector<Eigen::Vector2d> uvs;  // per vertex, [0, 1]², v up; may be empty
  std::vector<Region> regions;       // per triangle; empty = all skin
  // FDP point → vertices; the point is their mean (Candide's pupils are 4 vertices).
  std::map<std::string, std::vector<int>, std::less<>> fdp;
  // FDP points that are positions rather than vertices (7.1, the head's pivot).
  std::map<std::string, Eigen::Vector3d, std::less<>> fdp_extra;
  std::vector<int> mouth_loop;              // inner-lip contour, counter-clockwise
  std::vector<std::vector<int>> eye_loops;  // eye openings
  std::vector<int> anchors;                 // skull vertices that expressions leave still
  // Per FAP number (3..68): the vertices it moves beyond its own FDP point's default.
  // A FAP with no entry moves its FDP point's vertices by its table direction.
  std::map<int, std::vector<FapDrive>> drives;
  // True when `drives` are the model's own complete animation units (Candide-3):
  // they can be applied directly, without the deformation.
  bool has_animation_units = false;
  double eyeball_radius = 0;  // model units; eyeball FAPs (23–26) move pupils by r·θ

  int vertex_count() const { return static_cast<int>(vertices.rows()); }

  // `uvs` with v counted down from the image's top row, as textures are stored.
  std::vector<Eigen::Vector2d> uvs_top_down() const;

  // Position of an FDP point on a shape with this model's topology (defaults to the
  // neutral shape), or nothing when the model lacks the point.
  std::optional<Eigen::Vector3d> fdp_position(std::string_view name) const;
  std::optional<Eigen::Vector3d> fdp_position(std::string_view name, const Vertices& shape) const;

  // FAPU measured on the neutral shape; throws fapkit::Error when a point is missing.
  Fapu fapu() const;

  // The FAP drives in effect: `drives` where given, else the FDP point's vertices with
  // the FAP's table direction (translations only). Empty for FAPs the model cannot show.
  std::vector<FapDrive> drives_for(int fap) const;

  // Checks indices and sizes; throws fapkit::Error naming `source` and what is wrong.
  void validate(const std::string& source) const;
};

// Unique undirected edges of the triangles, (i < j), sorted.
std::vector<std::array<int, 2>> mesh_edges(const std::vector<Triangle>& triangles);

// Each undirected edge (i < j) of the triangles → the indices of the triangles that use it,
// in ascending order: one on a boundary, two inside a manifold mesh.
using EdgeTriangles = std::map<std::pair<int, int>, std::vector<int>>;
EdgeTriangles edge_triangles(const std::vector<Triangle>& triangles);

// A FAP's unit direction in the model's frame (x to the face's left, y up, z forward),
// from the FAP table's axis and sign; zero for rotations and the visemes/expressions.
Eigen::Vector3d fap_direction(int fap);

// Smooth vertex normals of a shape: the area-weighted sum of its triangles' normals, unit
// length; +z for a vertex on no triangle (or only degenerate ones).
Vertices vertex_normals(const Vertices& shape, const std::vector<Triangle>& triangles);

}  // namespace fapkit
