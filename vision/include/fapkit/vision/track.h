// Tracking a fitted face through a video.
//
// Default (TrackMethod::Model): analysis by synthesis. Per frame, the head's pose (a 3-D
// rotation, scale and shift under an orthographic camera) and the fitted face's FAP values
// are estimated by aligning the frame with the neutral appearance (frame 0 seen through
// the mesh), by Gauss–Newton with robust weights, coarse to fine; the nodes follow from
// the FAPs, so `encode` of such a track returns them. See track_model.cpp.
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
#include "fapkit/analysis/track_options.h"
#include "fapkit/base/progress.h"

namespace fapkit {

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
  // name ("frame_10" after "frame_9"), and gaps in the numbering (dropped frames); and,
  // once next() has returned false, a video that ended before the frame count its
  // header declares.
  const std::vector<std::string>& warnings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double fps_ = 25;
  int count_ = -1;
};

// Throws fapkit::Error naming `input` unless `first` (a video's first frame) has the size
// of the photo `face` was fitted on.
void check_fitted_on(const cv::Mat& first, const FittedFace& face, const std::string& input);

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
