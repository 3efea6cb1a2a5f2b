#include "fapkit/analysis/encode.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>

#include "fapkit/base/error.h"
#include "fapkit/face/animate.h"
#include "fapkit/fap/human_range.h"
#include "fapkit/fap/ops.h"

namespace fapkit {
namespace {

Fapu fapu_2d(const Points2& p, const FaceModel& topology) {
  FaceModel m = topology;
  m.vertices = Vertices::Zero(p.rows(), 3);
  m.vertices.leftCols(2) = p;
  return m.fapu();
}

FapStream keys_to_stream(FapStream keys, const EncodeOptions& o) {
  if (o.duration_s <= 0) {
    keys.fps = o.fps;
    return keys;
  }
  // Keys spread over the duration; resampled so that the last output frame is the apex.
  keys.fps = static_cast<double>(keys.frames.size() - 1) / o.duration_s;
  return resample(keys, o.fps, o.duration_s + 1 / o.fps, Interpolation::Pchip);
}

// Sets `fap` to `value` bounded by its human range, noting in `report` where it binds.
void set_bounded(FapFrame& frame, int fap, double value, EncodeReport* report) {
  const HumanRange range = human_range(fap);
  if (!range.contains(value) && report) {
    auto it = std::find_if(report->bound.begin(), report->bound.end(),
                           [&](const RangeBinding& b) { return b.fap == fap; });
    if (it == report->bound.end()) {
      it = report->bound.insert(
          std::upper_bound(report->bound.begin(), report->bound.end(), fap,
                           [](int f, const RangeBinding& b) { return f < b.fap; }),
          RangeBinding{fap, 0, frame.number, value});
    }
    ++it->frames;
    if (std::abs(value) > std::abs(it->extreme)) it->extreme = value;
  }
  frame.set(fap, static_cast<float>(std::round(range.clamp(value)) + 0.0));  // + 0.0: no −0
}

// One frame of solved FAP values: bounded, rounded, unidirectional ones ≥ 0.
FapFrame fap_frame(std::int64_t number, const std::vector<int>& faps, const Eigen::VectorXd& x,
                   EncodeReport* report) {
  FapFrame frame;
  frame.number = number;
  for (std::size_t c = 0; c < faps.size(); ++c) {
    double v = x(static_cast<Eigen::Index>(c));
    if (!fap_info(faps[c]).bidirectional) v = std::max(0.0, v);
    set_bounded(frame, faps[c], v, report);
  }
  return frame;
}

// The neutral of upright pixel frames in 3-D, as a model: its depth the track's, or the
// model's scaled as the neutral is to the model.
FaceModel neutral_in_3d(const Points2& neutral, const std::vector<double>& depth,
                        const FaceModel& topology) {
  if (neutral.rows() != topology.vertex_count())
    throw Error("dynamic model has " + std::to_string(neutral.rows()) + " nodes, model '" +
                topology.name + "' has " + std::to_string(topology.vertex_count()));
  const auto n = static_cast<Eigen::Index>(neutral.rows());
  const Eigen::RowVector2d model_mean = topology.vertices.leftCols(2).colwise().mean(),
                           face_mean = neutral.colwise().mean();
  const double model_spread = (topology.vertices.leftCols(2).rowwise() - model_mean).squaredNorm();
  const double scale = model_spread > 0
                           ? std::sqrt((neutral.rowwise() - face_mean).squaredNorm() / model_spread)
                           : 1.0;
  FaceModel face = topology;
  face.vertices.leftCols(2) = neutral;
  face.vertices.col(2) = scale * topology.vertices.col(2);
  if (depth.size() == static_cast<std::size_t>(n))
    face.vertices.col(2) = Eigen::Map<const Eigen::VectorXd>(depth.data(), n);
  return face;
}

// The nodes read: the measured ones (all, for fapkit's own tracks), and for a FAP none of
// them sees, the vertices it drives (an imported track's cheeks and chin, placed from the
// tool's action units).
std::vector<int> nodes_to_read(std::vector<int> rows, const std::vector<int>& faps,
                               const FaceAnimator& animator, const FaceModel& topology) {
  const int n = topology.vertex_count();
  if (rows.empty())
    for (int v = 0; v < n; ++v) rows.push_back(v);
  std::vector<char> used(static_cast<std::size_t>(n), 0);
  for (const int v : rows) used[static_cast<std::size_t>(v)] = 1;
  for (const int fap : faps) {
    const Vertices& d = animator.field(fap);
    bool seen = false;
    for (const int v : rows) seen |= d.row(v).head<2>().norm() > 1e-9;
    if (!seen)
      for (const FapDrive& drive : topology.drives_for(fap))
        if (!used[static_cast<std::size_t>(drive.vertex)]) {
          used[static_cast<std::size_t>(drive.vertex)] = 1;
          rows.push_back(drive.vertex);
        }
  }
  return rows;
}

// One frame: b (2r: the read nodes about c) ≈ t + A (Y + F α), Y (r × 2) the posed neutral,
// F (2r × K) the posed fields; returns α. Taken into the head's frame by the inverse
// similarity U = A⁻¹ (also a similarity, [[u, −w], [w, u]]) and τ = −A⁻¹ t, the model is
// U b + τ = Y + F α: linear in (u, w, τ, α), one least-squares solve. (Its residual is the
// image's over the head's scale, the same for every node of the frame.)
//
// α is bounded (`lo`, `hi`: the human range, 0 below for a unidirectional FAP): a FAP whose
// estimate leaves its bounds is held at the bound it crossed and the others are solved
// again without it, until none crosses. Clamped only afterwards, the others kept what they
// had taken on to balance it: the jaw of a mouth a little open in the neutral frame, read
// closing (open_jaw < 0, clamped to 0), left the chin and the lower lip pulled down by
// depress_chin and raise_b_midlip. `estimate` gets each FAP's value when it was held (what
// the report tells), or its solved value.
Eigen::VectorXd solve_in_head_frame(const Eigen::VectorXd& b, const Eigen::MatrixXd& Y,
                                    const Eigen::MatrixXd& F, const Eigen::VectorXd& lo,
                                    const Eigen::VectorXd& hi, Eigen::VectorXd& estimate) {
  const Eigen::Index r = Y.rows(), K = F.cols();
  Eigen::MatrixXd M(2 * r, 4 + K);
  Eigen::VectorXd rhs(2 * r);
  for (Eigen::Index i = 0; i < r; ++i) {
    const double bx = b(2 * i), by = b(2 * i + 1);
    M.row(2 * i).head<4>() << bx, -by, 1, 0;
    M.row(2 * i + 1).head<4>() << by, bx, 0, 1;
    rhs(2 * i) = Y(i, 0);
    rhs(2 * i + 1) = Y(i, 1);
  }
  M.rightCols(K) = -F;
  Eigen::VectorXd alpha = Eigen::VectorXd::Zero(K);
  estimate.resize(K);
  std::vector<char> held(static_cast<std::size_t>(K), 0);
  for (Eigen::Index round = 0; round <= K; ++round) {
    std::vector<Eigen::Index> free_cols = {0, 1, 2, 3};
    Eigen::VectorXd target = rhs;
    for (Eigen::Index k = 0; k < K; ++k)
      if (held[static_cast<std::size_t>(k)])
        target -= M.col(4 + k) * alpha(k);
      else
        free_cols.push_back(4 + k);
    const Eigen::MatrixXd Mf = M(Eigen::all, free_cols);
    const Eigen::VectorXd x = Mf.colPivHouseholderQr().solve(target);
    bool crossed = false;
    for (std::size_t j = 4; j < free_cols.size(); ++j) {
      const Eigen::Index k = free_cols[j] - 4;
      alpha(k) = estimate(k) = x(static_cast<Eigen::Index>(j));
      if (alpha(k) < lo(k) || alpha(k) > hi(k)) {
        alpha(k) = std::clamp(alpha(k), lo(k), hi(k));
        held[static_cast<std::size_t>(k)] = 1;
        crossed = true;
      }
    }
    if (!crossed) break;
  }
  return alpha;
}

// The expression FAPs of upright pixel frames (+y up, frame 0 the neutral), read in the
// head's frame. Frame f is modelled as
//   p_v = t + A Π R_f (X_v − c + Σ_k α_k D_kv),   A = [[a, −b], [b, a]],
// X the neutral in 3-D, R_f the head's yaw and pitch (roll is in-plane, so A carries it
// with the shift t and the scale), D_k the FAP fields on that neutral
// (fapkit/face/animate.h: every vertex, as the model-based tracker deforms).
FapStream encode_in_head_frame(const std::vector<Points2>& up,
                               const std::vector<Eigen::Vector3d>& head,
                               const std::vector<double>& depth, const std::vector<int>& measured,
                               const FaceModel& topology, double fps, EncodeReport* report) {
  const FaceModel face = neutral_in_3d(up[0], depth, topology);
  const FaceAnimator animator(face);  // pixels per FAP unit
  std::vector<int> faps;
  for (const int fap : observable_faps(topology))
    if (animator.has_field(fap)) faps.push_back(fap);
  const auto K = static_cast<Eigen::Index>(faps.size());
  const std::vector<int> rows = nodes_to_read(measured, faps, animator, topology);
  const auto r = static_cast<Eigen::Index>(rows.size());
  Eigen::MatrixXd X = face.vertices;
  const Eigen::RowVector3d c = X.colwise().mean();
  X.rowwise() -= c;
  FapStream out;
  out.fps = fps;
  Eigen::VectorXd b(2 * r), lo(K), hi(K), estimate(K);
  for (Eigen::Index k = 0; k < K; ++k) {
    const int fap = faps[static_cast<std::size_t>(k)];
    const HumanRange range = human_range(fap);
    lo(k) = fap_info(fap).bidirectional ? range.lo : 0.0;
    hi(k) = range.hi;
  }
  Eigen::MatrixXd Y(r, 2), F(2 * r, K);
  for (std::size_t f = 0; f < up.size(); ++f) {
    const Eigen::Vector3d angles = f < head.size() ? head[f] : Eigen::Vector3d::Zero();
    const Eigen::Matrix<double, 2, 3> PR = (Eigen::AngleAxisd(angles(1), Eigen::Vector3d::UnitY()) *
                                            Eigen::AngleAxisd(angles(0), Eigen::Vector3d::UnitX()))
                                               .toRotationMatrix()
                                               .topRows<2>();
    for (Eigen::Index i = 0; i < r; ++i) {
      const Eigen::Index v = rows[static_cast<std::size_t>(i)];
      Y.row(i) = (PR * X.row(v).transpose()).transpose();
      b(2 * i) = up[f](v, 0) - c.x();
      b(2 * i + 1) = up[f](v, 1) - c.y();
    }
    for (Eigen::Index k = 0; k < K; ++k) {
      const Vertices& d = animator.field(faps[static_cast<std::size_t>(k)]);
      for (Eigen::Index i = 0; i < r; ++i)
        F.block<2, 1>(2 * i, k) = PR * d.row(rows[static_cast<std::size_t>(i)]).transpose();
    }
    solve_in_head_frame(b, Y, F, lo, hi, estimate);
    out.frames.push_back(fap_frame(static_cast<std::int64_t>(f), faps, estimate, report));
  }
  return out;
}

// FAPs 48–50 and 23–26 from a track's head and gaze angles (1 AU = 1e-5 rad).
void add_rotations(FapStream& s, const DynamicModel& m, EncodeReport* report) {
  for (std::size_t f = 0; f < s.frames.size(); ++f) {
    FapFrame& frame = s.frames[f];
    if (f < m.head.size())
      for (int i = 0; i < 3; ++i) set_bounded(frame, 48 + i, m.head[f](i) * 1e5, report);
    if (f < m.gaze.size()) {
      for (int fap : {23, 24}) set_bounded(frame, fap, m.gaze[f].x() * 1e5, report);
      for (int fap : {25, 26}) set_bounded(frame, fap, m.gaze[f].y() * 1e5, report);
    }
  }
}

}  // namespace

std::vector<int> observable_faps(const FaceModel& topology) {
  std::vector<int> out;
  for (int fap = 3; fap <= kNumFaps; ++fap) {
    const FapInfo& f = fap_info(fap);
    const bool frontal = f.kind == FapKind::Translation && (f.axis == Axis::X || f.axis == Axis::Y);
    if (!frontal) continue;
    bool moves = false;
    for (const FapDrive& d : topology.drives_for(fap)) moves |= d.per_unit.head<2>().norm() > 0;
    if (moves) out.push_back(fap);
  }
  return out;
}

FapBasis fap_basis(const Points2& neutral_up, const FaceModel& topology, double aspect) {
  if (neutral_up.rows() != topology.vertex_count())
    throw Error("dynamic model has " + std::to_string(neutral_up.rows()) + " nodes, model '" +
                topology.name + "' has " + std::to_string(topology.vertex_count()));
  const Fapu fapu = fapu_2d(neutral_up, topology);
  FapBasis basis;
  basis.faps = observable_faps(topology);
  std::map<int, int> row_of;
  for (int fap : basis.faps)
    for (const FapDrive& d : topology.drives_for(fap))
      if (row_of.try_emplace(d.vertex, static_cast<int>(row_of.size())).second)
        basis.vertices.push_back(d.vertex);
  basis.per_unit = Eigen::MatrixXd::Zero(2 * static_cast<Eigen::Index>(basis.vertices.size()),
                                         static_cast<Eigen::Index>(basis.faps.size()));
  for (std::size_t c = 0; c < basis.faps.size(); ++c) {
    const FapInfo& info = fap_info(basis.faps[c]);
    // FAPU are distances measured along one axis (ES0, MW0 across; ENS0, MNS0, IRISD0
    // down). In frames scaled anisotropically, a FAP moving along the other axis needs
    // its unit carried over by the ratio of the two scales.
    const bool unit_across = info.unit == FapUnit::ES || info.unit == FapUnit::MW;
    double unit = fapu.unit(info.unit);
    if (info.axis == Axis::X && !unit_across) unit *= aspect;
    if (info.axis == Axis::Y && unit_across) unit /= aspect;
    for (const FapDrive& d : topology.drives_for(basis.faps[c])) {
      const int r = row_of[d.vertex];
      basis.per_unit(2 * r, static_cast<Eigen::Index>(c)) += unit * d.per_unit.x();
      basis.per_unit(2 * r + 1, static_cast<Eigen::Index>(c)) += unit * d.per_unit.y();
    }
  }
  return basis;
}

FapStream encode_faps(const std::vector<Points2>& frames, const FaceModel& topology, double fps,
                      double aspect, EncodeReport* report) {
  if (frames.empty()) throw Error("nothing to encode: no frames");
  const FapBasis basis = fap_basis(frames[0], topology, aspect);
  const std::vector<int>& faps = basis.faps;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(basis.per_unit);
  FapStream out;
  out.fps = fps;
  Eigen::VectorXd b(basis.per_unit.rows());
  for (std::size_t f = 0; f < frames.size(); ++f) {
    for (std::size_t r = 0; r < basis.vertices.size(); ++r) {
      const int v = basis.vertices[r];
      b(2 * static_cast<Eigen::Index>(r)) = frames[f](v, 0) - frames[0](v, 0);
      b(2 * static_cast<Eigen::Index>(r) + 1) = frames[f](v, 1) - frames[0](v, 1);
    }
    out.frames.push_back(fap_frame(static_cast<std::int64_t>(f), faps, qr.solve(b), report));
  }
  return out;
}

FapStream encode_dynamic_model(const DynamicModel& m, const FaceModel& topology,
                               const EncodeOptions& o, EncodeReport* report) {
  if (m.frames.empty()) throw Error("dynamic model '" + m.sequence + "' has no frames");
  // Upright: rotate about the neutral eye midpoint so the eye line is horizontal (no scale:
  // FAPU do that).
  Normalization n = neutral_normalization(flip_y(m.frames[0]), topology);
  n.scale = Eigen::Vector2d::Ones();
  std::vector<Points2> up;
  for (const Points2& f : m.frames) {
    const Points2 p = flip_y(f);
    Points2 q(p.rows(), 2);
    for (Eigen::Index v = 0; v < p.rows(); ++v)
      q.row(v) = n.apply(p.row(v).transpose()).transpose();
    up.push_back(q);
  }
  FapStream s = encode_in_head_frame(up, m.head, m.depth, m.measured, topology, m.fps, report);
  add_rotations(s, m, report);
  s.name = m.sequence.empty() ? m.expression : m.sequence;
  if (o.duration_s > 0) return keys_to_stream(s, o);
  return o.fps == m.fps ? s : resample(s, o.fps);
}

FapStream encode_normalized(const NormalizedModel& m, const FaceModel& topology,
                            const EncodeOptions& o) {
  FapStream keys = encode_faps(m.frames, topology, o.fps, m.aspect);
  keys.name = m.id;
  return keys_to_stream(keys, o);
}

}  // namespace fapkit
