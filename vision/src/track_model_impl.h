// The model-based tracker (track_model.cpp; its lips in track_model_lips.cpp): analysis by
// synthesis over head pose + FAP values.
//
// The fitted face's shape in a frame is its 3-D neutral deformed by the FAPs and posed,
//   P_v = c + t + (1 + ρ) Π R(roll, yaw, pitch) (X_v − c + Σ_k a_k D_kv),
// with X the fitted neutral (pixels, its depth from the model), c its centroid, D_k the
// displacement fields of the FAPs encode can see (the FAP → vertex map is linear: the
// morph targets), R a rotation about c and Π the scaled orthographic camera: a head that
// turns moves its nose, cheeks and eye corners each by its own depth. Each frame
// is aligned with the neutral appearance — frame 0 seen through the mesh, pixels sampled
// inside every non-eye triangle — by Gauss–Newton on
//   Σ_j w_j (I(W_j(θ)) − (1 + g + c · x_j) T_j − b)²,   W_j = Σ_i β_ji P_i,
// with a photometric gain g, its slopes c across the face (x_j: the sample's place on the
// neutral, Sample::at; the shading of a head turned from the light) and a bias b, Tukey
// weights w_j against occlusion and
// appearance change, coarse to fine over two pyramid levels, starting from the previous
// frame's parameters. Aligning with frame 0 rather than the previous frame is what keeps
// it from drifting. The normal equations are formed in vertex space (each sample touches
// three vertices) and projected on the parameters: H = Bᵀ H_P B.
//
// A face is not the model: its motion does not lie in the FAP fields (another face's
// proportions, a fold, a cheek). After the pose and FAPs, each vertex takes a small offset
// of its own, δ_v (pixels, on the posed shape), solved on the same objective — the
// appearance and the landmark terms, in vertex space, so H_P itself — plus a membrane
// over the mesh's edges, Σ |δ_u − δ_v|² (× `local_stiffness`), and a pull to the last
// frame's offsets (× `local_temporal`) that keeps the detector's jitter out. Without
// landmarks the appearance alone moves the offsets little: a free vertex slides along the
// texture's edges (measured: face-api's error on cap13 0.027 → 0.039 with the landmark
// term left out of this stage), so they are weak, and the landmarks keep them honest.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "fapkit/analysis/encode.h"
#include "fapkit/base/error.h"
#include "fapkit/face/animate.h"
#include "fapkit/face/head.h"
#include "fapkit/fap/human_range.h"
#include "fapkit/vision/track.h"
#include "track_internal.h"

namespace fapkit {
namespace track_detail {

constexpr int kLevels = 2;  // pyramid levels aligned, coarse to fine

// One template pixel: where it sits on the mesh and what it looked like.
struct Sample {
  int tri;  // index into the triangles (samples are stored triangle by triangle)
  int v[3];
  float b[3];  // barycentric weights
  float t;     // template intensity
  float
      at[2];  // where on the neutral, about its centre, in radii: what the light's slopes multiply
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
inline void make_levels(const cv::Mat& grey8, cv::Rect roi, Level (&levels)[kLevels]) {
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
inline cv::Rect region_of(const Points2& shape, cv::Size image, int margin) {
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
inline double median_abs(const std::vector<double>& r, const std::vector<char>& valid) {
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

}  // namespace track_detail

using namespace track_detail;

struct ModelTracker::Impl {
  TrackOptions o;
  int n = 0;        // vertices
  Points2 neutral;  // N × 2 pixels
  Eigen::Vector2d center;
  std::vector<int> faps;       // FAP of each deformation column
  std::vector<double> peak;    // its largest vertex displacement per FAP unit (pixels)
  std::vector<double> lo, hi;  // its bounds in θ: the human range (≥ 0 if unidirectional)
  // Pairs of columns pulled together on their difference in FAP units, and the pull: an
  // inner lip corner's FAP and its outer one's (lip_coupling), a lid's and the other eye's
  // (lid_coupling).
  struct Twins {
    int a, b;
    double weight;
    bool by_weaker;  // the pull × the less seen one's curvature, else × the two's mean
  };
  std::vector<Twins> twins;
  Eigen::MatrixXd fields;        // 2N × K pixel displacement (x, y) per parameter unit
  Eigen::VectorXd depth;         // N: the neutral's depth (pixels, +z towards the camera)
  Eigen::MatrixXd depth_fields;  // N × K: its change per parameter unit
  double center_z = 0;           // the neutral's mean depth: the rotation's centre
  double light_scale = 1;        // the neutral's RMS radius: the light's slopes per radius
  std::vector<Sample> samples[kLevels];
  // Where each sample sits on the smooth face the player draws (the butterfly-refined
  // surface, fapkit/face/head.h), as weights over the control vertices: its place in a
  // frame is Σ w P (the refinement is affine-invariant, so it commutes with the pose and
  // the camera). A flat triangle's interior lies off that surface by up to a few pixels
  // where the face curves (lids, nose, lips), and a turn shows it. The residuals are read
  // there; the normal equations keep the flat triangle's three weights (Sample::b), an
  // approximate Jacobian whose fixed point is the same where the image matches.
  struct Stencil {
    int vertex;
    float weight;
  };
  // On flat triangles each stencil is the sample's own three weights.
  std::vector<std::uint32_t> stencil_start[kLevels];  // per sample, into stencils; one past
  std::vector<Stencil> stencils[kLevels];
  std::vector<std::array<int, 2>> blocks;  // vertex pairs sharing a triangle (u ≤ v), and (u, u)
  Eigen::VectorXd theta;                   // tx, ty, ρ, roll, yaw, pitch, a_1..a_K, g, b
  Eigen::VectorXd previous;                // theta one frame earlier
  int K = 0;
  Eigen::MatrixXd HP;  // scratch: the vertex-space normal equations
  Eigen::VectorXd gP;
  // Beyond the FAP fields: a small per-vertex offset (pixels) on the posed shape, what
  // the fields cannot say (another face's motion), kept smooth by a membrane over the
  // mesh's edges and weakly pulled to 0.
  Points2 local;
  Eigen::SparseMatrix<double> membrane;  // 2N × 2N: Σ_edges |δ_u − δ_v|² + ε Σ |δ_v|²
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> local_solver;
  bool local_pattern_known = false;

  static constexpr int kPose = 6;  // tx, ty, ρ, roll, yaw, pitch
  // The light, after the pose and the FAPs: a gain, a bias and the gain's slopes across
  // the face (x, y), the shading a head turned from the light takes on.
  static constexpr int kLight = 2;  // the gain's slopes across the face, x and y
  static constexpr int kPhoto = 2 + kLight;
  using Light = Eigen::Matrix<double, kLight, 1>;
  int dims() const { return kPose + K + kPhoto; }
  int photo() const { return kPose + K; }  // the gain's index; bias, slope x, slope y follow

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

  Points2 shape(const Eigen::VectorXd& th) const;
  Light light_at(const Sample& q) const { return {q.at[0], q.at[1]}; }

  // ∂P/∂θ: (2N + 2) × D, the last two rows the photometric parameters.
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& th) const;

  void build_samples(const Level (&levels)[kLevels], const FaceModel& model);
  void build_stencils(const Level (&levels)[kLevels], const FaceModel& model);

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
  std::vector<std::pair<int, Eigen::Vector2d>> anchors;    // this frame's landmark targets
  std::vector<std::pair<int, Eigen::Vector2d>> landmarks;  // … pulled robustly, every frame
  double landmark_noise_px = 1;
  double landmark_trust = 1;  // × landmark_weight: the detector's measured noise
  double usual_rms = 0;       // the residual's running mean over the frames seen

  // The mouth is a slit: its two lips meet along the inner-lip line, so pressing them
  // (FAPs 4, 5 past contact) slides one over the other, and where they overlap the camera
  // sees only the one in front. Samples of the lip behind would compare it with the one in
  // front and pull the lips apart again, so each iteration drops them.
  std::vector<Triangle> slit;  // triangles with an inner-lip vertex (2.2–2.9)
  std::vector<int> slit_of;    // per model triangle: its index in `slit`, or −1
  void find_slit(const FaceModel& model);
  // Whether the shape `P` (depths `z`) puts sample `q` of a slit triangle behind another
  // slit triangle: inside it and further from the camera, as the camera saw it.
  bool folded_under(const Sample& q, const Points2& P, const Eigen::VectorXd& z) const;
  // Per level, the samples of slit triangles that the neutral leaves uncovered: those a
  // later shape can fold under another lip. (A fit whose lips already overlap keeps the
  // samples it saw there.)
  std::vector<char> slit_clear[kLevels];
  void find_slit_samples();
  // Marks invalid the samples the shape `P` folds behind the other lip.
  void hide_overlapped(int l, const Points2& P, std::vector<char>& valid) const;

  void find_lip_pairs(const FaceModel& model, const Level& neutral_level);

  void measure_lips(const Level& lv, const Points2& P);

  // The mouth's corners are where the dark line between the lips ends. Each outer corner
  // (8.3, 8.4) is found by following that line outward from the inner lips' midpoints on
  // its side (2.6/2.8, 2.7/2.9), and pulled there: the template alone lets a smiling corner
  // ride up the cheek with the fold that forms beside it.
  struct Corner {
    int vertex, upper, lower;  // the corner and its side's inner-lip pair
    double threshold;          // between the line's shade and the skin's beyond, at neutral
    Eigen::Vector2d offset;    // the corner from the line's end at neutral, along and across
                               // the line, per pixel of the corner's distance from the pair
  };
  std::vector<Corner> corners;
  std::vector<std::pair<int, Eigen::Vector2d>> corner_targets;
  void find_corners(const FaceModel& model, const Level& neutral_level);
  void measure_corners(const Level& lv, const Points2& P);

  // H_P B over the nonzero blocks only: vertex pairs of a triangle, and the photometric
  // rows. Row-major, and each 2 × 2 block written out: a thousand tiny products a step
  // cost more through the general matrix product than the arithmetic itself.
  Eigen::MatrixXd vertex_hessian_times(const Eigen::MatrixXd& B) const;

  // The detector's points in the vertex-space normal equations, robustly: Cauchy weights
  // against the detector's noise.
  void add_landmark_term(const Points2& P);

  // Gauss–Newton iterations on one level; returns the robust RMS residual.
  // One frame at one pyramid level: Gauss–Newton until the vertices stop moving.
  struct Residuals {
    std::vector<double> res;
    std::vector<float> gx, gy;
    std::vector<char> valid;
  };
  void residuals(const Level& lv, int l, const Points2& P, Residuals& r) const;
  double accumulate(const std::vector<Sample>& S, const Residuals& r, double k);
  void add_pulls(int l, const Points2& P);
  Eigen::VectorXd step_of(const Eigen::MatrixXd& B) const;
  Eigen::VectorXd bounded_step(const Eigen::MatrixXd& H, const Eigen::VectorXd& grad) const;
  double align(const Level& lv, int l, int iterations);
  // After the FAPs and pose: the per-vertex offsets, Gauss–Newton on the same objective
  // plus the membrane, the FAPs, pose and light held.
  void make_membrane(const FaceModel& model);
  Eigen::SparseMatrix<double> local_system(double stiff, double still) const;
  double refine_local(const Level& lv, int iterations, const Points2& local_before);
  Points2 tracked() const { return shape(theta) + local; }
};

}  // namespace fapkit
