// The tracker's options and what it reports (fapkit/vision/track.h tracks), in a header
// without the image library, so that code that only sets options or reads results (the
// pipeline's headers, the CLI) needs none.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "fapkit/face/landmark_track.h"

namespace fapkit {

// Where libdlib-data installs the predictor.
inline constexpr const char* kDefaultLandmarkModel =
    "/usr/share/dlib/shape_predictor_68_face_landmarks.dat";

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
  // The face between the mesh's vertices: the smooth surface the player draws (the
  // butterfly-refined face of fapkit/face/head.h, interpolating every vertex), or the flat
  // triangles, for frames drawn from the control mesh as it is (`fapkit synth`, `play
  // --control-mesh`). A face curves between the vertices, by a few pixels at the lids, the
  // nose and the lips; a flat triangle's texture, turned, lands where that curve does not.
  // Measured smooth against flat: TrackHeadPose's worst expression FAP 14 against 20;
  // franck from 8 clicks, the worst 600-frame block 1.22 against 1.27 × the first.
  bool smooth_surface = true;
  // Anchoring (model-based): dlib's 68 landmarks detected every `anchor_every` frames, and
  // whenever the residual exceeds `anchor_residual` × its running median, pull the face
  // (eye corners, nose, mouth corners) to them. Empty model path: no anchoring.
  std::string landmark_model;
  int anchor_every = 30;
  double anchor_residual = 1.5;
  double anchor_weight = 0.5;    // × mean curvature per vertex coordinate
  double reinit_distance = 0.2;  // anchor points further off than this × inter-ocular: start again
  // With a landmark model, every frame also has the landmarks in its objective: the shape
  // predictor refits in the tracked face's box (a full detection every `anchor_every`
  // frames), and each FDP point it places pulls its vertex with `landmark_weight` (×
  // mean curvature per vertex coordinate), robustly: a point further off than
  // `landmark_noise` × inter-ocular distance (the detector's noise) loses weight as
  // 1 / (1 + (r / noise)²), so a bad detection cannot pull the face off, and a bad
  // appearance fit cannot leave the landmarks. 0: landmarks only when anchoring.
  // The noise is measured along the track (each detection against where the appearance
  // alone puts the face; fapkit/vision/src/track.cpp) and never taken below
  // `landmark_noise`. dlib measures 0.016–0.020 on the three real clips of
  // scripts/fetch-real-media.sh; a floor of 0.03 beat 0.05 on every one of them, judged by
  // dlib on the stream played back (resynth: cap13_edit2 0.01146 → 0.01135, cap12_edit
  // 0.01122 → 0.01104, franck 0.01297 → 0.01282) and by face-api against the track (0.0273
  // → 0.0272, 0.0275, 0.0285 unchanged); 0.02 was worse than both (cap12_edit 0.01117).
  double landmark_weight = 20;
  double landmark_noise = 0.03;
  // Another tool's landmarks instead of dlib's (a 68-point track, fapkit/face/
  // landmark_track.h): the file's first frame number is the video's frame 0. Its frames
  // are anchored on and pulled to as dlib's detections would be; frames that are not
  // is_confident (landmark_track.h) have none.
  std::shared_ptr<const LandmarkTrack> landmarks;
  double lost_residual = 25;  // RMS residual (grey levels) above which the face is not seen
  double prior = 3e-4;        // weak pull of the FAP values towards 0 (× their own curvature)
  // Pull of the inner lip corners' FAPs (6, 7, 12, 13) to the outer corners' (53, 54, 59,
  // 60), on their difference in FAP units (× their curvature): where the lips meet, the
  // two corners move together unless the image says otherwise. 0: independent.
  double lip_coupling = 0.3;
  // The same pull between the two eyes' lids (FAPs 19 and 20, 21 and 22), × the less seen
  // lid's curvature, so that a wink, seen on one eye only, is not held shut. 0: independent.
  double lid_coupling = 1.0;
  // Freedom beyond the FAP fields: after them, every vertex may move by a small offset
  // of its own (fapkit/vision/src/track_model_impl.h), kept smooth by a membrane of
  // `local_stiffness` (× mean curvature) over the mesh's edges and steady by a pull of
  // `local_temporal` to the last frame's. 0 iterations: the FAP fields alone.
  int local_iterations = 3;
  double local_stiffness = 0.05;
  double local_temporal = 5;  // pull of each offset to its last frame's (× mean curvature)
  // KLT (+ deformation).
  bool deform = true;            // false: plain KLT, the paper's comparison baseline
  int window = 21;               // KLT window (pixels)
  int levels = 3;                // pyramid levels above the base
  double fb_max_px = 1.0;        // forward–backward error above this: lost
  double robust_k = 3.0;         // displacement further than k·MAD from the median: lost
  double robust_floor_px = 1.5;  // … and never for less than this (when the MAD is ~0)
  double pull_weight = 20;       // soft pull of well-tracked nodes (× the mean spring)
};

struct TrackSummary {
  int frames = 0;
  double lost_fraction = 0;   // KLT: mean share of nodes lost per frame
  double mean_residual = 0;   // model: mean robust RMS intensity residual (grey levels)
                              // over the frames the face was seen in
  double track_seconds = 0;   // time spent tracking, decoding excluded (anchoring included)
  double anchor_seconds = 0;  // of which landmarks: dlib's detector and refits
  int anchor_attempts = 0;    // frames where the detector looked for the face
  double detect_seconds = 0;  // of anchor_seconds, the detector's
  int refits = 0;             // frames where the shape predictor refitted in the box
  int reinitialised = 0;      // anchorings that found the face lost and started again
  int overruled = 0;          // frames the landmarks would have dragged: solved on the
                              // appearance alone
  double landmark_noise = 0;  // the landmarks' noise as measured at the end
                              // (/ inter-ocular distance; TrackOptions::landmark_noise at least)
  std::vector<std::string> warnings;  // black, duplicated, … frames
};

// A track against dlib's per-frame detections (compare_with_landmarks in landmarks.h): the
// mean distance of the eye corners, nose and lip corners / the inter-ocular distance.
struct LandmarkAgreement {
  std::vector<int> frames;    // frames compared (the detector found a face; not anchored)
  std::vector<double> error;  // per compared frame
  double median = 0;
  double above_010 = 0;               // share of compared frames with error > 0.10
  std::vector<double> block_medians;  // median per block of `block` frames along the video
  int no_face = 0;                    // frames looked at where the detector found none
};

}  // namespace fapkit
