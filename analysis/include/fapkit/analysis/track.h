// Tracking a fitted face through a video.
//
// Default (TrackMethod::Model): analysis by synthesis. Per frame, a 2-D head pose
// (similarity + small yaw and pitch) and the fitted face's FAP values are estimated by
// aligning the frame with the neutral appearance (frame 0 seen through the mesh), by
// Gauss–Newton with robust weights, coarse to fine; the nodes follow from the FAPs, so
// `encode` of such a track returns them. See track_model.cpp.
//
// TrackMethod::Klt, the paper's §3: pyramidal KLT on every node, a forward–backward
// check and a robust test on the displacements mark lost nodes, and the spring mesh,
// pulled by the well-tracked nodes, places every node in each frame (`deform` false:
// plain KLT, the paper's baseline).
#pragma once

#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "fapkit/analysis/dynamic_model.h"
#include "fapkit/analysis/fitted_face.h"

namespace fapkit {

enum class TrackMethod { Model, Klt };

struct TrackOptions {
  TrackMethod method = TrackMethod::Model;
  // Model-based tracker.
  int iterations = 5;  // Gauss–Newton iterations per pyramid level (at most)
  double converged_px =
      0.01;               // stop when no vertex moves further in an iteration (pixels of the level)
  double velocity = 1.0;  // share of the last frame's motion each frame starts from
  int search_margin = 32;     // pixels around the last frame's face searched in the next
  int sample_step = 2;        // template pixels sampled every this many pixels
  double min_gradient = 1.0;  // template samples flatter than this (grey levels/px) are skipped
  double tukey_c = 4.685;     // Tukey biweight cut-off in robust standard deviations
  double lip_weight =
      1.0;                // pull of the inner lips to the mouth opening's edges (× mean curvature)
  double lip_dark = 0.6;  // the opening is darker than this share of the lips' shade
  // Anchoring (model-based): dlib's 68 landmarks detected every `anchor_every` frames, and
  // whenever the residual exceeds `anchor_residual` × its running median, pull the face
  // (eye corners, nose, mouth corners) to them. Empty model path: no anchoring.
  std::string landmark_model;
  int anchor_every = 30;
  double anchor_residual = 1.5;
  double anchor_weight = 0.5;    // × mean curvature per vertex coordinate
  double reinit_distance = 0.2;  // anchor points further off than this × inter-ocular: start again
  double lost_residual = 25;     // RMS residual (grey levels) above which the face is not seen
  double prior = 1e-3;           // weak pull of the FAP values towards 0 (× their own curvature)
  // KLT (+ deformation).
  bool deform = true;       // false: plain KLT, the paper's comparison baseline
  int window = 21;          // KLT window (pixels)
  int levels = 3;           // pyramid levels above the base
  double fb_max_px = 1.0;   // forward–backward error above this: lost
  double robust_k = 3.0;    // displacement further than k·MAD from the median: lost
  double pull_weight = 20;  // soft pull of well-tracked nodes (× the mean spring)
};

struct TrackSummary {
  int frames = 0;
  double lost_fraction = 0;           // KLT: mean share of nodes lost per frame
  double mean_residual = 0;           // model: mean robust RMS intensity residual (grey levels)
  double track_seconds = 0;           // time spent tracking, decoding excluded (anchoring included)
  double anchor_seconds = 0;          // of which landmark detection
  int anchor_attempts = 0;            // frames where landmarks were looked for
  int reinitialised = 0;              // anchorings that found the face lost and started again
  std::vector<std::string> warnings;  // black, duplicated, … frames
};

// Frames from a video file or a folder of images (sorted by name). Throws fapkit::Error
// naming the input when it cannot be read.
class FrameSource {
 public:
  explicit FrameSource(const std::string& input);
  ~FrameSource();
  // The next frame (8-bit BGR) or false at the end.
  bool next(cv::Mat& frame);
  double fps() const { return fps_; }
  const std::string& input() const;     // the video or folder, as given
  int count() const { return count_; }  // -1 when unknown
  // Name of the frame last returned (file name, or "frame N").
  std::string current_name() const;
  // What the folder's file names say: frames sorted by their number rather than by
  // name ("frame_10" after "frame_9"), and gaps in the numbering (dropped frames).
  const std::vector<std::string>& warnings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double fps_ = 25;
  int count_ = -1;
};

using Progress = std::function<void(int, int)>;

// Tracks the fitted face through the frames; the first frame is the neutral photo the
// face was fitted on.
DynamicModel track(FrameSource& frames, const FaceModel& model, const FittedFace& init,
                   const TrackOptions& options = {}, TrackSummary* summary = nullptr,
                   const Progress& progress = {});

// Paper eq. (1): mean node distance to the ground truth, per frame (pixels).
std::vector<double> tracking_error(const DynamicModel& tracked, const DynamicModel& truth);

// A line plot (PNG-ready image) of several series against frame index, like Fig. 3.
cv::Mat plot_series(const std::vector<std::vector<double>>& series,
                    const std::vector<std::string>& labels, const std::string& title,
                    const std::string& y_label, cv::Size size = {640, 400});

}  // namespace fapkit
