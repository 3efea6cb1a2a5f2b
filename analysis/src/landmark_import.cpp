#include "fapkit/analysis/landmark_import.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>

#include "fapkit/analysis/correspondences.h"
#include "fapkit/analysis/encode.h"
#include "fapkit/analysis/head_pose.h"
#include "fapkit/analysis/statistics.h"
#include "fapkit/base/error.h"
#include "fapkit/base/limits.h"
#include "fapkit/face/action_units.h"
#include "fapkit/face/deform.h"

namespace fapkit {
namespace {

// The points no FAP moves: nose bridge and eye corners.
constexpr int kRigid[] = {27, 28, 36, 39, 42, 45};
// Interpolation fills skipped frame numbers: up to 4 frames per row of the file and 250
// more (10 s at 25 fps: a face lost for a while), so the track stays in proportion to
// the file (1 MB of rows 64 frames apart made a 253 MB track in 2.4 s and 925 MB).
constexpr std::int64_t kMaxFramesPerRow = 4, kMaxFramesMore = 250;

// Per frame of the dense timeline (first to last frame number): the tool's frame, or null
// where it skipped the number; and whether it measured the face there.
struct Timeline {
  std::int64_t first = 0;
  std::vector<const LandmarkFrame*> frames;
  std::vector<int> measured;  // indices into `frames`, increasing
};

Timeline timeline(const LandmarkTrack& track, double min_confidence) {
  if (track.frames.empty()) throw Error("the landmark track has no frames");
  Timeline t;
  t.first = track.frames.front().number;
  for (std::size_t i = 1; i < track.frames.size(); ++i)
    if (track.frames[i].number <= track.frames[i - 1].number)
      throw Error("frame numbers must increase: frame " + std::to_string(track.frames[i].number) +
                  " comes after frame " + std::to_string(track.frames[i - 1].number));
  // The dense timeline spans first..last; numbers far apart (INT64_MIN and INT64_MAX, or 0
  // and 200000 in a file of two rows) would make it cost out of all proportion to the file.
  std::int64_t span = 0;
  if (__builtin_sub_overflow(track.frames.back().number, t.first, &span) || span >= (1LL << 40))
    throw Error("frame numbers " + std::to_string(t.first) + " to " +
                std::to_string(track.frames.back().number) + " span too many frames");
  const std::int64_t count = span + 1;
  const auto rows = static_cast<std::int64_t>(track.frames.size());
  if (count > kMaxFramesPerRow * rows + kMaxFramesMore)
    throw Error("frame numbers " + std::to_string(t.first) + " to " +
                std::to_string(track.frames.back().number) + " leave " +
                std::to_string(count - rows) + " frames to interpolate between " +
                std::to_string(rows) + " rows (at most " + std::to_string(kMaxFramesPerRow) +
                " per row and " + std::to_string(kMaxFramesMore) + " more)");
  check_frames(count, "");
  t.frames.assign(static_cast<std::size_t>(count), nullptr);
  for (const LandmarkFrame& f : track.frames) {
    const auto i = static_cast<std::size_t>(f.number - t.first);
    t.frames[i] = &f;
    if (is_confident(f, min_confidence)) t.measured.push_back(static_cast<int>(i));
  }
  if (t.measured.empty())
    throw Error("no frame has the face at confidence ≥ " + std::to_string(min_confidence) +
                " (with success): nothing to fit");
  return t;
}

template <typename V>
V lerp(const V& a, const V& b, double w) {
  return a + w * (b - a);
}
std::array<double, 17> lerp(const std::array<double, 17>& a, const std::array<double, 17>& b,
                            double w) {
  std::array<double, 17> out;
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = a[i] + w * (b[i] - a[i]);
  return out;
}
Landmarks68 lerp(const Landmarks68& a, const Landmarks68& b, double w) {
  Landmarks68 out;
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = a[i] + w * (b[i] - a[i]);
  return out;
}

// Linear interpolation of `value(measured frame)` over the timeline, held at the ends.
template <typename T, typename Get>
std::vector<T> interpolate(const Timeline& t, Get value) {
  std::vector<T> out(t.frames.size());
  const std::vector<int>& m = t.measured;
  std::size_t k = 0;  // m[k] is the first measured frame ≥ i
  for (std::size_t i = 0; i < out.size(); ++i) {
    while (k < m.size() && static_cast<std::size_t>(m[k]) < i) ++k;
    if (k < m.size() && static_cast<std::size_t>(m[k]) == i) {
      out[i] = value(*t.frames[i]);
    } else if (k == 0 || k == m.size()) {
      out[i] = value(*t.frames[static_cast<std::size_t>(m[k == 0 ? 0 : m.size() - 1])]);
    } else {
      const double a = static_cast<double>(static_cast<int>(i) - m[k - 1]) / (m[k] - m[k - 1]);
      out[i] = lerp(value(*t.frames[static_cast<std::size_t>(m[k - 1])]),
                    value(*t.frames[static_cast<std::size_t>(m[k])]), a);
    }
  }
  return out;
}

// The video's size when not given: the landmarks' extent and a margin of a face's width.
void image_size_from(const std::vector<Landmarks68>& frames, int& width, int& height) {
  double max_x = 1, max_y = 1;
  for (const Landmarks68& f : frames)
    for (const Eigen::Vector2d& p : f)
      max_x = std::max(max_x, p.x()), max_y = std::max(max_y, p.y());
  const double margin = frames.empty() ? 0 : interocular(frames[0]) * 2;
  width = static_cast<int>(std::ceil(max_x + margin));
  height = static_cast<int>(std::ceil(max_y + margin));
  check_image_size(width, height, "");
}

// Landmarks taken into the neutral's head frame by the rigid points' similarity.
Landmarks68 stabilised(const Landmarks68& frame, const Landmarks68& neutral) {
  std::vector<Eigen::Vector2d> src, dst;
  for (int i : kRigid) src.push_back(frame[i]), dst.push_back(neutral[i]);
  const Similarity s = fit_similarity(src, dst);
  Landmarks68 out;
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = s(frame[i]);
  return out;
}

// The head's rotation per frame from the landmarks of kHeadPosePoints
// (fapkit/analysis/head_pose.h), their depth the fitted neutral's under them.
std::vector<Eigen::Vector3d> head_from_landmarks(const std::vector<Landmarks68>& frames,
                                                 const Landmarks68& neutral, const FittedFace& face,
                                                 const FaceModel& model) {
  std::vector<const LandmarkFdp*> entries;
  for (const char* name : kHeadPosePoints)
    for (const LandmarkFdp& e : landmark_fdp_map())
      if (e.fdp == name) entries.push_back(&e);
  const auto n = static_cast<Eigen::Index>(entries.size());
  const auto rigid = [&](const Landmarks68& f) {
    Points2 p(n, 2);
    for (Eigen::Index k = 0; k < n; ++k)
      p.row(k) = landmark_fdp_position(f, *entries[static_cast<std::size_t>(k)]).transpose();
    return p;
  };
  HeadPose pose(points_on_mesh(rigid(neutral), face.positions, model.triangles));
  std::vector<Eigen::Vector3d> out;
  out.reserve(frames.size());
  for (const Landmarks68& f : frames) out.push_back(pose(rigid(f)));
  return out;
}

// The head's rotation per frame (the tool's, else read from the landmarks), the fitted
// neutral's depth it turns, and the gaze where the tool gives it.
void head_and_gaze(const Timeline& t, const std::vector<Landmarks68>& points,
                   const Landmarks68& neutral, const FittedFace& face, const FaceModel& model,
                   DynamicModel& m) {
  const LandmarkFrame& first = *t.frames[static_cast<std::size_t>(t.measured[0])];
  if (first.head)
    m.head = interpolate<Eigen::Vector3d>(
        t, [](const LandmarkFrame& f) { return f.head.value_or(Eigen::Vector3d::Zero()); });
  else
    m.head = head_from_landmarks(points, neutral, face, model);
  for (Eigen::Index v = 0; v < face.positions.rows(); ++v) m.depth.push_back(face.positions(v, 2));
  if (first.gaze)
    m.gaze = interpolate<Eigen::Vector2d>(
        t, [](const LandmarkFrame& f) { return f.gaze.value_or(Eigen::Vector2d::Zero()); });
}

// The model's own motion fitted to the pulled points: the FAP values that explain their
// displacements best (least squares over the FAPs some pulled point sees; the others
// take the tool's action units where it gives them, fapkit/face/action_units.h), moving
// every vertex those FAPs drive; then the spring mesh carries what the FAPs leave at the
// pulled points to the rest.
class FapFollower {
 public:
  FapFollower(const FaceModel& model, const Points2& neutral_px, std::vector<Pull> pulls)
      : deformer_(spring_mesh(neutral_px, model), pulls) {
    // The basis in the upright frame encode uses, taken back to pixels: Δpx = F Rᵀ Δup.
    Normalization n = neutral_normalization(flip_y(neutral_px), model);
    n.scale = Eigen::Vector2d::Ones();
    Points2 up = flip_y(neutral_px);
    for (Eigen::Index v = 0; v < up.rows(); ++v)
      up.row(v) = n.apply(up.row(v).transpose()).transpose();
    const FapBasis basis = fap_basis(up, model);
    faps_ = basis.faps;
    const Eigen::Matrix2d to_px = Eigen::Vector2d(1, -1).asDiagonal() * n.rotation.transpose();
    basis_px_ = Eigen::MatrixXd::Zero(2 * up.rows(), static_cast<Eigen::Index>(faps_.size()));
    for (std::size_t r = 0; r < basis.vertices.size(); ++r)
      basis_px_.middleRows(2 * basis.vertices[r], 2) =
          to_px * basis.per_unit.middleRows(2 * static_cast<Eigen::Index>(r), 2);
    pulled_.reserve(pulls.size());
    for (const Pull& p : pulls) pulled_.push_back(p.vertex);
    Eigen::MatrixXd seen_rows(2 * static_cast<Eigen::Index>(pulled_.size()), basis_px_.cols());
    for (std::size_t k = 0; k < pulled_.size(); ++k)
      seen_rows.middleRows(2 * static_cast<Eigen::Index>(k), 2) =
          basis_px_.middleRows(2 * pulled_[k], 2);
    const double largest = seen_rows.colwise().norm().maxCoeff();
    for (Eigen::Index c = 0; c < seen_rows.cols(); ++c)
      (seen_rows.col(c).norm() > 1e-6 * largest ? seen_ : unseen_).push_back(static_cast<int>(c));
    Eigen::MatrixXd a(seen_rows.rows(), static_cast<Eigen::Index>(seen_.size()));
    for (std::size_t c = 0; c < seen_.size(); ++c)
      a.col(static_cast<Eigen::Index>(c)) = seen_rows.col(seen_[c]);
    Eigen::MatrixXd normal = a.transpose() * a;
    normal.diagonal().array() +=
        1e-9 * normal.trace() / std::max(1.0, static_cast<double>(normal.rows()));
    solve_ = normal.ldlt().solve(a.transpose());
  }

  // Every node's displacement (pixels) given the pulled points' (rows in pull order).
  Points2 follow(const Points2& pulled_px, const std::array<double, 17>& action_units) const {
    Eigen::VectorXd b(2 * pulled_px.rows());
    for (Eigen::Index k = 0; k < pulled_px.rows(); ++k)
      b.segment<2>(2 * k) = pulled_px.row(k).transpose();
    const Eigen::VectorXd seen = solve_ * b;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(faps_.size()));
    for (std::size_t c = 0; c < seen_.size(); ++c) x(seen_[c]) = seen(static_cast<Eigen::Index>(c));
    if (!unseen_.empty()) {
      const FapFrame from_aus = action_unit_faps(action_units);
      for (int c : unseen_) x(c) = from_aus.has(faps_[c]) ? from_aus.get(faps_[c]) : 0;
    }
    const Eigen::VectorXd u = basis_px_ * x;
    Points2 out = Eigen::Map<const Points2>(u.data(), u.size() / 2, 2);
    Vertices residual = Vertices::Zero(pulled_px.rows(), 3);
    for (Eigen::Index k = 0; k < pulled_px.rows(); ++k)
      residual.row(k).head<2>() = pulled_px.row(k) - out.row(pulled_[static_cast<std::size_t>(k)]);
    out += deformer_.solve(residual).leftCols(2);
    return out;
  }

 private:
  static SpringMesh spring_mesh(const Points2& neutral_px, const FaceModel& model) {
    Vertices rest = Vertices::Zero(neutral_px.rows(), 3);
    rest.leftCols(2) = neutral_px;
    return SpringMesh(rest, model.triangles);
  }

  Deformer deformer_;
  std::vector<int> faps_, pulled_;
  std::vector<int> seen_, unseen_;  // columns of basis_px_
  Eigen::MatrixXd basis_px_;        // 2N × FAPs: node displacement (pixels) per FAP value
  Eigen::MatrixXd solve_;           // seen FAP values from the pulled displacements
};

}  // namespace

DynamicModel track_from_landmarks(const LandmarkTrack& track, const FaceModel& model,
                                  const std::string& model_spec, const LandmarkImportOptions& o,
                                  FittedFace* neutral_out, LandmarkImportReport* report) {
  const Timeline t = timeline(track, o.min_confidence);
  const std::vector<Landmarks68> points =
      interpolate<Landmarks68>(t, [](const LandmarkFrame& f) { return *f.points; });
  const Landmarks68& neutral = points[static_cast<std::size_t>(t.measured[0])];

  DynamicModel m;
  m.model = model_spec;
  m.fps = track.fps;
  // The size given, else the file's (fapkit landmarks writes it), else a guess.
  const bool given = o.image_width > 0 && o.image_height > 0;
  m.image_width = given ? o.image_width : track.image_width;
  m.image_height = given ? o.image_height : track.image_height;
  if (m.image_width <= 0 || m.image_height <= 0)
    image_size_from(points, m.image_width, m.image_height);
  else
    check_image_size(m.image_width, m.image_height, "--image-size");
  FitSummary fit;
  const LipRest rest = lip_rest(neutral);
  const Landmarks68 neutral_read = lips_at_rest(neutral, rest);
  FittedFace face = fit_face(model, landmarks_to_correspondences(neutral, model, rest),
                             m.image_width, m.image_height, {}, &fit);
  face.model = model_spec;

  // The mapped FDP points pull (each vertex once); the pupils are estimates and follow.
  std::vector<Pull> pulls;
  std::vector<const LandmarkFdp*> pulled_by;
  std::vector<unsigned char> follows(static_cast<std::size_t>(model.vertex_count()), 1);
  for (const LandmarkFdp& e : landmark_fdp_map()) {
    const auto it = model.fdp.find(e.fdp);
    if (e.estimate || it == model.fdp.end()) continue;
    for (int v : it->second)
      if (follows[static_cast<std::size_t>(v)]) {
        follows[static_cast<std::size_t>(v)] = 0;
        pulls.push_back({v});
        pulled_by.push_back(&e);
      }
  }
  for (const Pull& p : pulls) m.measured.push_back(p.vertex);
  std::sort(m.measured.begin(), m.measured.end());
  const Points2 neutral_px = face.positions.leftCols(2);
  const FapFollower follower(model, neutral_px, pulls);
  const std::vector<std::array<double, 17>> action_units =
      interpolate<std::array<double, 17>>(t, [](const LandmarkFrame& f) { return f.action_units; });

  Points2 pulled(static_cast<Eigen::Index>(pulls.size()), 2);
  const std::vector<unsigned char> all_lost(follows.size(), 1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Landmarks68 p =
        lips_at_rest(o.keep_head_motion ? points[i] : stabilised(points[i], neutral), rest);
    for (std::size_t k = 0; k < pulls.size(); ++k)
      pulled.row(static_cast<Eigen::Index>(k)) =
          (landmark_fdp_position(p, *pulled_by[k]) -
           landmark_fdp_position(neutral_read, *pulled_by[k]))
              .transpose();
    m.frames.push_back(Points2(neutral_px + follower.follow(pulled, action_units[i])));
    const bool measured =
        std::binary_search(t.measured.begin(), t.measured.end(), static_cast<int>(i));
    m.lost.push_back(measured ? follows : all_lost);
    if (!measured) m.interpolated.push_back(static_cast<int>(i));
  }
  const LandmarkFrame& first = *t.frames[static_cast<std::size_t>(t.measured[0])];
  head_and_gaze(t, points, neutral, face, model, m);
  if (neutral_out) *neutral_out = face;
  if (report) {
    report->frames = static_cast<int>(m.frames.size());
    report->interpolated = static_cast<int>(m.interpolated.size());
    report->neutral_frame = first.number;
    report->fit_rms_px = fit.final_rms_px;
    report->head_from_landmarks = !first.head;
  }
  return m;
}

}  // namespace fapkit
