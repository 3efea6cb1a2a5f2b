#include "fapkit/face/head.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "fapkit/base/error.h"

namespace fapkit {
namespace {

// A head vertex under construction: Σ weight × control vertex + offset (head frame).
using Row = std::map<int, double>;

Row scaled(const Row& r, double k) {
  Row out;
  for (const auto& [v, w] : r) out[v] = w * k;
  return out;
}
void add_to(Row& into, const Row& r, double k) {
  for (const auto& [v, w] : r) into[v] += w * k;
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

// One refinement step of the butterfly scheme (Dyn, Levin & Gregory 1990) on `tris`,
// whose vertices are `rows`: new vertices are appended to rows, old ones keep their index.
void butterfly(std::vector<Row>& rows, std::vector<Triangle>& tris, std::vector<HeadPart>& parts) {
  using Edge = std::pair<int, int>;
  auto key = [](int a, int b) { return a < b ? Edge{a, b} : Edge{b, a}; };
  std::map<Edge, std::vector<std::pair<int, int>>> faces;  // edge → (triangle, opposite)
  for (int t = 0; t < static_cast<int>(tris.size()); ++t)
    for (int k = 0; k < 3; ++k)
      faces[key(tris[t][k], tris[t][(k + 1) % 3])].push_back({t, tris[t][(k + 2) % 3]});
  std::map<int, std::vector<int>> boundary_next;  // boundary neighbours of a vertex
  for (const auto& [e, fs] : faces)
    if (fs.size() == 1) {
      boundary_next[e.first].push_back(e.second);
      boundary_next[e.second].push_back(e.first);
    }
  // The vertex across edge (a, b) from triangle t, or -1.
  auto across = [&](int a, int b, int t) {
    auto it = faces.find(key(a, b));
    if (it == faces.end() || it->second.size() != 2) return -1;
    for (const auto& [ft, opp] : it->second)
      if (ft != t) return opp;
    return -1;
  };
  auto other_boundary = [&](int v, int not_this) {
    auto it = boundary_next.find(v);
    if (it == boundary_next.end() || it->second.size() != 2) return -1;
    return it->second[0] == not_this ? it->second[1] : it->second[0];
  };
  std::map<Edge, int> midpoint;
  for (const auto& [e, fs] : faces) {
    const auto [a, b] = e;
    Row r;
    if (fs.size() == 2) {
      const int c = fs[0].second, d = fs[1].second;
      const int wing[4] = {across(a, c, fs[0].first), across(b, c, fs[0].first),
                           across(a, d, fs[1].first), across(b, d, fs[1].first)};
      const bool full = std::all_of(wing, wing + 4, [](int w) { return w >= 0; });
      // The 8-point stencil; near a boundary, a milder 4-point one.
      add_to(r, rows[a], full ? 0.5 : 7.0 / 16);
      add_to(r, rows[b], full ? 0.5 : 7.0 / 16);
      add_to(r, rows[c], full ? 0.125 : 1.0 / 16);
      add_to(r, rows[d], full ? 0.125 : 1.0 / 16);
      if (full)
        for (int w : wing) add_to(r, rows[w], -1.0 / 16);
    } else if (fs.size() == 1 && other_boundary(a, b) >= 0 && other_boundary(b, a) >= 0) {
      // A boundary edge: the four-point curve rule along the boundary.
      add_to(r, rows[a], 9.0 / 16);
      add_to(r, rows[b], 9.0 / 16);
      add_to(r, rows[other_boundary(a, b)], -1.0 / 16);
      add_to(r, rows[other_boundary(b, a)], -1.0 / 16);
    } else {
      add_to(r, rows[a], 0.5);
      add_to(r, rows[b], 0.5);
    }
    midpoint[e] = static_cast<int>(rows.size());
    rows.push_back(std::move(r));
  }
  std::vector<Triangle> out;
  std::vector<HeadPart> out_parts;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const auto [a, b, c] = tris[t];
    const int ab = midpoint[key(a, b)], bc = midpoint[key(b, c)], ca = midpoint[key(c, a)];
    for (const Triangle& n :
         {Triangle{a, ab, ca}, Triangle{b, bc, ab}, Triangle{c, ca, bc}, Triangle{ab, bc, ca}}) {
      out.push_back(n);
      out_parts.push_back(parts[t]);
    }
  }
  tris = std::move(out);
  parts = std::move(out_parts);
}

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

  Eigen::Vector3d neutral(int v) const {
    Eigen::Vector3d p = offsets[v];
    for (const auto& [c, w] : rows[v]) p += w * model.vertices.row(c).transpose();
    return p;
  }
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

// Turns triangles so that every edge two of them share runs opposite ways (a walk over
// the mesh from each triangle's neighbours), then the whole so that most face the front:
// Candide-3's own winding is mixed.
void orient(std::vector<Triangle>& tris, const Vertices& v) {
  std::map<std::pair<int, int>, std::vector<int>> by_edge;
  for (int t = 0; t < static_cast<int>(tris.size()); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = tris[t][k], b = tris[t][(k + 1) % 3];
      by_edge[{std::min(a, b), std::max(a, b)}].push_back(t);
    }
  auto runs = [&](const Triangle& t, int a, int b) {
    for (int k = 0; k < 3; ++k)
      if (t[k] == a && t[(k + 1) % 3] == b) return true;
    return false;
  };
  std::vector<bool> done(tris.size(), false);
  for (std::size_t seed = 0; seed < tris.size(); ++seed) {
    if (done[seed]) continue;
    std::vector<int> stack{static_cast<int>(seed)}, component;
    done[seed] = true;
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      component.push_back(t);
      for (int k = 0; k < 3; ++k) {
        const int a = tris[t][k], b = tris[t][(k + 1) % 3];
        for (int u : by_edge[{std::min(a, b), std::max(a, b)}]) {
          if (done[u]) continue;
          if (runs(tris[u], a, b)) std::swap(tris[u][1], tris[u][2]);
          done[u] = true;
          stack.push_back(u);
        }
      }
    }
    double facing = 0;
    for (int t : component) {
      const Eigen::Vector3d a = v.row(tris[t][0]), b = v.row(tris[t][1]), c = v.row(tris[t][2]);
      facing += (b - a).cross(c - a).z();
    }
    if (facing < 0)
      for (int t : component) std::swap(tris[t][1], tris[t][2]);
  }
}

// Whether (x, y) is inside the polygon of `loop`'s vertices.
bool inside_loop(const Vertices& v, const std::vector<int>& loop, double x, double y) {
  bool in = false;
  for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
    const double xi = v(loop[i], 0), yi = v(loop[i], 1), xj = v(loop[j], 0), yj = v(loop[j], 1);
    if ((yi > y) != (yj > y) && x < xi + (y - yi) * (xj - xi) / (yj - yi)) in = !in;
  }
  return in;
}

// The face: the control mesh refined, eye openings as their own patches (a model without
// regions, as Candide-3, has its eye triangles found inside its eye loops).
void add_face(Builder& b, int subdivisions) {
  const FaceModel& m = b.model;
  auto region = [&](std::size_t t) {
    if (!m.regions.empty()) return m.regions[t];
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int v : m.triangles[t]) c += m.vertices.row(v).transpose() / 3;
    for (const auto& loop : m.eye_loops)
      if (loop.size() >= 3 && inside_loop(m.vertices, loop, c.x(), c.y())) return Region::Eye;
    return Region::Skin;
  };
  for (bool eyes : {false, true}) {
    std::vector<Triangle> tris;
    std::vector<HeadPart> parts;
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const Region r = region(t);
      if ((r == Region::Eye) != eyes) continue;
      tris.push_back(m.triangles[t]);
      parts.push_back(eyes               ? HeadPart::EyeOpening
                      : r == Region::Lip ? HeadPart::Lip
                                         : HeadPart::Skin);
    }
    orient(tris, m.vertices);
    // Local numbering: the patch's control vertices first, in control order.
    std::map<int, int> local;
    std::vector<Row> rows;
    for (const Triangle& t : tris)
      for (int v : t) local.emplace(v, 0);
    for (auto& [v, i] : local) {
      i = static_cast<int>(rows.size());
      rows.push_back({{v, 1.0}});
    }
    for (Triangle& t : tris)
      for (int& v : t) v = local[v];
    for (int s = 0; s < subdivisions; ++s) butterfly(rows, tris, parts);
    const int base = static_cast<int>(b.rows.size());
    for (const Row& r : rows) b.add(r, Eigen::Vector3d::Zero(), kSkin, {0, 0});
    for (std::size_t t = 0; t < tris.size(); ++t)
      b.triangle(tris[t][0] + base, tris[t][1] + base, tris[t][2] + base, parts[t]);
  }
}

}  // namespace

Vertices HeadMesh::shape(const Vertices& control) const {
  // The head's pose: the rigid motion that best takes the neutral anchors to these.
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  if (anchors.size() >= 3) {
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), q0 = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < anchors.size(); ++i) {
      p0 += anchor_neutral.row(static_cast<Eigen::Index>(i)).transpose();
      q0 += control.row(anchors[i]).transpose();
    }
    p0 /= static_cast<double>(anchors.size());
    q0 /= static_cast<double>(anchors.size());
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < anchors.size(); ++i)
      h += (anchor_neutral.row(static_cast<Eigen::Index>(i)).transpose() - p0) *
           (control.row(anchors[i]).transpose() - q0).transpose();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
    d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
    r = svd.matrixV() * d * svd.matrixU().transpose();
    t = q0 - r * p0;
  }
  // Into the head's frame, the linear map, the eyeballs, and back.
  Vertices local(control.rows(), 3);
  for (Eigen::Index i = 0; i < control.rows(); ++i)
    local.row(i) = (control.row(i) - t.transpose()) * r;
  Vertices out = from_control * local + offset;
  for (const Eye& e : eyes) {
    if (e.pupil.empty() || gaze_radius <= 0) continue;
    Eigen::Vector3d at = Eigen::Vector3d::Zero();
    for (int v : e.pupil) at += local.row(v).transpose();
    const Eigen::Vector3d shift = at / static_cast<double>(e.pupil.size()) - e.pupil_neutral;
    const Eigen::Matrix3d turn =
        (Eigen::AngleAxisd(shift.x() / gaze_radius, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(-shift.y() / gaze_radius, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    const Eigen::Vector3d centre = e.centre + Eigen::Vector3d(0, 0, shift.z());
    for (int v : e.vertices)
      out.row(v) = (turn * (neutral.row(v).transpose() - e.centre) + centre).transpose();
  }
  for (Eigen::Index i = 0; i < out.rows(); ++i)
    out.row(i) = out.row(i) * r.transpose() + t.transpose();
  return out;
}

}  // namespace fapkit

namespace fapkit {
namespace {

Eigen::Vector3d slerp(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t) {
  const double c = std::clamp(a.dot(b), -1.0, 1.0), om = std::acos(c);
  if (om < 1e-6) return a;
  return (std::sin((1 - t) * om) * a + std::sin(t * om) * b) / std::sin(om);
}

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

std::array<float, 3> mix(std::array<float, 3> a, std::array<float, 3> b, double t) {
  std::array<float, 3> c{};
  for (int k = 0; k < 3; ++k) c[k] = static_cast<float>(a[k] + (b[k] - a[k]) * t);
  return c;
}

// The boundary loops of the refined face (skin and lips), each in the order its
// triangles run along it.
std::vector<std::vector<int>> face_loops(const Builder& b) {
  std::map<std::pair<int, int>, int> count;
  for (std::size_t t = 0; t < b.tris.size(); ++t) {
    if (b.parts[t] == HeadPart::EyeOpening) continue;
    for (int k = 0; k < 3; ++k) {
      const int u = b.tris[t][k], v = b.tris[t][(k + 1) % 3];
      ++count[{std::min(u, v), std::max(u, v)}];
    }
  }
  std::map<int, int> next;
  for (std::size_t t = 0; t < b.tris.size(); ++t) {
    if (b.parts[t] == HeadPart::EyeOpening) continue;
    for (int k = 0; k < 3; ++k) {
      const int u = b.tris[t][k], v = b.tris[t][(k + 1) % 3];
      if (count[{std::min(u, v), std::max(u, v)}] == 1) next.emplace(u, v);
    }
  }
  std::vector<std::vector<int>> loops;
  std::set<int> used;
  for (const auto& [start, _] : next) {
    if (used.count(start)) continue;
    std::vector<int> loop;
    for (int v = start; !used.count(v) && next.count(v); v = next[v]) {
      used.insert(v);
      loop.push_back(v);
    }
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  return loops;
}

Eigen::Vector3d loop_centre(const Builder& b, const std::vector<int>& loop) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int v : loop) c += b.neutral(v);
  return c / static_cast<double>(loop.size());
}

double loop_extent(const Builder& b, const std::vector<int>& loop) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (int v : loop) {
    lo = lo.cwiseMin(b.neutral(v));
    hi = hi.cwiseMax(b.neutral(v));
  }
  return (hi - lo).head<2>().norm();
}

struct Frame {
  Eigen::Vector3d pupils, skull_centre, skull_radius;  // pupils: their midpoint
  double skull_back = 0;                               // the depth radius behind the centre
  double s = 1;                                        // ES0
  // The skull's radii towards the side of `d` (from the centre).
  Eigen::Vector3d radii(const Eigen::Vector3d& d) const {
    return {skull_radius.x(), skull_radius.y(), d.z() > 0 ? skull_radius.z() : skull_back};
  }
};

// Skull, ears and neck around the face's outline.
void add_skull(Builder& b, const Frame& f, const std::vector<int>& outline) {
  const Eigen::Vector3d back(0, 0, -1), c = f.skull_centre;
  const int n = static_cast<int>(outline.size());
  auto hair = [&](const Eigen::Vector3d& p, double t) {
    const double above = smoothstep(0.0, 0.25, (p.y() - f.pupils.y()) / f.s - 0.55);
    const double behind = smoothstep(-0.3, 0.1, (c.z() - p.z()) / f.s) *
                          smoothstep(-1.2, -0.9, (p.y() - f.pupils.y()) / f.s);
    return mix(kSkin, kHair, std::max(above, behind) * smoothstep(0.02, 0.12, t));
  };
  // The skull's path from an outline point back to the pole: along the ellipsoid.
  auto path = [&](const Eigen::Vector3d& q, double t) {
    const Eigen::Vector3d u = (q - c).cwiseQuotient(f.radii(q - c));
    const Eigen::Vector3d d = slerp(u.normalized(), back, t);
    return Eigen::Vector3d(c + f.radii(d).cwiseProduct(d));
  };
  // Leaving the face, the surface first goes on as the face does (outwards in the face's
  // own tangent plane), then bends into that path: a cubic Hermite from the outline point
  // to the path at kJoin, so the face runs into the skull without a crease.
  constexpr double kJoin = 0.3;
  std::vector<Eigen::Vector3d> outward(n, Eigen::Vector3d::Zero());
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p0 = b.neutral(outline[(i + n - 1) % n]),
                          p2 = b.neutral(outline[(i + 1) % n]);
    // The face's normal at the outline: its triangles' normals around the vertex.
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (std::size_t t = 0; t < b.tris.size(); ++t) {
      const auto& tr = b.tris[t];
      if (b.parts[t] == HeadPart::EyeOpening ||
          (tr[0] != outline[i] && tr[1] != outline[i] && tr[2] != outline[i]))
        continue;
      normal += (b.neutral(tr[1]) - b.neutral(tr[0])).cross(b.neutral(tr[2]) - b.neutral(tr[0]));
    }
    outward[i] = (p2 - p0).cross(normal).normalized();
  }
  std::vector<std::vector<int>> ring(kSkullRings);
  // Ring 0 is the outline again, as vertices of the skull's own look (its triangles would
  // otherwise blend the face's atlas texels into the skull's colour).
  for (int v : outline) ring[0].push_back(b.twin(v, kSkin, kWhiteUv));
  for (int j = 1; j < kSkullRings; ++j) {
    const double t = static_cast<double>(j) / kSkullRings;
    const double follow = std::pow(1 - std::min(1.0, t / kJoin), 2);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d q = b.neutral(outline[i]);
      Eigen::Vector3d p = path(q, t);
      if (t < kJoin) {
        const Eigen::Vector3d end = path(q, kJoin);
        const Eigen::Vector3d end_tangent =
            (path(q, kJoin + 1e-4) - path(q, kJoin - 1e-4)) / 2e-4 * kJoin;
        const double len = (end - q).norm(), h = t / kJoin;
        p = (2 * h * h * h - 3 * h * h + 1) * q +
            (h * h * h - 2 * h * h + h) * 0.5 * len * outward[i] +
            (-2 * h * h * h + 3 * h * h) * end + (h * h * h - h * h) * end_tangent;
      }
      ring[j].push_back(b.follow(p, scaled(b.rows[outline[i]], follow), hair(p, t), kWhiteUv));
    }
  }
  for (int j = 0; j + 1 < kSkullRings; ++j)
    for (int i = 0; i < n; ++i) {
      const int i1 = (i + 1) % n;
      b.triangle(ring[j][i1], ring[j][i], ring[j + 1][i], HeadPart::Scalp);
      b.triangle(ring[j][i1], ring[j + 1][i], ring[j + 1][i1], HeadPart::Scalp);
    }
  const Eigen::Vector3d pole_at = c + f.radii(back).cwiseProduct(back);
  const int pole = b.rigid(pole_at, hair(pole_at, 1), kWhiteUv);
  for (int i = 0; i < n; ++i)
    b.triangle(ring[kSkullRings - 1][(i + 1) % n], ring[kSkullRings - 1][i], pole, HeadPart::Scalp);
}

// Ears: flattened ellipsoids on the skull's sides, from the eyes' level to the nose's; the
// neck: an open elliptic cylinder from inside the skull down.
void add_ears_and_neck(Builder& b, const Frame& f) {
  const Eigen::Vector3d back(0, 0, -1), c = f.skull_centre;
  const double ye = f.pupils.y() - 0.30 * f.s, ze = c.z() - 0.55 * f.s;
  const Eigen::Vector3d rad = f.radii(-back);
  const double xs =
      rad.x() * std::sqrt(std::max(0.0, 1 - std::pow((ye - c.y()) / rad.y(), 2) -
                                            std::pow((ze - c.z()) / f.skull_back, 2)));
  for (int side : {1, -1}) {
    const Eigen::Vector3d centre(c.x() + side * (xs + 0.02 * f.s), ye, ze);
    b.ellipsoid(
        centre, Eigen::Vector3d(0.07, 0.42, 0.24) * f.s, 0, M_PI, 6, 10, HeadPart::Scalp,
        mix(kSkin, {0.85f, 0.55f, 0.50f}, 0.3), [](const Eigen::Vector3d&) { return Row{}; },
        [](const Eigen::Vector3d&) { return kWhiteUv; });
  }
  const double top = c.y() - 1.0 * f.s, zc = c.z() - 0.75 * f.s;
  b.grid(4, 24, true, HeadPart::Scalp, [&](int i, int j) {
    const double ph = 2 * M_PI * j / 24;
    const Eigen::Vector3d p(c.x() + kNeckRadius[0] * f.s * std::cos(ph),
                            top - kNeckLength * f.s * i / 4,
                            zc + kNeckRadius[1] * f.s * std::sin(ph));
    return b.rigid(p, kSkin, kWhiteUv);
  });
}

// Eyeballs behind the eye openings, and the lids' inner rim joining each opening to its
// eyeball. Returns the eyes for HeadMesh.
std::vector<HeadMesh::Eye> add_eyes(Builder& b, const Frame& f,
                                    const std::vector<std::vector<int>>& loops, double gaze_radius,
                                    double iris_radius, double& fraction) {
  std::vector<HeadMesh::Eye> eyes;
  for (const char* name : {"3.5", "3.6"}) {
    const auto it = b.model.fdp.find(name);
    if (it == b.model.fdp.end() || it->second.empty()) continue;
    const Eigen::Vector3d p = *b.model.fdp_position(name);
    const std::vector<int>* opening = nullptr;
    for (const auto& l : loops)
      if ((loop_centre(b, l) - p).head<2>().norm() < 0.25 * f.s) opening = &l;
    if (!opening) continue;
    double reach = 0;
    for (int v : *opening) reach = std::max(reach, (b.neutral(v) - p).head<2>().norm());
    HeadMesh::Eye e;
    e.radius = std::max(gaze_radius, 1.1 * reach);
    e.centre = p - Eigen::Vector3d(0, 0, e.radius);
    e.pupil = it->second;
    e.pupil_neutral = p;
    fraction = iris_radius / e.radius;
    const int first = static_cast<int>(b.rows.size());
    const double half = kAtlasStrip / 2 * 0.95;
    const Eigen::Vector2d iris_uv(kAtlasFaceWidth + kAtlasStrip / 2, kAtlasStrip / 2);
    // The front cap only (to 112°): the rest is never seen through the lids.
    b.ellipsoid(
        e.centre, Eigen::Vector3d::Constant(e.radius), 0, 0.62 * M_PI, 8, 20, HeadPart::Eyeball,
        kWhite, [](const Eigen::Vector3d&) { return Row{}; },
        [&](const Eigen::Vector3d& u) {
          return u.z() > 0 ? Eigen::Vector2d(iris_uv + half * Eigen::Vector2d(u.x(), -u.y()))
                           : kWhiteUv;
        });
    for (int v = first; v < static_cast<int>(b.rows.size()); ++v) e.vertices.push_back(v);
    // The lids' rim: each opening vertex, pushed onto the eyeball, moving with the lid.
    const int n = static_cast<int>(opening->size());
    std::vector<int> rim;
    for (int v : *opening) {
      const Eigen::Vector3d q = b.neutral(v);
      const Eigen::Vector3d on = e.centre + 0.98 * e.radius * (q - e.centre).normalized();
      rim.push_back(b.follow(on, b.rows[v], mix(kSkin, {0.80f, 0.50f, 0.48f}, 0.5), kWhiteUv));
    }
    const auto lid = mix(kSkin, {0.80f, 0.50f, 0.48f}, 0.2);
    std::vector<int> edge;
    for (int v : *opening) edge.push_back(b.twin(v, lid, kWhiteUv));
    for (int i = 0; i < n; ++i) {
      const int i1 = (i + 1) % n;
      b.triangle(edge[i1], edge[i], rim[i], HeadPart::Skin);
      b.triangle(edge[i1], rim[i], rim[i1], HeadPart::Skin);
    }
    eyes.push_back(std::move(e));
  }
  return eyes;
}

// A box from four front corners (top-left, top-right, bottom-right, bottom-left) pushed
// back by `depth`, every vertex following `r`.
void add_box(Builder& b, const std::array<Eigen::Vector3d, 4>& front, double depth, const Row& r,
             HeadPart part, std::array<float, 3> top, std::array<float, 3> bottom) {
  int id[8];
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d p = front[k % 4] - Eigen::Vector3d(0, 0, k < 4 ? 0 : depth);
    id[k] = b.follow(p, r, (k % 4) < 2 ? top : bottom, kWhiteUv);
  }
  const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                           {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};
  for (const auto& q : faces) {
    b.triangle(id[q[0]], id[q[1]], id[q[2]], part);
    b.triangle(id[q[0]], id[q[2]], id[q[3]], part);
  }
}

// Teeth, tongue and the cavity behind the lips; what sits below the mouth rides the jaw.
void add_mouth(Builder& b, const Frame& f) {
  const int chin = b.control_vertex("2.1");
  const auto u = b.model.fdp_position("2.2"), l = b.model.fdp_position("2.3"),
             lc = b.model.fdp_position("2.4"), rc = b.model.fdp_position("2.5");
  if (chin < 0 || !u || !l || !lc || !rc) return;
  const Row jaw{{chin, 1.0}};
  const Eigen::Vector3d mc = (*u + *l) / 2;
  const double w = std::abs(lc->x() - rc->x()) / 2, s = f.s, z_lip = std::max(u->z(), l->z());
  auto arch = [&](double a, double y, double back) {
    return Eigen::Vector3d(mc.x() + a * w, y, z_lip - (0.09 + back) * s - 0.30 * s * a * a);
  };
  const int per_row = 10;
  for (int row = 0; row < 2; ++row) {
    const double y0 = row == 0 ? mc.y() + 0.11 * s : mc.y() + 0.015 * s;
    const double y1 = row == 0 ? mc.y() - 0.035 * s : mc.y() - 0.12 * s;
    const double back = row == 0 ? 0.0 : 0.035;
    for (int k = 0; k < per_row; ++k) {
      const double a0 = -1 + 2.0 * k / per_row, a1 = -1 + 2.0 * (k + 1) / per_row;
      const double g = 0.025 * (a1 - a0), b0 = a0 + g, b1 = a1 - g;
      const std::array<Eigen::Vector3d, 4> front{arch(b0, y0, back), arch(b1, y0, back),
                                                 arch(b1, y1, back), arch(b0, y1, back)};
      const auto gum = mix(kTeeth, {0.80f, 0.72f, 0.60f}, 0.5);
      add_box(b, front, 0.06 * s, row == 0 ? Row{} : jaw, HeadPart::Teeth, row == 0 ? gum : kTeeth,
              row == 0 ? kTeeth : gum);
    }
  }
  b.ellipsoid(
      Eigen::Vector3d(mc.x(), mc.y() - 0.13 * s, z_lip - 0.32 * s),
      Eigen::Vector3d(0.75 * w, 0.06 * s, 0.28 * s), 0, M_PI, 6, 12, HeadPart::Tongue, kTongue,
      [&](const Eigen::Vector3d&) { return jaw; }, [](const Eigen::Vector3d&) { return kWhiteUv; });
  // The cavity: the back half of an ellipsoid, its floor following the jaw, darker deeper.
  const Eigen::Vector3d cc(mc.x(), mc.y() - 0.04 * s, z_lip - 0.22 * s),
      cr(1.0 * w, 0.30 * s, 0.34 * s);
  const int first = static_cast<int>(b.rows.size());
  b.ellipsoid(
      cc, cr, M_PI / 2, M_PI, 6, 16, HeadPart::Mouth, kMouth,
      [&](const Eigen::Vector3d& p) {
        return scaled(jaw, std::clamp((cc.y() - p.y()) / cr.y(), 0.0, 1.0));
      },
      [](const Eigen::Vector3d&) { return kWhiteUv; }, true);
  for (int v = first; v < static_cast<int>(b.rows.size()); ++v) {
    const double depth = (cc.z() - b.neutral(v).z()) / cr.z();
    b.colours[v] = mix(kMouth, {0.10f, 0.02f, 0.03f}, std::clamp(depth, 0.0, 1.0));
  }
}

}  // namespace

HeadMesh build_head(const FaceModel& model, const HeadOptions& o) {
  Builder b(model);
  const Fapu fapu = model.fapu();
  b.es0 = fapu.es0;
  add_face(b, std::clamp(o.subdivisions, 0, 4));
  HeadMesh h;
  h.face_vertices = static_cast<int>(b.rows.size());
  // The face's atlas UVs: the model's own, squeezed into the atlas' face area.
  const std::vector<Eigen::Vector2d> model_uvs = model.uvs;
  for (int v = 0; v < h.face_vertices; ++v) {
    b.colours[v] = kWhite;
    Eigen::Vector2d uv = Eigen::Vector2d::Zero();
    if (!model_uvs.empty())
      for (const auto& [c, w] : b.rows[v]) uv += w * model_uvs[c];
    b.uvs[v] = atlas_face_uv(uv);
  }
  Frame f;
  f.s = fapu.es0;
  f.pupils = (b.point("3.5") + b.point("3.6")) / 2;
  f.skull_centre =
      f.pupils + Eigen::Vector3d(0, kSkullCentreAboveEyes * f.s, -kSkullCentreBehindPupils * f.s);
  f.skull_radius = Eigen::Vector3d(kSkullRadius[0], kSkullRadius[1], kSkullRadius[2]) * f.s;
  f.skull_back = kSkullBackRadius * f.s;
  const auto loops = face_loops(b);
  if (o.closed_head && !loops.empty()) {
    const auto outline = std::max_element(loops.begin(), loops.end(), [&](auto& x, auto& y) {
      return loop_extent(b, x) < loop_extent(b, y);
    });
    // Only an outline around both eyes and the mouth is the face's edge.
    if (loop_extent(b, *outline) > 2.5 * f.s) {
      add_skull(b, f, *outline);
      add_ears_and_neck(b, f);
    }
  }
  h.gaze_radius = model.eyeball_radius > 0 ? model.eyeball_radius : 0.19 * f.s;
  h.eyes = add_eyes(b, f, loops, h.gaze_radius, 0.5 * fapu.irisd0 * 1.15, h.iris_fraction);
  add_mouth(b, f);

  const int n = static_cast<int>(b.rows.size());
  std::vector<Eigen::Triplet<double>> entries;
  h.offset.resize(n, 3);
  for (int v = 0; v < n; ++v) {
    for (const auto& [c, w] : b.rows[v])
      if (w != 0) entries.emplace_back(v, c, w);
    h.offset.row(v) = b.offsets[v].transpose();
  }
  h.from_control.resize(n, model.vertex_count());
  h.from_control.setFromTriplets(entries.begin(), entries.end());
  // Whether every edge two triangles share runs opposite ways in them (the built-in
  // head: yes; Candide-3's face: no) — then the player may cull back faces.
  std::set<std::pair<int, int>> directed;
  h.consistent = true;
  for (const Triangle& t : b.tris)
    for (int k = 0; k < 3; ++k)
      if (!directed.insert({t[k], t[(k + 1) % 3]}).second) h.consistent = false;
  h.triangles = std::move(b.tris);
  h.parts = std::move(b.parts);
  h.colours = std::move(b.colours);
  h.atlas_uvs = std::move(b.uvs);
  h.neutral = h.from_control * model.vertices + h.offset;
  h.anchors = model.anchors;
  h.anchor_neutral.resize(static_cast<Eigen::Index>(h.anchors.size()), 3);
  for (std::size_t i = 0; i < h.anchors.size(); ++i)
    h.anchor_neutral.row(static_cast<Eigen::Index>(i)) = model.vertices.row(h.anchors[i]);
  return h;
}

std::vector<Eigen::Vector2d> HeadMesh::carry_uvs(const std::vector<Eigen::Vector2d>& uv) const {
  std::vector<Eigen::Vector2d> out(neutral.rows(), Eigen::Vector2d::Zero());
  for (int v = 0; v < face_vertices; ++v)
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(from_control, v); it; ++it)
      out[v] += it.value() * uv[it.col()];
  return out;
}

}  // namespace fapkit
