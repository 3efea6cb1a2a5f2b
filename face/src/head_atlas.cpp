// The head's skin atlas (see head.h): painted from the model's FDP points in its own UV
// space, so that brows and lips sit where the mesh puts them and move with it.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>

#include "fapkit/face/head.h"

namespace fapkit {
namespace {

struct Rgb {
  double r, g, b;
};
Rgb lerp(Rgb a, Rgb b, double t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}
double smooth(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b, double& along) {
  const Eigen::Vector2d ab = b - a;
  along = std::clamp((p - a).dot(ab) / std::max(1e-12, ab.squaredNorm()), 0.0, 1.0);
  return (p - a - along * ab).norm();
}
// Smooth value noise in [-1, 1], a few octaves of sines (no tables to ship).
double noise(double x, double y) {
  return 0.6 * std::sin(3.1 * x + 1.7 * std::sin(2.3 * y)) * std::cos(2.7 * y + 0.9 * x) +
         0.4 * std::sin(7.3 * x - 5.1 * y + 1.3 + std::sin(4.1 * y)) * std::sin(6.1 * y + 2.2 * x);
}

const Rgb kSkinBase{0.86, 0.67, 0.55}, kBlush{0.85, 0.52, 0.48}, kLipColour{0.70, 0.36, 0.37},
    kBrow{0.22, 0.14, 0.10}, kSclera{0.95, 0.93, 0.90}, kIris{0.30, 0.20, 0.12},
    kPupil{0.03, 0.03, 0.03};

// The model's frontal (x, y) from a UV (v up): the inverse of an affine fit over the
// vertices (the built-in face's and Candide-3's UVs are frontal projections).
struct UvToXy {
  Eigen::Matrix2d to_xy = Eigen::Matrix2d::Identity();
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();
  explicit UvToXy(const FaceModel& m) {
    if (m.uvs.empty()) return;
    Eigen::MatrixXd a(m.vertex_count(), 3), uv(m.vertex_count(), 2);
    for (int v = 0; v < m.vertex_count(); ++v) {
      a.row(v) << m.vertices(v, 0), m.vertices(v, 1), 1;
      uv.row(v) = m.uvs[v].transpose();
    }
    const Eigen::MatrixXd to_uv = a.colPivHouseholderQr().solve(uv);  // 3 × 2
    const Eigen::Matrix2d lin = to_uv.topRows<2>().transpose();
    if (std::abs(lin.determinant()) < 1e-12) return;
    to_xy = lin.inverse();
    shift = to_uv.row(2).transpose();
  }
  Eigen::Vector2d operator()(const Eigen::Vector2d& uv) const { return to_xy * (uv - shift); }
};

// Distance (x, y) from the model's lips: 0 inside, and far (1e9) beyond a margin. The lips
// are the model's lip triangles, or, for a model without regions (Candide-3), the polygon
// of its outer-lip FDP points (8.1–8.10) fanned from their centre.
struct Lips {
  std::vector<std::array<Eigen::Vector2d, 3>> tris;
  Eigen::Vector2d lo{1e300, 1e300}, hi{-1e300, -1e300};
  double margin = 0;
  Lips(const FaceModel& m, double s) : margin(0.05 * s) {
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
      if (!m.regions.empty() && m.regions[t] == Region::Lip) {
        std::array<Eigen::Vector2d, 3> tri;
        for (int k = 0; k < 3; ++k)
          tri[k] = m.vertices.row(m.triangles[t][k]).head<2>().transpose();
        add(tri);
      }
    if (tris.empty()) from_fdp_points(m);
  }
  void add(const std::array<Eigen::Vector2d, 3>& tri) {
    for (const Eigen::Vector2d& p : tri) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    tris.push_back(tri);
  }
  void from_fdp_points(const FaceModel& m) {
    std::vector<Eigen::Vector2d> ring;
    for (const char* name : {"8.1", "8.2", "8.3", "8.4", "8.5", "8.6", "8.7", "8.8", "8.9", "8.10"})
      if (const auto p = m.fdp_position(name)) ring.push_back(p->head<2>());
    if (ring.size() < 4) return;
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& p : ring) c += p;
    c /= static_cast<double>(ring.size());
    std::sort(ring.begin(), ring.end(), [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return std::atan2(a.y() - c.y(), a.x() - c.x()) < std::atan2(b.y() - c.y(), b.x() - c.x());
    });
    for (std::size_t k = 0; k < ring.size(); ++k) add({c, ring[k], ring[(k + 1) % ring.size()]});
  }
  double distance(const Eigen::Vector2d& p) const {
    double best = 1e9;
    if (tris.empty() || (p - lo).minCoeff() < -margin || (hi - p).minCoeff() < -margin) return best;
    for (const auto& tri : tris) {
      double lo_cross = 1e300, hi_cross = -1e300, d = 1e9, along;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector2d e = tri[(k + 1) % 3] - tri[k], q = p - tri[k];
        const double cross = e.x() * q.y() - e.y() * q.x();
        lo_cross = std::min(lo_cross, cross);
        hi_cross = std::max(hi_cross, cross);
        d = std::min(d, segment_distance(p, tri[k], tri[(k + 1) % 3], along));
      }
      if (lo_cross >= 0 || hi_cross <= 0) return 0.0;  // inside, either winding
      best = std::min(best, d);
    }
    return best;
  }
};

// How much brow covers (x, y): brows run through their inner, middle and outer FDP points,
// tapering from 0.11 to 0.04 eye distances (half widths; drawn solid to about 0.7 of them:
// some 10 mm at the head on a 63 mm eye distance, 3.5 mm at the tail, as a brow is), cut
// square at the head by the box 0.06 around the three points, with hair strokes across.
// Thinner, 0.045 to 0.022, a lowered brow did not read: face-api took Xface's anger.fap,
// brows down 70 ENS and drawn together, for fear (0.75) on the head's wide-open eyes.
double brow_cover(const Eigen::Vector2d& p, const Eigen::Vector2d (&br)[3], double s) {
  const Eigen::Vector2d lo = br[0].cwiseMin(br[1]).cwiseMin(br[2]),
                        hi = br[0].cwiseMax(br[1]).cwiseMax(br[2]);
  if ((p - lo).minCoeff() < -0.06 * s || (hi - p).minCoeff() < -0.06 * s) return 0;
  double best = 1e9, where = 0;
  for (int k = 0; k < 2; ++k) {
    double along;
    const double d = segment_distance(p, br[k], br[k + 1], along);
    if (d < best) best = d, where = (k + along) / 2;
  }
  const double half = (0.11 - 0.07 * where) * s;
  const double strokes = 0.85 + 0.15 * noise(60 * p.x() / s, 9 * p.y() / s);
  return 0.85 * strokes * (1 - smooth(0.35 * half, 1.1 * half, best));
}

void put(std::vector<std::uint8_t>& rgb, int size, int x, int y, Rgb c) {
  std::uint8_t* px = &rgb[(static_cast<std::size_t>(y) * size + x) * 3];
  px[0] = static_cast<std::uint8_t>(std::clamp(c.r, 0.0, 1.0) * 255 + 0.5);
  px[1] = static_cast<std::uint8_t>(std::clamp(c.g, 0.0, 1.0) * 255 + 0.5);
  px[2] = static_cast<std::uint8_t>(std::clamp(c.b, 0.0, 1.0) * 255 + 0.5);
}

// The face area: skin with a little colour variation, cheeks, lips, brows.
void paint_face(const FaceModel& m, std::vector<std::uint8_t>& rgb, int size) {
  const double s = m.fapu().es0;
  const UvToXy xy(m);
  const Lips lips(m, s);
  auto at = [&](const char* p) -> Eigen::Vector2d {
    auto q = m.fdp_position(p);
    return q ? Eigen::Vector2d(q->head<2>()) : Eigen::Vector2d(1e9, 1e9);
  };
  const Eigen::Vector2d brows[2][3] = {{at("4.1"), at("4.3"), at("4.5")},
                                       {at("4.2"), at("4.4"), at("4.6")}};
  const Eigen::Vector2d cheeks[2] = {at("5.1"), at("5.2")};
  const int face_w = static_cast<int>(kAtlasFaceWidth * size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < face_w; ++x) {
      const Eigen::Vector2d p =
          xy({((x + 0.5) / size - kAtlasPad) / (kAtlasFaceWidth - 2 * kAtlasPad),
              1 - ((y + 0.5) / size - kAtlasPad) / (1 - 2 * kAtlasPad)});
      const double n = noise(4 * p.x() / s, 4 * p.y() / s);
      Rgb c{kSkinBase.r * (1 + 0.02 * n), kSkinBase.g * (1 + 0.03 * n),
            kSkinBase.b * (1 + 0.035 * n)};
      for (const auto& ch : cheeks)
        c = lerp(c, kBlush, 0.35 * std::exp(-(p - ch).squaredNorm() / std::pow(0.22 * s, 2)));
      c = lerp(c, kLipColour, 1 - smooth(0.0, 0.02 * s, lips.distance(p)));
      for (const auto& br : brows) c = lerp(c, kBrow, brow_cover(p, br, s));
      put(rgb, size, x, y, c);
    }
}

// The iris square at the strip's top: sclera, a brown iris with a dark limbus, the pupil.
void paint_iris(double iris, std::vector<std::uint8_t>& rgb, int size) {
  const int face_w = static_cast<int>(kAtlasFaceWidth * size), side = size - face_w;
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const double dx = (x + 0.5) / side * 2 - 1, dy = (y + 0.5) / side * 2 - 1;
      const double r = std::hypot(dx, dy) / 0.95;
      Rgb c = kSclera;
      if (iris > 0 && r < iris) {
        const double streak = 0.85 + 0.15 * std::sin(40 * std::atan2(dy, dx));
        c = lerp(kIris, {0.12, 0.08, 0.05}, smooth(0.75 * iris, iris, r));
        c = {c.r * streak, c.g * streak, c.b * streak};
        c = lerp(kPupil, c, smooth(0.38 * iris, 0.45 * iris, r));
      } else if (iris > 0) {
        c = lerp(c, {0.92, 0.80, 0.78}, 0.4 * smooth(0.6, 1.0, r));
      }
      put(rgb, size, face_w + x, y, c);
    }
}

}  // namespace

std::vector<std::uint8_t> head_skin_atlas(const FaceModel& m, const HeadMesh& head, int size) {
  size = std::clamp(size, 64, 4096);
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(size) * size * 3, 255);
  paint_face(m, rgb, size);
  paint_iris(head.iris_fraction, rgb, size);
  return rgb;
}

}  // namespace fapkit
