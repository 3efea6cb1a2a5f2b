#include "fapkit/face/head.h"

#include <algorithm>

#include "head_builder.h"

namespace fapkit {
namespace head_build {
namespace {

// The butterfly's midpoint r of edge (a, b), its pull away from the straight midpoint held
// to kMaxBulge of the edge's length. On a coarse, uneven mesh the stencil overshoots:
// under each of Candide-3's lower lids a short edge (0.018 long, lid centre to the point
// below it) has wings far down the cheek, and its midpoint rose 0.03 past the lid, a
// spike of skin over the iris. A smooth patch bulges by far less (a sphere's, for edges of
// half its radius, by 1/16 of the edge).
Row held_bulge(Row r, const Row& ra, const Row& rb, const Vertices& control) {
  constexpr double kMaxBulge = 0.25;
  Row mid;
  add_to(mid, ra, 0.5);
  add_to(mid, rb, 0.5);
  const double bulge = (at_rest(r, control) - at_rest(mid, control)).norm();
  const double limit = kMaxBulge * (at_rest(ra, control) - at_rest(rb, control)).norm();
  if (!(bulge > limit)) return r;
  Row held = scaled(mid, 1 - limit / bulge);
  add_to(held, r, limit / bulge);
  return held;
}

// One refinement step of the butterfly scheme (Dyn, Levin & Gregory 1990) on `tris`,
// whose vertices are `rows` (weights of the `control` vertices): new vertices are
// appended to rows, old ones keep their index.
void butterfly(std::vector<Row>& rows, std::vector<Triangle>& tris, std::vector<HeadPart>& parts,
               const Vertices& control) {
  const EdgeTriangles faces = edge_triangles(tris);
  // The vertex of triangle t opposite its edge (a, b).
  auto opposite = [&](int t, int a, int b) {
    for (int v : tris[static_cast<std::size_t>(t)])
      if (v != a && v != b) return v;
    return -1;
  };
  std::map<int, std::vector<int>> boundary_next;  // boundary neighbours of a vertex
  for (const auto& [e, fs] : faces)
    if (fs.size() == 1) {
      boundary_next[e.first].push_back(e.second);
      boundary_next[e.second].push_back(e.first);
    }
  // The vertex across edge (a, b) from triangle t, or -1.
  auto across = [&](int a, int b, int t) {
    auto it = faces.find(std::minmax(a, b));
    if (it == faces.end() || it->second.size() != 2) return -1;
    for (int ft : it->second)
      if (ft != t) return opposite(ft, a, b);
    return -1;
  };
  auto other_boundary = [&](int v, int not_this) {
    auto it = boundary_next.find(v);
    if (it == boundary_next.end() || it->second.size() != 2) return -1;
    return it->second[0] == not_this ? it->second[1] : it->second[0];
  };
  std::map<std::pair<int, int>, int> midpoint;
  for (const auto& [e, fs] : faces) {
    const auto [a, b] = e;
    Row r;
    if (fs.size() == 2) {
      const int c = opposite(fs[0], a, b), d = opposite(fs[1], a, b);
      const int wing[4] = {across(a, c, fs[0]), across(b, c, fs[0]), across(a, d, fs[1]),
                           across(b, d, fs[1])};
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
    rows.push_back(held_bulge(std::move(r), rows[a], rows[b], control));
  }
  std::vector<Triangle> out;
  std::vector<HeadPart> out_parts;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const auto [a, b, c] = tris[t];
    const int ab = midpoint.at(std::minmax(a, b)), bc = midpoint.at(std::minmax(b, c)),
              ca = midpoint.at(std::minmax(c, a));
    for (const Triangle& n :
         {Triangle{a, ab, ca}, Triangle{b, bc, ab}, Triangle{c, ca, bc}, Triangle{ab, bc, ca}}) {
      out.push_back(n);
      out_parts.push_back(parts[t]);
    }
  }
  tris = std::move(out);
  parts = std::move(out_parts);
}

// Turns triangles so that every edge two of them share runs opposite ways (a walk over
// the mesh from each triangle's neighbours), then the whole so that most face the front:
// Candide-3's own winding is mixed.
void orient(std::vector<Triangle>& tris, const Vertices& v) {
  // Turning a triangle keeps its edges: the map holds through the walk.
  const EdgeTriangles by_edge = edge_triangles(tris);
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
        for (int u : by_edge.at(std::minmax(a, b))) {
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

// The eye triangles of a model without regions (Candide-3): those a walk from a triangle
// whose centroid lies inside an eye loop reaches across edges that are not the loop's. The
// loop's edges wall the opening off, so triangles inside it that reach out past the lid
// line in the picture (Candide-3's iris corners sit behind the lids, above the opening)
// are the eye's too: by their centroids alone they were skin, a flap drawn over the iris.
// A loop that does not run along the mesh's edges walls nothing off: centroids alone.
std::vector<char> eye_triangles(const FaceModel& m) {
  std::vector<char> eye(m.triangles.size(), 0);
  const EdgeTriangles by_edge = edge_triangles(m.triangles);
  for (const auto& loop : m.eye_loops) {
    if (loop.size() < 3) continue;
    std::set<std::pair<int, int>> wall;
    for (std::size_t i = 0; i < loop.size(); ++i)
      wall.insert(std::minmax(loop[i], loop[(i + 1) % loop.size()]));
    // Only a loop along the mesh's edges walls anything off; another keeps to the centroids.
    const bool walled =
        std::all_of(wall.begin(), wall.end(), [&](const auto& e) { return by_edge.count(e) > 0; });
    std::vector<char> in(m.triangles.size(), 0);
    std::vector<int> todo;
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int v : m.triangles[t]) c += m.vertices.row(v).transpose() / 3;
      if (inside_loop(m.vertices, loop, c.x(), c.y()))
        in[t] = 1, todo.push_back(static_cast<int>(t));
    }
    const std::size_t seeds = todo.size();
    std::vector<char> walked = in;
    std::size_t reached = seeds;
    while (walled && !todo.empty()) {
      const Triangle& tri = m.triangles[static_cast<std::size_t>(todo.back())];
      todo.pop_back();
      for (int k = 0; k < 3; ++k) {
        const auto e = std::minmax(tri[k], tri[(k + 1) % 3]);
        if (wall.count(e)) continue;
        for (int u : by_edge.at(e))
          if (!walked[static_cast<std::size_t>(u)])
            walked[static_cast<std::size_t>(u)] = 1, todo.push_back(u), ++reached;
      }
    }
    // A walk that got out (a skin triangle folded over the opening in the picture seeds
    // it outside the wall) would reach the whole face: then the centroids alone.
    if (walled && reached <= 4 * seeds) in = walked;
    for (std::size_t t = 0; t < in.size(); ++t) eye[t] = eye[t] || in[t];
  }
  return eye;
}

// The face: the control mesh refined, eye openings as their own patches.
}  // namespace

void add_face(Builder& b, int subdivisions) {
  const FaceModel& m = b.model;
  const std::vector<char> eye = m.regions.empty() ? eye_triangles(m) : std::vector<char>{};
  auto region = [&](std::size_t t) {
    if (!m.regions.empty()) return m.regions[t];
    return eye[t] ? Region::Eye : Region::Skin;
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
    for (int s = 0; s < subdivisions; ++s) butterfly(rows, tris, parts, m.vertices);
    const int base = static_cast<int>(b.rows.size());
    for (const Row& r : rows) b.add(r, Eigen::Vector3d::Zero(), kSkin, {0, 0});
    for (std::size_t t = 0; t < tris.size(); ++t)
      b.triangle(tris[t][0] + base, tris[t][1] + base, tris[t][2] + base, parts[t]);
  }
}

}  // namespace head_build

using namespace head_build;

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

namespace {

// The distance of `corner` from the line through the two nose wings.
double from_wings_line(const Eigen::Vector3d& corner, const Eigen::Vector3d& wing_a,
                       const Eigen::Vector3d& wing_b) {
  const Eigen::Vector3d along = (wing_b - wing_a).normalized(), d = corner - wing_a;
  return (d - d.dot(along) * along).norm();
}

// The bands of HeadMesh::nasolabial on the neutral face, seen from the front: from the
// nose wing, 0.1 of the mouth's width out and 0.02 up, to 0.2 out of the lip corner and
// 0.12 below it, 0.05 wide (Gaussian), fading over the band's first and last 15 %.
std::vector<HeadMesh::Fold> nasolabial_folds(const FaceModel& model, const HeadMesh& h) {
  const auto vertex = [&](const char* fdp) {
    const auto it = model.fdp.find(fdp);
    return it == model.fdp.end() || it->second.empty() ? -1 : it->second[0];
  };
  const int wings[2] = {vertex("9.1"), vertex("9.2")}, corners[2] = {vertex("8.3"), vertex("8.4")};
  if (std::min({wings[0], wings[1], corners[0], corners[1]}) < 0) return {};
  const Vertices& x = model.vertices;
  const double mw = (x.row(corners[0]) - x.row(corners[1])).norm();
  if (!(mw > 0)) return {};
  std::vector<bool> skin(h.face_vertices, false);
  for (std::size_t t = 0; t < h.triangles.size(); ++t)
    if (h.parts[t] == HeadPart::Skin)
      for (int v : h.triangles[t])
        if (v < h.face_vertices) skin[v] = true;
  const double mid_x = 0.5 * (x(corners[0], 0) + x(corners[1], 0));
  std::vector<HeadMesh::Fold> folds;
  for (int side = 0; side < 2; ++side) {
    HeadMesh::Fold f;
    f.wing = wings[side], f.corner = corners[side];
    f.rest = from_wings_line(x.row(f.corner), x.row(wings[0]), x.row(wings[1]));
    const double out = x(f.corner, 0) > mid_x ? 1 : -1;
    const Eigen::Vector2d a(x(f.wing, 0) + out * 0.1 * mw, x(f.wing, 1) + 0.02 * mw);
    const Eigen::Vector2d b(x(f.corner, 0) + out * 0.2 * mw, x(f.corner, 1) - 0.12 * mw);
    const double width = 0.05 * mw;
    f.weight.assign(h.face_vertices, 0.f);
    for (int v = 0; v < h.face_vertices; ++v) {
      if (!skin[v]) continue;
      const Eigen::Vector2d p = h.neutral.row(v).head<2>().transpose();
      const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      const double d = (p - (a + t * (b - a))).norm() / width;
      f.weight[v] = static_cast<float>(std::min(1.0, std::min(t, 1 - t) / 0.15) * std::exp(-d * d));
    }
    folds.push_back(std::move(f));
  }
  return folds;
}

}  // namespace

std::vector<float> HeadMesh::nasolabial_depth(const Vertices& control) const {
  constexpr double kFrom = 0.06, kFull = 0.14;
  std::vector<float> out(face_vertices, 0.f);
  if (nasolabial.size() != 2) return out;
  const Eigen::Vector3d wing_a = control.row(nasolabial[0].wing),
                        wing_b = control.row(nasolabial[1].wing);
  for (const Fold& f : nasolabial) {
    if (!(f.rest > 0)) continue;
    const double shorter = 1 - from_wings_line(control.row(f.corner), wing_a, wing_b) / f.rest;
    const double x = std::clamp((shorter - kFrom) / (kFull - kFrom), 0.0, 1.0);
    const float depth = static_cast<float>(x * x * (3 - 2 * x));
    if (depth > 0)
      for (int v = 0; v < face_vertices; ++v) out[v] = std::min(1.f, out[v] + depth * f.weight[v]);
  }
  return out;
}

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
  h.nasolabial = nasolabial_folds(model, h);
  return h;
}

std::vector<Eigen::Vector2d> HeadMesh::carry_uvs(const std::vector<Eigen::Vector2d>& uv) const {
  std::vector<Eigen::Vector2d> out(neutral.rows(), Eigen::Vector2d::Zero());
  for (int v = 0; v < face_vertices; ++v)
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(from_control, v); it; ++it)
      out[v] += it.value() * uv[it.col()];
  return out;
}

std::vector<float> HeadMesh::compression(const Vertices& head_shape) const {
  const int n = face_vertices;
  std::vector<double> sum(n, 0.0);
  std::vector<int> count(n, 0);
  auto skin_edges = [&](auto&& visit) {
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      if (parts[t] != HeadPart::Skin) continue;
      for (int k = 0; k < 3; ++k) {
        const int u = triangles[t][k], v = triangles[t][(k + 1) % 3];
        if (u < n && v < n) visit(u, v);
      }
    }
  };
  skin_edges([&](int u, int v) {
    const double rest = (neutral.row(u) - neutral.row(v)).norm();
    if (!(rest > 0)) return;
    const double c = std::max(0.0, 1 - (head_shape.row(u) - head_shape.row(v)).norm() / rest);
    sum[u] += c, sum[v] += c;
    ++count[u], ++count[v];
  });
  std::vector<double> own(n, 0.0);
  for (int v = 0; v < n; ++v) own[v] = count[v] ? sum[v] / count[v] : 0;
  std::vector<double> ring(n, 0.0);
  skin_edges([&](int u, int v) { ring[u] += own[v], ring[v] += own[u]; });
  std::vector<float> out(n, 0.f);
  for (int v = 0; v < n; ++v)
    out[v] = static_cast<float>(count[v] ? 0.5 * own[v] + 0.5 * ring[v] / count[v] : 0);
  return out;
}

}  // namespace fapkit
