// The full head's construction, shared by head.cpp (the face, the head as a whole) and
// head_parts.cpp (skull, ears, neck, eyes and mouth around it). Private to fapkit::face.
#pragma once

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "fapkit/base/error.h"
#include "fapkit/face/head.h"

namespace fapkit::head_build {

// A head vertex under construction: Σ weight × control vertex + offset (head frame).
using Row = std::map<int, double>;

inline Row scaled(const Row& r, double k) {
  Row out;
  for (const auto& [v, w] : r) out[v] = w * k;
  return out;
}
inline void add_to(Row& into, const Row& r, double k) {
  for (const auto& [v, w] : r) into[v] += w * k;
}
// The point a row stands for on the neutral control mesh (without an offset).
inline Eigen::Vector3d at_rest(const Row& r, const Vertices& control) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (const auto& [c, w] : r) p += w * control.row(c).transpose();
  return p;
}

// Head proportions in eye distances (ES0): the skull is an ellipsoid through the face's
// temples and hairline, about 3 ES0 (190 mm) from the brow to its back and 1.9 ES0
// (120 mm) above the eyes at the top, as adult heads are; the neck an elliptic cylinder
// below it.
// In front of its centre the skull's depth radius is the face's own roundness (the built-in
// face is curved as an ellipse of half-width 1.3 and depth 0.95 about a centre 0.72 behind
// the pupils), so that the face's sides run into the skull; behind it, 2.1.
constexpr double kSkullRadius[3] = {1.30, 1.90, 0.95};
constexpr double kSkullBackRadius = 2.1;
constexpr double kSkullCentreAboveEyes = 0.15;
constexpr double kSkullCentreBehindPupils = 0.72;
constexpr double kNeckRadius[2] = {0.62, 0.68};
constexpr double kNeckLength = 2.0;
constexpr int kSkullRings = 12;

// The head under construction: rows, offsets and looks of its vertices.
struct Builder {
  explicit Builder(const FaceModel& m) : model(m) {}
  const FaceModel& model;
  double es0 = 1;
  std::vector<Row> rows;
  std::vector<Eigen::Vector3d> offsets;
  std::vector<std::array<float, 3>> colours;
  std::vector<Eigen::Vector2d> uvs;
  std::vector<Triangle> tris;
  std::vector<HeadPart> parts;

  Eigen::Vector3d neutral(int v) const { return offsets[v] + at_rest(rows[v], model.vertices); }
  Eigen::Vector3d point(std::string_view fdp) const {
    auto p = model.fdp_position(fdp);
    if (!p) throw Error("the head needs FDP point " + std::string(fdp));
    return *p;
  }
  int control_vertex(std::string_view fdp) const {
    auto it = model.fdp.find(fdp);
    return it == model.fdp.end() || it->second.empty() ? -1 : it->second[0];
  }
  int add(const Row& r, const Eigen::Vector3d& offset, std::array<float, 3> colour,
          Eigen::Vector2d uv) {
    rows.push_back(r);
    offsets.push_back(offset);
    colours.push_back(colour);
    uvs.push_back(uv);
    return static_cast<int>(rows.size()) - 1;
  }
  // A vertex where `v` is (and moving as it does), with a look of its own.
  int twin(int v, std::array<float, 3> colour, Eigen::Vector2d uv) {
    return add(Row(rows[v]), offsets[v], colour, uv);
  }
  // A vertex fixed to the skull.
  int rigid(const Eigen::Vector3d& p, std::array<float, 3> colour, Eigen::Vector2d uv) {
    return follow(p, {}, colour, uv);
  }
  // A vertex at p (neutral) that moves with `r`'s displacement.
  int follow(const Eigen::Vector3d& p, const Row& r, std::array<float, 3> colour,
             Eigen::Vector2d uv) {
    const int v = add(r, Eigen::Vector3d::Zero(), colour, uv);
    offsets[v] = p - neutral(v);
    return v;
  }
  void triangle(int a, int b, int c, HeadPart part) {
    tris.push_back({a, b, c});
    parts.push_back(part);
  }
  // A grid of (rows + 1) × (cols + 1) vertices made by `at(i, j)`, as quads; `wrap`
  // joins the last column to the first.
  void grid(int nr, int nc, bool wrap, HeadPart part, const std::function<int(int, int)>& at) {
    std::vector<std::vector<int>> id(nr + 1, std::vector<int>(nc + 1));
    for (int i = 0; i <= nr; ++i)
      for (int j = 0; j <= nc; ++j) id[i][j] = (wrap && j == nc) ? id[i][0] : at(i, j);
    for (int i = 0; i < nr; ++i)
      for (int j = 0; j < nc; ++j) {
        triangle(id[i][j], id[i][j + 1], id[i + 1][j + 1], part);
        triangle(id[i][j], id[i + 1][j + 1], id[i + 1][j], part);
      }
  }
  // An ellipsoid (or the part of it with polar angle in [t0, t1] from `axis` = +z)
  // about `centre` with `radius`, each vertex following `row_at(point)`. Its triangles
  // run counter-clockwise seen from outside, as the face's do (the mouth cavity, seen
  // from inside, is made the other way: `inside`).
  void ellipsoid(const Eigen::Vector3d& centre, const Eigen::Vector3d& radius, double t0, double t1,
                 int stacks, int slices, HeadPart part, std::array<float, 3> colour,
                 const std::function<Row(const Eigen::Vector3d&)>& row_at,
                 const std::function<Eigen::Vector2d(const Eigen::Vector3d&)>& uv_at,
                 bool inside = false) {
    grid(stacks, slices, true, part, [&](int i, int j) {
      const double th = t0 + (t1 - t0) * i / stacks, ph = (inside ? 2 : -2) * M_PI * j / slices;
      const Eigen::Vector3d u(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph),
                              std::cos(th));
      const Eigen::Vector3d p = centre + radius.cwiseProduct(u);
      return follow(p, row_at(p), colour, uv_at(u));
    });
  }
};

const std::array<float, 3> kSkin{0.86f, 0.67f, 0.55f}, kHair{0.23f, 0.15f, 0.10f},
    kTeeth{0.95f, 0.93f, 0.86f}, kTongue{0.78f, 0.36f, 0.38f}, kMouth{0.42f, 0.10f, 0.12f},
    kWhite{1, 1, 1};
const Eigen::Vector2d kWhiteUv(kAtlasFaceWidth + kAtlasStrip / 2, kAtlasStrip * 1.5);

struct Frame {
  Eigen::Vector3d pupils, skull_centre, skull_radius;  // pupils: their midpoint
  double skull_back = 0;                               // the depth radius behind the centre
  double s = 1;                                        // ES0
  // The skull's radii towards the side of `d` (from the centre).
  Eigen::Vector3d radii(const Eigen::Vector3d& d) const {
    return {skull_radius.x(), skull_radius.y(), d.z() > 0 ? skull_radius.z() : skull_back};
  }
};

// The refined face: the control mesh subdivided, the eye openings as their own patches.
void add_face(Builder& b, int subdivisions);
// Around it (head_parts.cpp).
std::vector<std::vector<int>> face_loops(const Builder& b);
Eigen::Vector3d loop_centre(const Builder& b, const std::vector<int>& loop);
double loop_extent(const Builder& b, const std::vector<int>& loop);
void add_skull(Builder& b, const Frame& f, const std::vector<int>& outline);
void add_ears_and_neck(Builder& b, const Frame& f);
std::vector<HeadMesh::Eye> add_eyes(Builder& b, const Frame& f,
                                    const std::vector<std::vector<int>>& loops, double gaze_radius,
                                    double iris_radius, double& fraction);
void add_mouth(Builder& b, const Frame& f);

}  // namespace fapkit::head_build
