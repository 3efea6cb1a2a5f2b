// `fapkit resynth`: how well a stream, played on the person's own fitted face, reproduces
// the video it was made from — the end of the chain video → track → .fap → play, judged
// by landmarks on the pixels.
//
// Each frame of the stream is played on the fitted face (its photo, the video's first
// frame, as texture and background, at the video's size), dlib's 68 landmarks are found on
// the played frame and on the real one, and the two are compared by
// inner_landmark_error (fapkit/vision/landmarks.h): the 51 inner points aligned by a
// similarity, so head pose does not count, median distance / inter-ocular distance. The
// baseline is a still face: the played stream's first frame against every real frame. A
// stream worth having scores well below it.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "fapkit/analysis/track_options.h"
#include "fapkit/base/progress.h"

namespace fapkit::pipeline {

struct ResynthOptions {
  std::string video;   // the real video (or folder of frames) the stream was made from
  std::string face;    // its fitted face (fapkit fit on the first frame)
  std::string fap;     // the stream (.fap/.csv/.json); resampled to the video's rate
  std::string output;  // optional: per-frame errors as CSV (frame, played, still, then by part)
  std::string plot;    // optional PNG: those errors along the video
  std::string sheet;   // optional PNG: real | played pairs, dlib's landmarks drawn on both
  std::string landmark_model = kDefaultLandmarkModel;
  int every = 1;  // compare every N-th frame
};

struct ResynthSummary {
  int frames = 0;        // compared (both streams have them)
  int real_found = 0;    // of them, a face found in the real frame
  int played_found = 0;  // … and in the played frame
  double median = 0;     // over the frames with a face in both
  double still_median = 0;
  double ratio = 0;                            // median / still_median
  std::array<double, 4> part{}, still_part{};  // the medians by face part (kFacePartNames:
                                               // brows, nose, eyes, mouth)
  std::vector<int> frame;                      // per compared frame with both faces
  std::vector<double> played, still;           // its errors
  std::vector<std::array<double, 4>> played_parts, still_parts;  // … by face part
  int bounded_faps = 0;  // (filled by callers that encode: the demo)
  double seconds = 0;
  std::vector<std::string> notes;  // the stream and the video of different lengths
};

ResynthSummary run_resynth(const ResynthOptions& options, const Progress& progress = {});

}  // namespace fapkit::pipeline
