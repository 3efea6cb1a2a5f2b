#include "fapkit/analysis/encode.h"

#include <Eigen/Dense>
#include <cmath>
#include <map>

#include "fapkit/fap/error.h"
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

FapStream encode_faps(const std::vector<Points2>& frames, const FaceModel& topology, double fps,
                      double aspect) {
  if (frames.empty()) throw Error("nothing to encode: no frames");
  if (frames[0].rows() != topology.vertex_count())
    throw Error("dynamic model has " + std::to_string(frames[0].rows()) + " nodes, model '" +
                topology.name + "' has " + std::to_string(topology.vertex_count()));
  const Fapu fapu = fapu_2d(frames[0], topology);
  const std::vector<int> faps = observable_faps(topology);
  // Rows: x and y of every driven vertex; columns: the FAPs.
  std::map<int, int> row_of;
  for (int fap : faps)
    for (const FapDrive& d : topology.drives_for(fap))
      row_of.try_emplace(d.vertex, static_cast<int>(row_of.size()));
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * static_cast<Eigen::Index>(row_of.size()),
                                            static_cast<Eigen::Index>(faps.size()));
  for (std::size_t c = 0; c < faps.size(); ++c) {
    const FapInfo& info = fap_info(faps[c]);
    // FAPU are distances measured along one axis (ES0, MW0 across; ENS0, MNS0, IRISD0
    // down). In frames scaled anisotropically, a FAP moving along the other axis needs
    // its unit carried over by the ratio of the two scales.
    const bool unit_across = info.unit == FapUnit::ES || info.unit == FapUnit::MW;
    double unit = fapu.unit(info.unit);
    if (info.axis == Axis::X && !unit_across) unit *= aspect;
    if (info.axis == Axis::Y && unit_across) unit /= aspect;
    for (const FapDrive& d : topology.drives_for(faps[c])) {
      const int r = row_of[d.vertex];
      a(2 * r, static_cast<Eigen::Index>(c)) += unit * d.per_unit.x();
      a(2 * r + 1, static_cast<Eigen::Index>(c)) += unit * d.per_unit.y();
    }
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  FapStream out;
  out.fps = fps;
  Eigen::VectorXd b(a.rows());
  for (std::size_t f = 0; f < frames.size(); ++f) {
    for (const auto& [v, r] : row_of) {
      b(2 * r) = frames[f](v, 0) - frames[0](v, 0);
      b(2 * r + 1) = frames[f](v, 1) - frames[0](v, 1);
    }
    const Eigen::VectorXd x = qr.solve(b);
    FapFrame frame;
    frame.number = static_cast<std::int64_t>(f);
    for (std::size_t c = 0; c < faps.size(); ++c) {
      double v = std::round(x(static_cast<Eigen::Index>(c)));
      if (!fap_info(faps[c]).bidirectional) v = std::max(0.0, v);
      frame.set(faps[c], static_cast<float>(v + 0.0));  // + 0.0: no negative zero
    }
    out.frames.push_back(frame);
  }
  return out;
}

FapStream encode_dynamic_model(const DynamicModel& m, const FaceModel& topology,
                               const EncodeOptions& o) {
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
  FapStream s = encode_faps(up, topology, m.fps);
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
