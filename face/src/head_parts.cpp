// The head around the refined face: skull, ears, neck, eyeballs and lids, teeth, tongue
// and the mouth's cavity (head_builder.h).
#include "head_builder.h"

namespace fapkit::head_build {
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

}  // namespace

// The boundary loops of the refined face (skin and lips), each in the order its
// triangles run along it.
std::vector<std::vector<int>> face_loops(const Builder& b) {
  std::vector<Triangle> face;  // skin and lips: the eye openings left out
  for (std::size_t t = 0; t < b.tris.size(); ++t)
    if (b.parts[t] != HeadPart::EyeOpening) face.push_back(b.tris[t]);
  const EdgeTriangles uses = edge_triangles(face);
  std::map<int, int> next;
  for (const Triangle& t : face)
    for (int k = 0; k < 3; ++k) {
      const int u = t[k], v = t[(k + 1) % 3];
      if (uses.at(std::minmax(u, v)).size() == 1) next.emplace(u, v);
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
    // Behind the lids: where the skin round the opening is set back (Candide-3's outer
    // corners lie 0.11 behind its inner ones), a sphere through the pupil would show
    // through it beside the eye. Move it back until every control vertex over it is on or
    // before its surface.
    for (int v = 0; v < b.model.vertex_count(); ++v) {
      const Eigen::Vector3d q = b.model.vertices.row(v).transpose();
      const double d2 = (q - e.centre).head<2>().squaredNorm();
      if (d2 < e.radius * e.radius)
        e.centre.z() = std::min(e.centre.z(), q.z() - std::sqrt(e.radius * e.radius - d2));
    }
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
  // The cavity: the back half of an ellipsoid, its floor following the jaw, darker deeper;
  // 1.3 times the neutral mouth's width, so that open, stretched corners (Xface's anger.fap:
  // FAPs 6 and 7 at 68) show it and not the skin behind the lips, as at 1.0 they did.
  const Eigen::Vector3d cc(mc.x(), mc.y() - 0.04 * s, z_lip - 0.22 * s),
      cr(1.3 * w, 0.30 * s, 0.34 * s);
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

}  // namespace fapkit::head_build
