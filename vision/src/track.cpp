#include "fapkit/vision/track.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <opencv2/videoio.hpp>
#include <optional>

#include "fapkit/analysis/head_pose.h"
#include "fapkit/analysis/statistics.h"
#include "fapkit/base/error.h"
#include "fapkit/base/limits.h"
#include "fapkit/face/deform.h"
#include "fapkit/player/image_io.h"
#include "fapkit/vision/landmarks.h"
#include "track_internal.h"

namespace fs = std::filesystem;

namespace fapkit {

// ---------------------------------------------------------------------------------------
// Tracking

namespace {

// Checks one frame against the first, notes black and duplicated frames.
void check_frame(const FrameSource& frames, const cv::Mat& frame, const cv::Mat& grey,
                 const cv::Mat& prev_grey, TrackSummary& sum) {
  if (frame.size() != prev_grey.size())
    throw Error(frames.current_name() + " is " + std::to_string(frame.cols) + "x" +
                    std::to_string(frame.rows) + ", earlier frames " +
                    std::to_string(prev_grey.cols) + "x" + std::to_string(prev_grey.rows),
                frames.input());
  if (cv::mean(grey)[0] < 4) sum.warnings.push_back(frames.current_name() + ": black frame");
  if (cv::norm(grey, prev_grey, cv::NORM_L1) == 0)
    sum.warnings.push_back(frames.current_name() + ": same as the previous frame (duplicated?)");
}

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

}  // namespace

namespace {

// The robust test: a node whose displacement `d` departs from its well-tracked
// neighbours' median by more than k·MAD (over all such departures) is lost.
void reject_outliers(const std::vector<Eigen::Vector2d>& d,
                     const std::vector<std::vector<int>>& neighbours, const TrackOptions& o,
                     std::vector<unsigned char>& lost) {
  const int n = static_cast<int>(d.size());
  std::vector<double> dev(n, 0);
  std::vector<double> all;
  for (int v = 0; v < n; ++v) {
    if (lost[v]) continue;
    std::vector<double> xs, ys;
    for (int u : neighbours[v])
      if (!lost[u]) xs.push_back(d[u].x()), ys.push_back(d[u].y());
    if (xs.size() < 2) continue;
    dev[v] = (d[v] - Eigen::Vector2d(median_of(xs), median_of(ys))).norm();
    all.push_back(dev[v]);
  }
  const double mad = median_of(all);
  constexpr double kMadToSigma = 1.4826;  // the MAD of a normal distribution is 0.6745 σ
  const double limit = std::max(o.robust_k * kMadToSigma * mad, o.robust_floor_px);
  for (int v = 0; v < n; ++v)
    if (!lost[v] && dev[v] > limit) lost[v] = 1;
}

// The paper's deformation: the well-tracked nodes pull the spring mesh by their
// displacements, and it places the rest. False when every node is lost (`pos` stays).
bool deform_by(const SpringMesh& mesh, const std::vector<Eigen::Vector2d>& d,
               const std::vector<unsigned char>& lost, double weight, Points2& pos) {
  const int n = static_cast<int>(d.size());
  std::vector<Pull> pulls;
  Vertices targets(n, 3);
  for (int v = 0; v < n; ++v) {
    if (lost[v]) continue;
    targets.row(static_cast<Eigen::Index>(pulls.size())) << d[v].x(), d[v].y(), 0;
    pulls.push_back({v, weight});
  }
  if (pulls.empty()) return false;
  const Deformer deformer(mesh, pulls);
  pos += deformer.solve(targets.topRows(static_cast<Eigen::Index>(pulls.size()))).leftCols(2);
  return true;
}

// The paper's tracker: KLT on every node, forward–backward check, robust test, and the
// spring mesh pulled by the well-tracked nodes (or plain KLT without `deform`).
void track_klt(FrameSource& frames, const FaceModel& model, const TrackOptions& o,
               TrackSummary& sum, const Progress& progress, DynamicModel& out, Points2 pos,
               cv::Mat prev_grey, int& index) {
  const int n = model.vertex_count();
  std::vector<cv::Point2f> prev(n), next, back;
  for (int v = 0; v < n; ++v)
    prev[v] = {static_cast<float>(pos(v, 0)), static_cast<float>(pos(v, 1))};
  cv::Mat frame, grey;

  // The spring mesh at the neutral (fitted) configuration; neighbours for the robust test.
  Vertices rest = Vertices::Zero(n, 3);
  rest.leftCols(2) = pos;
  const SpringMesh mesh(rest, model.triangles);
  std::vector<std::vector<int>> neighbours(n);
  for (const auto& e : mesh.edges())
    neighbours[e[0]].push_back(e[1]), neighbours[e[1]].push_back(e[0]);

  const cv::Size win(o.window, o.window);
  std::vector<cv::Mat> prev_pyr, next_pyr;
  cv::buildOpticalFlowPyramid(prev_grey, prev_pyr, win, o.levels);
  const cv::TermCriteria term(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
  double lost_total = 0;
  const int total = frames.count();
  while (frames.next(frame)) {
    ++index;
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    check_frame(frames, frame, grey, prev_grey, sum);
    const auto t0 = Clock::now();
    cv::buildOpticalFlowPyramid(grey, next_pyr, win, o.levels);
    std::vector<unsigned char> status, status_back;
    std::vector<float> err;
    cv::calcOpticalFlowPyrLK(prev_pyr, next_pyr, prev, next, status, err, win, o.levels, term);
    cv::calcOpticalFlowPyrLK(next_pyr, prev_pyr, next, back, status_back, err, win, o.levels, term);

    std::vector<unsigned char> lost(n, 0);
    std::vector<Eigen::Vector2d> d(n);
    for (int v = 0; v < n; ++v) {
      d[v] = {next[v].x - prev[v].x, next[v].y - prev[v].y};
      const double fb = std::hypot(back[v].x - prev[v].x, back[v].y - prev[v].y);
      const bool inside = next[v].x >= 0 && next[v].y >= 0 &&
                          next[v].x < static_cast<float>(grey.cols) &&
                          next[v].y < static_cast<float>(grey.rows);
      lost[v] = !status[v] || !status_back[v] || fb > o.fb_max_px || !inside;
    }
    reject_outliers(d, neighbours, o, lost);
    if (o.deform) {
      if (!deform_by(mesh, d, lost, o.pull_weight, pos))
        sum.warnings.push_back(frames.current_name() +
                               ": every node lost; the face is held where it was");
    } else {
      for (int v = 0; v < n; ++v)
        if (status[v]) pos.row(v) << next[v].x, next[v].y;
    }
    for (int v = 0; v < n; ++v)
      prev[v] = {static_cast<float>(pos(v, 0)), static_cast<float>(pos(v, 1))};
    lost_total += static_cast<double>(std::count(lost.begin(), lost.end(), 1)) / n;
    sum.track_seconds += since(t0);
    out.frames.push_back(pos);
    out.lost.push_back(std::move(lost));
    std::swap(prev_pyr, next_pyr);
    std::swap(prev_grey, grey);
    if (progress) progress(index + 1, total);
  }
  sum.lost_fraction = index > 0 ? lost_total / index : 0;
}

// dlib's landmarks through the frames, for the model-based tracker: the detector where
// anchoring looks (every anchor_every frames, and where the residual degrades), and
// between, the shape predictor refitted in the face's box — the last detection's box
// carried by the landmarks since (its offset and size relative to their bounding box).
// Each frame's landmarks become the landmark term's targets: every FDP point the 68
// landmarks place, not the pupils, which they only estimate. With another tool's track
// (TrackOptions::landmarks) its frame stands in for both the detection and the refit.
class LandmarkFeed {
 public:
  LandmarkFeed(const FaceModel& model, const TrackOptions& o) : model_(model), o_(o) {
    for (const LandmarkFdp& e : landmark_fdp_map())
      if (const auto it = model.fdp.find(e.fdp);
          !e.estimate && it != model.fdp.end() && it->second.size() == 1)
        vertex_[e.fdp] = it->second[0];
    if (o.landmarks) {
      // Another tool's: its first frame number is the video's frame 0.
      for (const LandmarkFrame& f : o.landmarks->frames)
        if (is_confident(f)) given_[f.number - o.landmarks->frames.front().number] = &*f.points;
    } else {
      detector_.emplace(o.landmark_model);
    }
  }
  // The first box: the face on the neutral frame. (Not a measure of the detector's noise:
  // there, the fit may be what is wrong.)
  // Its inner lips are the rest the others' are read against (LipRest).
  void start(const cv::Mat& frame) {
    if (o_.landmark_weight > 0 && detector_) {
      if (const auto lm = detect(frame)) rest_ = lip_rest(*lm);
    } else if (const Landmarks68* lm = given(0)) {
      rest_ = lip_rest(*lm);
    }
    targets_.clear();
  }
  // A frame between detections: the predictor refitted in the box (or the given frame's).
  void refit(const cv::Mat& frame, std::int64_t index, TrackSummary& sum) {
    targets_.clear();
    if (!(o_.landmark_weight > 0)) return;
    if (!detector_) {
      if (const Landmarks68* lm = given(index)) pull_to(*lm);
      return;
    }
    if (!box_) return;
    const auto t0 = Clock::now();
    pull_to(detector_->fit_in(frame, *box_));
    ++sum.refits;
    sum.anchor_seconds += since(t0);
  }
  // A frame the detector looks at; its landmarks, if it finds a face.
  std::optional<Landmarks68> look(const cv::Mat& frame, std::int64_t index, TrackSummary& sum) {
    targets_.clear();
    ++sum.anchor_attempts;
    if (!detector_) {
      const Landmarks68* lm = given(index);
      if (!lm) return std::nullopt;
      if (o_.landmark_weight > 0) pull_to(*lm);
      return *lm;
    }
    const auto t0 = Clock::now();
    const auto lm = detect(frame);
    sum.detect_seconds += since(t0);
    sum.anchor_seconds += since(t0);
    return lm;
  }
  const std::vector<std::pair<int, Eigen::Vector2d>>* targets() const {
    return targets_.empty() ? nullptr : &targets_;
  }
  // The detector's noise as this track measures it: on the frames it detects on, how far
  // its points lie from where the appearance alone puts the face (the median over the
  // points, / inter-ocular distance), averaged over those frames (an RMS; each counts for
  // at most twice the noise so far, so one bad frame does not condemn it). It earns the
  // landmarks their weight: up to TrackOptions::landmark_noise they pull with
  // landmark_weight; a detector that keeps disagreeing — a face it misreads, a drawn one —
  // pulls by (noise / measured)², over a wider basin, and is overruled where it would drag
  // a face the appearance holds (ModelTracker::update).
  void measure(const Points2& alone) {
    if (targets_.empty() || !(iod_ > 0)) return;
    const double m = std::min(disagreement(alone), 2 * noise());
    spread2_ = 0.5 * spread2_ + 0.5 * m * m;
  }
  double noise() const { return std::max(o_.landmark_noise, std::sqrt(spread2_)); }
  double noise_px() const { return noise() * iod_; }
  double trust() const { return std::pow(o_.landmark_noise / noise(), 2); }
  const char* source() const { return detector_ ? "dlib finds" : "the landmark file has"; }

 private:
  double disagreement(const Points2& pos) const {
    std::vector<double> d;
    for (const auto& [v, target] : targets_) d.push_back((pos.row(v).transpose() - target).norm());
    return median_of(d) / iod_;
  }
  static cv::Rect2d points_box(const Landmarks68& lm) {
    cv::Point2d lo(1e18, 1e18), hi(-1e18, -1e18);
    for (const auto& p : lm)
      lo = {std::min(lo.x, p.x()), std::min(lo.y, p.y())},
      hi = {std::max(hi.x, p.x()), std::max(hi.y, p.y())};
    return {lo, hi};
  }
  std::optional<Landmarks68> detect(const cv::Mat& frame) {
    cv::Rect found;
    const auto lm = detector_->detect(frame, &found);
    if (lm) {
      const cv::Rect2d pb = points_box(*lm);
      box_in_points_ = {(found.x - pb.x) / pb.width, (found.y - pb.y) / pb.height,
                        found.width / pb.width, found.height / pb.height};
      box_ = found;
      if (o_.landmark_weight > 0) pull_to(*lm);
    }
    return lm;
  }
  void pull_to(const Landmarks68& lm) {
    for (const Correspondence& c : landmarks_to_correspondences(lm, model_, rest_))
      if (const auto it = vertex_.find(c.fdp); it != vertex_.end())
        targets_.emplace_back(it->second, c.pixel);
    iod_ = interocular(lm);
    const cv::Rect2d pb = points_box(lm);
    box_ = cv::Rect(cv::Point(static_cast<int>(pb.x + box_in_points_[0] * pb.width),
                              static_cast<int>(pb.y + box_in_points_[1] * pb.height)),
                    cv::Size(static_cast<int>(box_in_points_[2] * pb.width),
                             static_cast<int>(box_in_points_[3] * pb.height)));
  }

  const Landmarks68* given(std::int64_t index) const {
    const auto it = given_.find(index);
    return it == given_.end() ? nullptr : it->second;
  }

  const FaceModel& model_;
  const TrackOptions& o_;
  std::optional<LandmarkDetector> detector_;          // dlib's, or
  std::map<std::int64_t, const Landmarks68*> given_;  // another tool's, by video frame
  std::map<std::string, int> vertex_;                 // FDP point → its vertex
  std::optional<cv::Rect> box_;
  cv::Vec4d box_in_points_;  // (x0, y0, w, h) of the box in units of the points' box
  std::vector<std::pair<int, Eigen::Vector2d>> targets_;
  double iod_ = 0;
  LipRest rest_;        // the neutral frame's inner lips
  double spread2_ = 0;  // the measured noise, squared (fractions of the inter-ocular distance)
};

// Anchoring on a detection: the eye corners, nose and mouth corners pulled to it, when it
// is where the tracked face is (its eyes inside the tracked face's box) or the tracked face
// has become implausible (larger than the image); far from it, the tracker starts again
// from the detection. Returns the anchors (none when the detection is elsewhere).
std::vector<std::pair<int, Eigen::Vector2d>> anchor_on(const Landmarks68& lm, const Points2& pos,
                                                       const cv::Mat& frame, const FaceModel& model,
                                                       const TrackOptions& o, ModelTracker& tracker,
                                                       TrackSummary& sum) {
  std::vector<std::pair<int, Eigen::Vector2d>> anchors;
  const Eigen::Vector2d lo = pos.colwise().minCoeff().transpose(),
                        hi = pos.colwise().maxCoeff().transpose();
  const Eigen::Vector2d eyes = (lm[36] + lm[45]) / 2;
  const bool wild = (hi - lo).x() > frame.cols || (hi - lo).y() > frame.rows;
  if (!wild && !((eyes.array() > lo.array()).all() && (eyes.array() < hi.array()).all()))
    return anchors;
  const auto targets = landmarks_to_correspondences(lm, model);
  for (const char* fdp : {"3.7", "3.11", "3.8", "3.12", "9.15", "8.3", "8.4"})
    if (const auto it = model.fdp.find(fdp); it != model.fdp.end() && it->second.size() == 1)
      for (const Correspondence& c : targets)
        if (c.fdp == fdp) anchors.emplace_back(it->second[0], c.pixel);
  double off = 0;
  for (const auto& [v, target] : anchors) off += (pos.row(v).transpose() - target).norm();
  if (!anchors.empty() &&
      off / static_cast<double>(anchors.size()) > o.reinit_distance * interocular(lm)) {
    tracker.reset(anchors);
    ++sum.reinitialised;
  }
  return anchors;
}

// The model-based tracker through the frames after the neutral (`frame`, `prev_grey`).
void track_model(FrameSource& frames, const FaceModel& model, const FittedFace& init,
                 const TrackOptions& o, TrackSummary& sum, const Progress& progress,
                 DynamicModel& out, cv::Mat& frame, cv::Mat& prev_grey) {
  const int n = model.vertex_count();
  out.head.emplace_back(Eigen::Vector3d::Zero());  // the neutral faces the camera
  auto t0 = Clock::now();
  ModelTracker tracker(model, init, prev_grey, o);
  std::unique_ptr<LandmarkFeed> feed;
  if (!o.landmark_model.empty() || o.landmarks) {
    feed = std::make_unique<LandmarkFeed>(model, o);
    feed->start(frame);
  }
  sum.track_seconds += since(t0);
  Points2 pos = out.frames[0];
  cv::Mat grey;
  double residual_total = 0;
  std::vector<double> recent;  // residuals of the last frames, for "degraded"
  bool warned_no_face = false;
  for (int index = 1; frames.next(frame); ++index) {
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    check_frame(frames, frame, grey, prev_grey, sum);
    t0 = Clock::now();
    std::vector<std::pair<int, Eigen::Vector2d>> anchors;
    const bool degraded = !recent.empty() && recent.back() > o.anchor_residual * median_of(recent);
    const bool looked = feed && (index % std::max(1, o.anchor_every) == 0 || degraded);
    if (looked) {
      if (const auto lm = feed->look(frame, index, sum)) {
        anchors = anchor_on(*lm, pos, frame, model, o, tracker, sum);
        if (!anchors.empty()) out.anchored.push_back(index);
      } else if (!warned_no_face) {
        warned_no_face = true;
        sum.warnings.push_back(
            frames.current_name() + ": " + feed->source() +
            " no face here; tracking goes on without anchoring where it finds none");
      }
    } else if (feed) {
      feed->refit(frame, index, sum);
    }
    double residual = 0;
    bool lost = false, overruled = false;
    std::optional<Points2> alone;
    pos = tracker.update(grey, &residual, &lost, anchors.empty() ? nullptr : &anchors,
                         feed ? feed->targets() : nullptr, feed ? feed->noise_px() : 0,
                         feed ? feed->trust() : 1, &overruled, looked ? &alone : nullptr);
    if (feed && alone) feed->measure(*alone);
    sum.overruled += overruled;
    sum.track_seconds += since(t0);
    if (lost)
      sum.warnings.push_back(frames.current_name() + ": the face is not seen; held where it was");
    if (!lost) {
      residual_total += residual;
      recent.push_back(residual);
      if (recent.size() > 50) recent.erase(recent.begin());
    }
    out.frames.push_back(pos);
    out.lost.emplace_back(n, lost ? 1 : 0);
    out.head.push_back(tracker.head());
    std::swap(prev_grey, grey);
    if (progress) progress(index + 1, frames.count());
  }
  if (feed) sum.landmark_noise = feed->noise();
  // Over the frames the face was seen in: a lost frame has no residual (counting it as 0
  // made a track look better the more frames it lost).
  const auto seen = std::count_if(out.lost.begin() + 1, out.lost.end(),
                                  [](const auto& l) { return l.empty() || !l[0]; });
  sum.mean_residual = seen > 0 ? residual_total / static_cast<double>(seen) : 0;
}

}  // namespace

void check_fitted_on(const cv::Mat& first, const FittedFace& face, const std::string& input) {
  if (first.cols != face.image_width || first.rows != face.image_height)
    throw Error("the video is " + std::to_string(first.cols) + "x" + std::to_string(first.rows) +
                    ", the face was fitted on a " + std::to_string(face.image_width) + "x" +
                    std::to_string(face.image_height) + " photo",
                input);
}

DynamicModel track(FrameSource& frames, const FaceModel& model, const FittedFace& init,
                   const TrackOptions& o, TrackSummary* summary, const Progress& progress) {
  check_matches(init, model, init.origin());
  const int n = model.vertex_count();
  DynamicModel out;
  out.model = init.model;
  out.fps = frames.fps();
  out.image_width = init.image_width;
  out.image_height = init.image_height;
  TrackSummary local;
  TrackSummary& sum = summary ? *summary : local;
  sum = {};

  cv::Mat frame, prev_grey;
  if (!frames.next(frame)) throw Error("the video has no frames", frames.input());
  check_fitted_on(frame, init, frames.input());
  if (o.landmarks && o.landmarks->image_width > 0 &&
      (o.landmarks->image_width != frame.cols || o.landmarks->image_height != frame.rows))
    throw Error("the video is " + std::to_string(frame.cols) + "x" + std::to_string(frame.rows) +
                    ", the landmarks were found on a " + std::to_string(o.landmarks->image_width) +
                    "x" + std::to_string(o.landmarks->image_height) + " one",
                frames.input());
  cv::cvtColor(frame, prev_grey, cv::COLOR_BGR2GRAY);
  Points2 pos = init.positions.leftCols(2);
  out.frames.push_back(pos);
  out.lost.emplace_back(n, 0);
  // The fitted neutral's depth, which the head's angles turn (encode poses it).
  for (int v = 0; v < n; ++v) out.depth.push_back(init.positions(v, 2));
  int index = 0;

  if (o.method == TrackMethod::Model) {
    track_model(frames, model, init, o, sum, progress, out, frame, prev_grey);
    // With landmarks in the objective, the eye corners and the nose are where the detector
    // puts them, and the head is read from them as `import` reads a tool's landmarks
    // (fapkit/analysis/head_pose.h). The tracker's own pose is solved with the FAPs and
    // trades against them: on cap12_edit's frames 562–590 it turns to 18° where the nose
    // and eye corners say 5°, and nose-bend and one-sided lid and lip FAPs make up the
    // rest. Read from the nodes, the stream played back on the person's face (resynth)
    // goes from 0.01105 to 0.01084 there. Without landmarks the nodes are only as good as
    // the appearance fit, and the tracker's pose does better (TrackHeadPose's worst
    // expression FAP: 14 against 16 read from the nodes; on flat triangles, 20 against 22).
    if (!o.landmark_model.empty() || o.landmarks)
      if (auto head = head_from_nodes(out.frames, init.positions, model); !head.empty())
        out.head = std::move(head);
  } else {
    track_klt(frames, model, o, sum, progress, out, pos, prev_grey, index);
    // Points, not a pose: the head's rotation read from the eye corners and the nose.
    out.head = head_from_nodes(out.frames, init.positions, model);
  }
  sum.frames = static_cast<int>(out.frames.size());
  sum.warnings.insert(sum.warnings.begin(), frames.warnings().begin(), frames.warnings().end());
  if (sum.frames == 1)
    sum.warnings.push_back(frames.input() +
                           ": one frame only, so nothing moves (a photo? track follows a face "
                           "through a video or a folder of frames)");
  return out;
}

std::vector<double> tracking_error(const DynamicModel& tracked, const DynamicModel& truth) {
  if (tracked.node_count() != truth.node_count())
    throw Error("tracked model has " + std::to_string(tracked.node_count()) +
                " nodes, the ground truth " + std::to_string(truth.node_count()));
  std::vector<double> e;
  const std::size_t frames = std::min(tracked.frames.size(), truth.frames.size());
  for (std::size_t f = 0; f < frames; ++f) {
    // Eq. (1): ε = (1/N) Σ_i ‖x_i^m − x_i‖.
    e.push_back((tracked.frames[f] - truth.frames[f]).rowwise().norm().mean());
  }
  return e;
}

}  // namespace fapkit
