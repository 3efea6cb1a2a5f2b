// The model-based tracker: analysis by synthesis over head pose + FAP values.
//
// The fitted face's shape in a frame is its 3-D neutral deformed by the FAPs and posed,
//   P_v = c + t + (1 + ρ) Π R(roll, yaw, pitch) (X_v − c + Σ_k a_k D_kv),
// with X the fitted neutral (pixels, its depth from the model), c its centroid, D_k the
// displacement fields of the FAPs encode can see (the FAP → vertex map is linear: the
// morph targets), R a rotation about c and Π the scaled orthographic camera: a head that
// turns moves its nose, cheeks and eye corners each by its own depth. Each frame
// is aligned with the neutral appearance — frame 0 seen through the mesh, pixels sampled
// inside every non-eye triangle — by Gauss–Newton on
//   Σ_j w_j (I(W_j(θ)) − (1 + g) T_j − b)²,   W_j = Σ_i β_ji P_i,
// with a photometric gain g and bias b, Tukey weights w_j against occlusion and
// appearance change, coarse to fine over two pyramid levels, starting from the previous
// frame's parameters. Aligning with frame 0 rather than the previous frame is what keeps
// it from drifting. The normal equations are formed in vertex space (each sample touches
// three vertices) and projected on the parameters: H = Bᵀ H_P B.
#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "fapkit/analysis/encode.h"
#include "fapkit/vision/track.h"
#include "fapkit/face/animate.h"
#include "fapkit/base/error.h"
#include "fapkit/fap/human_range.h"
#include "track_internal.h"

namespace fapkit {
namespace {

constexpr int kLevels = 2;  // pyramid levels aligned, coarse to fine

// One template pixel: where it sits on the mesh and what it looked like.
struct Sample {
  int tri;  // index into the triangles (samples are stored triangle by triangle)
  int v[3];
  float b[3];  // barycentric weights
  float t;     // template intensity
};

// One pyramid level: the smoothed grey image and its gradients, interleaved (value, ∂x,
// ∂y per pixel) so that a bilinear read touches four neighbouring triples.
struct Level {
  cv::Mat image;       // CV_32FC1, the smoothed grey (the lips' search reads it)
  cv::Mat with_grad;   // CV_32FC3: value, ∂x, ∂y
  cv::Point2d origin;  // where the region starts, in this level's pixels
};

// Bilinear value and gradient at (x, y) of the level; false outside.
inline bool sample_at(const Level& lv, double x, double y, double& v, double& dx, double& dy) {
  const cv::Mat& m = lv.with_grad;
  if (!(x >= 0 && y >= 0 && x < m.cols - 1 && y < m.rows - 1)) return false;
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const float w00 = (1 - fx) * (1 - fy), w01 = fx * (1 - fy), w10 = (1 - fx) * fy, w11 = fx * fy;
  const float* r0 = m.ptr<float>(y0) + 3 * x0;
  const float* r1 = m.ptr<float>(y0 + 1) + 3 * x0;
  float out[3];
  for (int c = 0; c < 3; ++c)
    out[c] = w00 * r0[c] + w01 * r0[3 + c] + w10 * r1[c] + w11 * r1[3 + c];
  v = out[0];
  dx = out[1];
  dy = out[2];
  return true;
}

// The pyramid over `roi` (full-resolution pixels; its corner a multiple of 2^(levels−1)).
void make_levels(const cv::Mat& grey8, cv::Rect roi, Level (&levels)[kLevels]) {
  cv::Mat f;
  grey8(roi).convertTo(f, CV_32F);
  cv::GaussianBlur(f, levels[0].image, {0, 0}, 1.0);
  for (int l = 1; l < kLevels; ++l) cv::pyrDown(levels[l - 1].image, levels[l].image);
  for (int l = 0; l < kLevels; ++l) {
    Level& lv = levels[l];
    cv::Mat gx, gy;
    cv::Scharr(lv.image, gx, CV_32F, 1, 0, 1.0 / 32);
    cv::Scharr(lv.image, gy, CV_32F, 0, 1, 1.0 / 32);
    cv::merge(std::vector<cv::Mat>{lv.image, gx, gy}, lv.with_grad);
    lv.origin = {static_cast<double>(roi.x >> l), static_cast<double>(roi.y >> l)};
  }
}

// The bounding box of `shape` with a margin, its corner aligned for the pyramid, in the image.
cv::Rect region_of(const Points2& shape, cv::Size image, int margin) {
  const int align = 1 << (kLevels - 1);
  int x0 = static_cast<int>(std::floor(shape.col(0).minCoeff())) - margin;
  int y0 = static_cast<int>(std::floor(shape.col(1).minCoeff())) - margin;
  int x1 = static_cast<int>(std::ceil(shape.col(0).maxCoeff())) + margin;
  int y1 = static_cast<int>(std::ceil(shape.col(1).maxCoeff())) + margin;
  x0 = std::clamp(x0 - (((x0 % align) + align) % align), 0, image.width);
  y0 = std::clamp(y0 - (((y0 % align) + align) % align), 0, image.height);
  x1 = std::clamp(x1, x0, image.width);
  y1 = std::clamp(y1, y0, image.height);
  return {x0, y0, x1 - x0, y1 - y0};
}

// The median of |r| over the valid entries, to 1/16 grey level; infinity for fewer than 50.
double median_abs(const std::vector<double>& r, const std::vector<char>& valid) {
  constexpr int kPerLevel = 16, kBins = 64 * kPerLevel;  // up to 64 grey levels, then exact
  std::array<int, kBins + 1> bins{};
  int count = 0;
  for (std::size_t j = 0; j < r.size(); ++j)
    if (valid[j]) {
      ++bins[std::min(kBins, static_cast<int>(std::abs(r[j]) * kPerLevel))];
      ++count;
    }
  if (count < 50) return std::numeric_limits<double>::infinity();
  const int half = count / 2;
  int below = 0;
  for (int b = 0; b < kBins; ++b) {
    if (below + bins[b] > half)
      return (b + (half - below + 0.5) / bins[b]) / kPerLevel;  // within the bin, linearly
    below += bins[b];
  }
  std::vector<double> a;  // more than half beyond 64 grey levels: select exactly
  for (std::size_t j = 0; j < r.size(); ++j)
    if (valid[j]) a.push_back(std::abs(r[j]));
  std::nth_element(a.begin(), a.begin() + half, a.end());
  return a[static_cast<std::size_t>(half)];
}

}  // namespace

struct ModelTracker::Impl {
  TrackOptions o;
  int n = 0;        // vertices
  Points2 neutral;  // N × 2 pixels
  Eigen::Vector2d center;
  std::vector<int> faps;         // FAP of each deformation column
  std::vector<double> peak;      // its largest vertex displacement per FAP unit (pixels)
  Eigen::MatrixXd fields;        // 2N × K pixel displacement (x, y) per parameter unit
  Eigen::VectorXd depth;         // N: the neutral's depth (pixels, +z towards the camera)
  Eigen::MatrixXd depth_fields;  // N × K: its change per parameter unit
  double center_z = 0;           // the neutral's mean depth: the rotation's centre
  std::vector<Sample> samples[kLevels];
  std::vector<std::array<int, 2>> blocks;  // vertex pairs sharing a triangle (u ≤ v), and (u, u)
  Eigen::VectorXd theta;                   // tx, ty, ρ, roll, yaw, pitch, a_1..a_K, g, b
  Eigen::VectorXd previous;                // theta one frame earlier
  int K = 0;
  Eigen::MatrixXd HP;  // scratch: the vertex-space normal equations
  Eigen::VectorXd gP;

  static constexpr int kPose = 6;  // tx, ty, ρ, roll, yaw, pitch
  int dims() const { return kPose + K + 2; }

  // R = R_z(roll) R_y(yaw) R_x(pitch), and its three partial derivatives.
  static std::array<Eigen::Matrix3d, 4> rotation(double roll, double yaw, double pitch) {
    const double cr = std::cos(roll), sr = std::sin(roll), cy = std::cos(yaw), sy = std::sin(yaw),
                 cp = std::cos(pitch), sp = std::sin(pitch);
    Eigen::Matrix3d Rz, Ry, Rx, dRz, dRy, dRx;
    Rz << cr, -sr, 0, sr, cr, 0, 0, 0, 1;
    Ry << cy, 0, sy, 0, 1, 0, -sy, 0, cy;
    Rx << 1, 0, 0, 0, cp, -sp, 0, sp, cp;
    dRz << -sr, -cr, 0, cr, -sr, 0, 0, 0, 0;
    dRy << -sy, 0, cy, 0, 0, 0, -cy, 0, -sy;
    dRx << 0, 0, 0, 0, -sp, -cp, 0, cp, -sp;
    return {Rz * Ry * Rx, dRz * Ry * Rx, Rz * dRy * Rx, Rz * Ry * dRx};
  }

  // The deformed neutral about the centre, vertex v: X_v − c + Σ_k a_k D_kv.
  Eigen::Vector3d deformed(int v, const Eigen::VectorXd& xy, const Eigen::VectorXd& z) const {
    return {neutral(v, 0) - center.x() + xy(2 * v), neutral(v, 1) - center.y() + xy(2 * v + 1),
            depth(v) - center_z + z(v)};
  }

  Points2 shape(const Eigen::VectorXd& th) const {
    const Eigen::VectorXd xy = fields * th.segment(kPose, K),
                          z = depth_fields * th.segment(kPose, K);
    const Eigen::Matrix3d R = rotation(th(3), th(4), th(5))[0];
    const double scale = 1 + th(2);
    Points2 out(n, 2);
    for (int v = 0; v < n; ++v) {
      const Eigen::Vector3d p = R * deformed(v, xy, z);
      out(v, 0) = center.x() + th(0) + scale * p.x();
      out(v, 1) = center.y() + th(1) + scale * p.y();
    }
    return out;
  }

  // ∂P/∂θ: (2N + 2) × D, the last two rows the photometric parameters.
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& th) const {
    const int D = dims();
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(2 * n + 2, D);
    const Eigen::VectorXd xy = fields * th.segment(kPose, K),
                          z = depth_fields * th.segment(kPose, K);
    const auto R = rotation(th(3), th(4), th(5));
    const double scale = 1 + th(2);
    // Each FAP's field seen through the pose: rows 2v, 2v + 1 of s Π R D_k.
    const Eigen::Matrix<double, 2, 3> SR = scale * R[0].topRows<2>();
    for (int v = 0; v < n; ++v) {
      const Eigen::Vector3d u = deformed(v, xy, z);
      const Eigen::Vector3d p = R[0] * u;
      B(2 * v, 0) = 1;
      B(2 * v + 1, 1) = 1;
      B(2 * v, 2) = p.x();
      B(2 * v + 1, 2) = p.y();
      for (int a = 0; a < 3; ++a) {
        const Eigen::Vector3d d = scale * (R[1 + a] * u);
        B(2 * v, 3 + a) = d.x();
        B(2 * v + 1, 3 + a) = d.y();
      }
      for (int k = 0; k < K; ++k) {
        const Eigen::Vector2d f =
            SR * Eigen::Vector3d(fields(2 * v, k), fields(2 * v + 1, k), depth_fields(v, k));
        B(2 * v, kPose + k) = f.x();
        B(2 * v + 1, kPose + k) = f.y();
      }
    }
    B(2 * n, D - 2) = 1;
    B(2 * n + 1, D - 1) = 1;
    return B;
  }

  void build_samples(const Level (&levels)[kLevels], const FaceModel& model) {
    for (int l = 0; l < kLevels; ++l) {
      const double s = 1.0 / (1 << l);
      const int step = o.sample_step;
      for (std::size_t t = 0; t < model.triangles.size(); ++t) {
        if (!model.regions.empty() && model.regions[t] == Region::Eye) continue;
        const Triangle& tri = model.triangles[t];
        const Eigen::Vector2d a = s * neutral.row(tri[0]).transpose(),
                              b = s * neutral.row(tri[1]).transpose(),
                              c = s * neutral.row(tri[2]).transpose();
        const double det = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
        if (std::abs(det) < 0.5) continue;
        const int x0 = static_cast<int>(std::ceil(std::min({a.x(), b.x(), c.x()})));
        const int x1 = static_cast<int>(std::floor(std::max({a.x(), b.x(), c.x()})));
        const int y0 = static_cast<int>(std::ceil(std::min({a.y(), b.y(), c.y()})));
        const int y1 = static_cast<int>(std::floor(std::max({a.y(), b.y(), c.y()})));
        for (int y = y0 - y0 % step; y <= y1; y += step)
          for (int x = x0 - x0 % step; x <= x1; x += step) {
            const Eigen::Vector2d p(x, y);
            const double w1 = ((p - a).x() * (c - a).y() - (p - a).y() * (c - a).x()) / det;
            const double w2 = ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x()) / det;
            const double w0 = 1 - w1 - w2;
            if (w0 < 0 || w1 < 0 || w2 < 0) continue;
            double v = 0, dx = 0, dy = 0;
            const Level& lv = levels[l];
            if (!sample_at(lv, x - lv.origin.x, y - lv.origin.y, v, dx, dy)) continue;
            if (std::hypot(dx, dy) < o.min_gradient) continue;  // flat: says nothing about motion
            samples[l].push_back(
                {static_cast<int>(t),
                 {tri[0], tri[1], tri[2]},
                 {static_cast<float>(w0), static_cast<float>(w1), static_cast<float>(w2)},
                 static_cast<float>(v)});
          }
      }
    }
    std::vector<std::array<int, 2>> pairs;
    for (const Triangle& t : model.triangles)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (t[i] <= t[j]) pairs.push_back({t[i], t[j]});
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    blocks = pairs;
  }

  // The inner lips border the mouth's dark opening, not the template's skin, so the
  // template alone leaves them unseen: each facing pair of inner-lip points (2.2/2.3,
  // 2.6/2.8, 2.7/2.9) is searched for a dark run down its column, between the outer
  // lips; its edges become targets for the two points.
  struct LipTarget {
    int vertex;
    double y;
  };
  std::vector<std::array<int, 2>> lip_pairs;  // (upper, lower) inner-lip vertices
  std::vector<double> lip_reference;          // the lips' neutral intensity at each pair
  int outer_top = -1, outer_bottom = -1;      // 8.1, 8.2
  std::vector<LipTarget> lip_targets;
  std::vector<std::pair<int, Eigen::Vector2d>> anchors;  // this frame's landmark targets
  std::vector<std::pair<int, Eigen::Vector2d>> landmarks;  // … pulled robustly, every frame
  double landmark_noise_px = 1;

  // The mouth is a slit: its two lips meet along the inner-lip line, so pressing them
  // (FAPs 4, 5 past contact) slides one over the other, and where they overlap the camera
  // sees only the one in front. Samples of the lip behind would compare it with the one in
  // front and pull the lips apart again, so each iteration drops them.
  std::vector<Triangle> slit;  // triangles with an inner-lip vertex (2.2–2.9)
  std::vector<int> slit_of;    // per model triangle: its index in `slit`, or −1
  void find_slit(const FaceModel& model) {
    std::vector<char> inner(static_cast<std::size_t>(n), 0);
    for (const char* name : {"2.2", "2.3", "2.4", "2.5", "2.6", "2.7", "2.8", "2.9"}) {
      const auto it = model.fdp.find(name);
      if (it != model.fdp.end())
        for (const int v : it->second) inner[static_cast<std::size_t>(v)] = 1;
    }
    slit_of.assign(model.triangles.size(), -1);
    for (std::size_t t = 0; t < model.triangles.size(); ++t) {
      const Triangle& tri = model.triangles[t];
      if (!model.regions.empty() && model.regions[t] == Region::Eye) continue;
      if (inner[tri[0]] || inner[tri[1]] || inner[tri[2]]) {
        slit_of[t] = static_cast<int>(slit.size());
        slit.push_back(tri);
      }
    }
  }
  // Whether the shape `P` (depths `z`) puts sample `q` of a slit triangle behind another
  // slit triangle: inside it and further from the camera, as the camera saw it.
  bool folded_under(const Sample& q, const Points2& P, const Eigen::VectorXd& z) const {
    const int own = slit_of[static_cast<std::size_t>(q.tri)];
    double x = 0, y = 0, d = 0;
    for (int i = 0; i < 3; ++i)
      x += q.b[i] * P(q.v[i], 0), y += q.b[i] * P(q.v[i], 1), d += q.b[i] * z(q.v[i]);
    for (std::size_t u = 0; u < slit.size(); ++u) {
      if (static_cast<int>(u) == own) continue;
      const Triangle& t = slit[u];
      const double ax = P(t[0], 0), ay = P(t[0], 1);
      const double ux = P(t[1], 0) - ax, uy = P(t[1], 1) - ay;
      const double vx = P(t[2], 0) - ax, vy = P(t[2], 1) - ay;
      const double det = ux * vy - uy * vx;
      if (std::abs(det) < 1e-9) continue;
      const double w1 = ((x - ax) * vy - (y - ay) * vx) / det;
      const double w2 = (ux * (y - ay) - uy * (x - ax)) / det;
      constexpr double kInside = 1e-3;  // on a shared edge is not inside
      const double w0 = 1 - w1 - w2;
      if (w0 > kInside && w1 > kInside && w2 > kInside &&
          w0 * z(t[0]) + w1 * z(t[1]) + w2 * z(t[2]) > d + 1e-3)
        return true;
    }
    return false;
  }
  // Per level, the samples of slit triangles that the neutral leaves uncovered: those a
  // later shape can fold under another lip. (A fit whose lips already overlap keeps the
  // samples it saw there.)
  std::vector<char> slit_clear[kLevels];
  void find_slit_samples() {
    for (int l = 0; l < kLevels; ++l) {
      slit_clear[l].assign(samples[l].size(), 0);
      for (std::size_t j = 0; j < samples[l].size(); ++j) {
        const Sample& q = samples[l][j];
        slit_clear[l][j] =
            slit_of[static_cast<std::size_t>(q.tri)] >= 0 && !folded_under(q, neutral, depth);
      }
    }
  }
  // Marks invalid the samples the shape `P` folds behind the other lip.
  void hide_overlapped(int l, const Points2& P, std::vector<char>& valid) const {
    const Eigen::VectorXd z = depth + depth_fields * theta.segment(kPose, K);
    for (std::size_t j = 0; j < samples[l].size(); ++j)
      if (valid[j] && slit_clear[l][j] && folded_under(samples[l][j], P, z)) valid[j] = 0;
  }

  void find_lip_pairs(const FaceModel& model, const Level& neutral_level) {
    auto vertex = [&](const char* name) {
      const auto it = model.fdp.find(name);
      return it == model.fdp.end() || it->second.size() != 1 ? -1 : it->second[0];
    };
    outer_top = vertex("8.1");
    outer_bottom = vertex("8.2");
    if (outer_top < 0 || outer_bottom < 0) return;
    for (auto [u, l] : {std::pair{"2.2", "2.3"}, {"2.6", "2.8"}, {"2.7", "2.9"}}) {
      const int a = vertex(u), b = vertex(l);
      if (a < 0 || b < 0) continue;
      double v = 0, dx = 0, dy = 0;
      const double x = (neutral(a, 0) + neutral(b, 0)) / 2, y = (neutral(a, 1) + neutral(b, 1)) / 2;
      // The lip's own shade: just above and below the line the two points share.
      double lip = 0;
      int k = 0;
      for (double off : {-2.0, 2.0})
        if (sample_at(neutral_level, x - neutral_level.origin.x, y + off - neutral_level.origin.y,
                      v, dx, dy))
          lip += v, ++k;
      if (k == 0) continue;
      lip_pairs.push_back({a, b});
      lip_reference.push_back(lip / k);
    }
  }

  void measure_lips(const Level& lv, const Points2& P) {
    lip_targets.clear();
    if (lip_pairs.empty()) return;
    // Between the outer lips (8.1, 8.2: well seen, the lips' outer edges border the skin).
    const double top_y = P(outer_top, 1), bottom_y = P(outer_bottom, 1);
    for (std::size_t p = 0; p < lip_pairs.size(); ++p) {
      const auto [u, l] = lip_pairs[p];
      const int col = static_cast<int>(std::lround((P(u, 0) + P(l, 0)) / 2 - lv.origin.x));
      const int r0 =
          static_cast<int>(std::floor(std::min({top_y, P(u, 1), P(l, 1)}) - lv.origin.y));
      const int r1 =
          static_cast<int>(std::ceil(std::max({bottom_y, P(u, 1), P(l, 1)}) - lv.origin.y));
      if (col < 0 || col >= lv.image.cols || r0 < 1 || r1 >= lv.image.rows - 1) continue;
      const double thr = o.lip_dark * lip_reference[p];
      auto at = [&](int r) { return static_cast<double>(lv.image.at<float>(r, col)); };
      int best_start = -1, best_len = 0;
      for (int r = r0; r <= r1;) {
        if (at(r) >= thr) {
          ++r;
          continue;
        }
        int e = r;
        while (e + 1 <= r1 && at(e + 1) < thr) ++e;
        if (e - r + 1 > best_len) best_len = e - r + 1, best_start = r;
        r = e + 1;
      }
      if (best_len >= 1 && best_start > r0 && best_start + best_len - 1 < r1) {
        const int a = best_start, b = best_start + best_len - 1;
        // Sub-pixel edges: where the profile crosses the threshold.
        const double top = a - 1 + (at(a - 1) - thr) / std::max(at(a - 1) - at(a), 1e-6);
        const double bottom = b + (at(b) - thr) / std::min(at(b) - at(b + 1), -1e-6);
        lip_targets.push_back({u, top + lv.origin.y});
        lip_targets.push_back({l, bottom + lv.origin.y});
      }
      // No opening: the lips touch or press together, which the image does not measure;
      // the template's evidence alone places them.
    }
  }

  // H_P B over the nonzero blocks only: vertex pairs of a triangle, and the photometric
  // rows. Row-major, and each 2 × 2 block written out: a thousand tiny products a step
  // cost more through the general matrix product than the arithmetic itself.
  Eigen::MatrixXd vertex_hessian_times(const Eigen::MatrixXd& B) const {
    const int D = static_cast<int>(B.cols());
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const RowMajor Br = B;
    RowMajor HBr = RowMajor::Zero(2 * n + 2, D);
    auto add_block = [&](int to, int from) {
      const double h00 = HP(2 * to, 2 * from), h01 = HP(2 * to, 2 * from + 1),
                   h10 = HP(2 * to + 1, 2 * from), h11 = HP(2 * to + 1, 2 * from + 1);
      const double* bx = Br.row(2 * from).data();
      const double* by = Br.row(2 * from + 1).data();
      double* ox = HBr.row(2 * to).data();
      double* oy = HBr.row(2 * to + 1).data();
      for (int c = 0; c < D; ++c) {
        ox[c] += h00 * bx[c] + h01 * by[c];
        oy[c] += h10 * bx[c] + h11 * by[c];
      }
    };
    for (const auto& [u, v] : blocks) {
      add_block(u, v);
      if (u != v) add_block(v, u);
    }
    Eigen::MatrixXd HB = HBr;
    HB.middleRows(0, 2 * n).noalias() += HP.block(0, 2 * n, 2 * n, 2) * B.middleRows(2 * n, 2);
    HB.middleRows(2 * n, 2).noalias() += HP.middleRows(2 * n, 2) * B;
    return HB;
  }

  // The detector's points in the vertex-space normal equations, robustly: Cauchy weights
  // against the detector's noise.
  void add_landmark_term(const Points2& P) {
    if (landmarks.empty()) return;
    const double stiff = o.landmark_weight * HP.diagonal().head(2 * n).mean();
    const double c2 = landmark_noise_px * landmark_noise_px;
    for (const auto& [v, target] : landmarks) {
      const double rx = P(v, 0) - target.x(), ry = P(v, 1) - target.y();
      const double w = stiff / (1 + (rx * rx + ry * ry) / c2);
      HP(2 * v, 2 * v) += w;
      HP(2 * v + 1, 2 * v + 1) += w;
      gP(2 * v) += w * rx;
      gP(2 * v + 1) += w * ry;
    }
  }

  // Gauss–Newton iterations on one level; returns the robust RMS residual.
  double align(const Level& lv, int l, int iterations) {
    const double s = 1.0 / (1 << l);
    const int D = dims();
    const std::vector<Sample>& S = samples[l];
    std::vector<double> res(S.size());
    std::vector<float> gxv(S.size()), gyv(S.size());
    std::vector<char> valid(S.size());
    double rms = 0;
    for (int it = 0; it < iterations; ++it) {
      const Points2 P = shape(theta);
      const double gain = 1 + theta(D - 2), bias = theta(D - 1);
      for (std::size_t j = 0; j < S.size(); ++j) {
        const Sample& q = S[j];
        const double x =
            s * (q.b[0] * P(q.v[0], 0) + q.b[1] * P(q.v[1], 0) + q.b[2] * P(q.v[2], 0)) -
            lv.origin.x;
        const double y =
            s * (q.b[0] * P(q.v[0], 1) + q.b[1] * P(q.v[1], 1) + q.b[2] * P(q.v[2], 1)) -
            lv.origin.y;
        double v = 0, dx = 0, dy = 0;
        valid[j] = sample_at(lv, x, y, v, dx, dy);
        res[j] = valid[j] ? v - (gain * q.t + bias) : 0;
        gxv[j] = static_cast<float>(dx * s);
        gyv[j] = static_cast<float>(dy * s);
      }
      hide_overlapped(l, P, valid);
      // Robust scale: MAD of the valid residuals, from a histogram of 1/16 grey level
      // (a selection over every sample, each iteration, cost a tenth of the frame).
      const double mad = median_abs(res, valid);
      if (!std::isfinite(mad)) return mad;  // too few samples seen
      const double sigma = std::max(1.4826 * mad, 0.5);
      const double k = o.tukey_c * sigma;
      // Normal equations in vertex space, H_P (2N + 2)² and g_P, summed triangle by
      // triangle (8 × 8: its three vertices' x, y, then gain and bias).
      HP.setZero(2 * n + 2, 2 * n + 2);
      gP.setZero(2 * n + 2);
      double wsum = 0, r2 = 0;
      Eigen::Matrix<double, 8, 8> Ht;
      Eigen::Matrix<double, 8, 1> gt;
      auto flush = [&](const Sample& q) {
        Ht.triangularView<Eigen::StrictlyUpper>() = Ht.transpose();
        int idx[8];
        for (int i = 0; i < 3; ++i) idx[2 * i] = 2 * q.v[i], idx[2 * i + 1] = 2 * q.v[i] + 1;
        idx[6] = 2 * n;
        idx[7] = 2 * n + 1;
        for (int u = 0; u < 8; ++u) {
          gP(idx[u]) += gt(u);
          for (int v = 0; v < 8; ++v) HP(idx[u], idx[v]) += Ht(u, v);
        }
      };
      Ht.setZero();
      gt.setZero();
      for (std::size_t j = 0; j < S.size(); ++j) {
        const Sample& q = S[j];
        if (j > 0 && q.tri != S[j - 1].tri) {
          flush(S[j - 1]);
          Ht.setZero();
          gt.setZero();
        }
        if (!valid[j]) continue;
        const double r = res[j];
        // Tukey's biweight: what does not match at all (an occluder) has no say.
        const double z = r / k;
        if (z * z >= 1) continue;
        const double w = (1 - z * z) * (1 - z * z);
        wsum += w;
        r2 += w * r * r;
        Eigen::Matrix<double, 8, 1> J;
        for (int i = 0; i < 3; ++i) J(2 * i) = q.b[i] * gxv[j], J(2 * i + 1) = q.b[i] * gyv[j];
        J(6) = -q.t;
        J(7) = -1;
        Ht.selfadjointView<Eigen::Lower>().rankUpdate(J, w);
        gt.noalias() += (w * r) * J;
      }
      if (!S.empty()) flush(S.back());
      if (!anchors.empty()) {  // detected landmarks, at every level
        const double stiff = o.anchor_weight * HP.diagonal().head(2 * n).mean();
        for (const auto& [v, target] : anchors) {
          HP(2 * v, 2 * v) += stiff;
          HP(2 * v + 1, 2 * v + 1) += stiff;
          gP(2 * v) += stiff * (P(v, 0) - target.x());
          gP(2 * v + 1) += stiff * (P(v, 1) - target.y());
        }
      }
      add_landmark_term(P);
      if (l == 0 && !lip_targets.empty()) {
        const double stiff = o.lip_weight * HP.diagonal().head(2 * n).mean();
        for (const LipTarget& t : lip_targets) {
          HP(2 * t.vertex + 1, 2 * t.vertex + 1) += stiff;
          gP(2 * t.vertex + 1) += stiff * (P(t.vertex, 1) - t.y);
        }
      }
      rms = std::sqrt(r2 / std::max(wsum, 1.0));
      const Eigen::MatrixXd B = jacobian(theta);
      const Eigen::MatrixXd HB = vertex_hessian_times(B);
      Eigen::MatrixXd H = B.transpose() * HB;
      Eigen::VectorXd grad = B.transpose() * gP;
      // A weak prior pulls the FAP values towards 0: a direction the image cannot see (a
      // FAP under a flat patch, two FAPs that cancel where there are samples) goes back to
      // rest instead of running on at the last frame's speed; the rest it biases by about
      // `prior` of their value.
      const double fap_curvature = H.diagonal().segment(kPose, K).mean();
      for (int d = kPose; d < kPose + K; ++d) {
        const double c = o.prior * H(d, d) + 1e-6 * fap_curvature;
        H(d, d) += c;
        grad(d) += c * theta(d);
      }
      const Eigen::VectorXd step = -H.ldlt().solve(grad);
      if (!step.allFinite()) break;
      theta += step;
      // Within what a face can do (fapkit/fap/human_range.h), and unidirectional FAPs do
      // not go negative.
      for (int c = 0; c < K; ++c) {
        const HumanRange r = human_range(faps[c]);
        const double lo = fap_info(faps[c]).bidirectional ? r.lo * peak[c] : 0.0;
        theta(kPose + c) = std::clamp(theta(kPose + c), lo, r.hi * peak[c]);
      }
      // Converged when no vertex moves by more than a hundredth of a pixel (at this level).
      const Eigen::VectorXd moved = B.topRows(2 * n) * step;
      if (moved.cwiseAbs().maxCoeff() * s < o.converged_px) break;
    }
    return rms;
  }
};

ModelTracker::ModelTracker(const FaceModel& model, const FittedFace& init,
                           const cv::Mat& first_grey, const TrackOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.o = options;
  m.n = model.vertex_count();
  m.neutral = init.positions.leftCols(2);
  m.center = m.neutral.colwise().mean().transpose();
  // Deformation columns: the FAPs encode solves for, on this fitted face, in pixels.
  const FaceModel fitted = init.as_model(model);
  const FaceAnimator animator(fitted);
  std::vector<Eigen::VectorXd> cols, depth_cols;
  for (const int fap : observable_faps(model)) {
    if (!animator.has_field(fap)) continue;
    const Vertices& f = animator.field(fap);  // y-up image frame, pixels per FAP unit
    Eigen::VectorXd c(2 * m.n);
    for (int v = 0; v < m.n; ++v) c(2 * v) = f(v, 0), c(2 * v + 1) = -f(v, 1);
    const double peak = c.cwiseAbs().maxCoeff();
    if (!(peak > 0)) continue;
    m.faps.push_back(fap);
    m.peak.push_back(peak);
    cols.push_back(c / peak);
    depth_cols.push_back(f.col(2) / peak);
  }
  m.K = static_cast<int>(cols.size());
  m.fields.resize(2 * m.n, m.K);
  m.depth_fields.resize(m.n, m.K);
  for (int k = 0; k < m.K; ++k) m.fields.col(k) = cols[k], m.depth_fields.col(k) = depth_cols[k];
  m.depth = init.positions.col(2);
  m.center_z = m.depth.mean();
  m.theta = Eigen::VectorXd::Zero(m.dims());
  Level levels[kLevels];
  make_levels(first_grey, region_of(m.neutral, first_grey.size(), 8), levels);
  m.find_slit(model);
  m.build_samples(levels, model);
  m.find_slit_samples();
  m.find_lip_pairs(model, levels[0]);
  if (m.samples[0].size() < 100)
    throw Error("the fitted face covers too little textured image to track (" +
                std::to_string(m.samples[0].size()) + " samples)");
}

ModelTracker::~ModelTracker() = default;

Points2 ModelTracker::update(const cv::Mat& grey, double* residual, bool* lost,
                             const std::vector<std::pair<int, Eigen::Vector2d>>* anchors,
                             const std::vector<std::pair<int, Eigen::Vector2d>>* landmarks,
                             double noise_px) {
  Impl& m = *impl_;
  const Eigen::VectorXd before = m.theta;
  m.anchors = anchors ? *anchors : std::vector<std::pair<int, Eigen::Vector2d>>{};
  m.landmarks = landmarks ? *landmarks : std::vector<std::pair<int, Eigen::Vector2d>>{};
  m.landmark_noise_px = std::max(noise_px, 0.25);
  // Start where the face would be at the last frame's speed (the photometric terms stay).
  if (m.previous.size() == m.theta.size()) {
    const Eigen::VectorXd velocity = m.theta - m.previous;
    m.theta.head(m.dims() - 2) += m.o.velocity * velocity.head(m.dims() - 2);
  }
  Level levels[kLevels];
  // Only the face and a margin for its motion since the last frame.
  const cv::Rect roi = region_of(m.shape(m.theta), grey.size(), m.o.search_margin);
  if (roi.width < 16 || roi.height < 16) {  // the face has left the image: held where it was
    m.theta = before;
    if (lost) *lost = true;
    if (residual) *residual = 0;
    return m.shape(m.theta);
  }
  make_levels(grey, roi, levels);
  double rms = 0;
  for (int l = kLevels - 1; l >= 0; --l) {
    if (l == 0) m.measure_lips(levels[0], m.shape(m.theta));
    rms = m.align(levels[l], l, m.o.iterations);
  }
  // Not the face any more (a black frame, a cut, a hand over all of it): the light it
  // would take is implausible or nothing matches. Held where it was.
  const double gain = 1 + m.theta(m.dims() - 2);
  const bool gone = !(gain > 0.5 && gain < 2 && rms < m.o.lost_residual) || !m.theta.allFinite();
  if (gone) m.theta = before;
  m.previous = before;
  if (lost) *lost = gone;
  if (residual) *residual = rms;
  return m.shape(m.theta);
}

Eigen::Vector3d ModelTracker::head() const {
  // θ rotates in the image frame (y down, z towards the camera); MPEG-4's model frame has
  // y up. Mirroring y turns R_z(a) into R_z(−a) and R_x(a) into R_x(−a), keeps R_y(a).
  const Eigen::VectorXd& th = impl_->theta;
  return {-th(5), th(4), -th(3)};
}

void ModelTracker::reset(const std::vector<std::pair<int, Eigen::Vector2d>>& anchors) {
  Impl& m = *impl_;
  if (anchors.size() < 2) return;
  // target − c = t + (1 + ρ) (X − c) + σ (−(X − c).y, (X − c).x): linear in t, ρ, σ.
  Eigen::MatrixXd A(2 * anchors.size(), 4);
  Eigen::VectorXd b(2 * anchors.size());
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    const Eigen::Vector2d x = m.neutral.row(anchors[i].first).transpose() - m.center;
    const Eigen::Vector2d y = anchors[i].second - m.center;
    A.row(2 * i) << 1, 0, x.x(), -x.y();
    A.row(2 * i + 1) << 0, 1, x.y(), x.x();
    b(2 * i) = y.x() - x.x();
    b(2 * i + 1) = y.y() - x.y();
  }
  const Eigen::Vector4d pose = A.colPivHouseholderQr().solve(b);
  // (1 + ρ, σ) = scale (cos roll, sin roll); the head faces the camera.
  m.theta.head<Impl::kPose>() << pose(0), pose(1), std::hypot(1 + pose(2), pose(3)) - 1,
      std::atan2(pose(3), 1 + pose(2)), 0, 0;
  m.theta.segment(Impl::kPose, m.K).setZero();
  m.previous.resize(0);  // no speed to carry over
}

}  // namespace fapkit
