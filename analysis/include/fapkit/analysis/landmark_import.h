// Another tool's landmark track (fapkit/face/landmark_track.h) as a dynamic model of a
// fitted face, so that everything after tracking — encode, clone, apply, play, export,
// analyze — works on it as on fapkit's own tracks.
//
//  1. The first confident frame (success, confidence ≥ min_confidence) fits the model
//     (correspondences.h: the landmarks mapped onto FDP points, the similarity, the
//     spring mesh). It is the track's neutral, frame 0.
//  2. Each frame's landmarks are taken into the neutral's head frame — the similarity of
//     the rigid points (nose bridge 27, 28; eye corners 36, 39, 42, 45) onto the neutral's
//     — so that head translation, scale and roll do not read as expression (the head's
//     rotation is carried by FAPs 48–50: the tool's pose where it gives one, else the
//     pose of the nose and eye corners on the fitted face, fapkit/analysis/head_pose.h).
//  3. The model follows them through the spring mesh: the mapped FDP points (not the
//     pupil estimates) pull, the other nodes follow — the same deformation as fitting
//     and tracking (fapkit/face/deform.h), factorised once.
//  4. Frames the tool did not find the face in, or found it with low confidence, and
//     frame numbers it skipped, are placed by linear interpolation between the
//     measured frames (held at the ends), flagged in DynamicModel::interpolated with all
//     their nodes lost. Head pose and gaze are interpolated the same way.
#pragma once

#include <string>

#include "fapkit/analysis/dynamic_model.h"
#include "fapkit/analysis/fitted_face.h"
#include "fapkit/face/landmark_track.h"

namespace fapkit {

struct LandmarkImportOptions {
  double min_confidence = kMinLandmarkConfidence;  // below: interpolated
  // The video's size in pixels; 0: the landmark file's (fapkit landmarks writes it),
  // else the landmarks' extent with a margin.
  int image_width = 0, image_height = 0;
  bool keep_head_motion = false;  // true: skip step 2 (positions stay in the image)
};

struct LandmarkImportReport {
  int frames = 0;                    // in the track (first to last frame number)
  int interpolated = 0;              // of them
  std::int64_t neutral_frame = 0;    // the tool's number of the frame fitted
  double fit_rms_px = 0;             // the fit's residual at the landmarks
  bool head_from_landmarks = false;  // the tool gave no pose: estimated from the landmarks
};

// `model_spec` is stored in the track and the fitted face. `neutral`, when given, receives
// the fitted face. Throws fapkit::Error when no frame is confident enough.
DynamicModel track_from_landmarks(const LandmarkTrack& track, const FaceModel& model,
                                  const std::string& model_spec,
                                  const LandmarkImportOptions& options = {},
                                  FittedFace* neutral = nullptr,
                                  LandmarkImportReport* report = nullptr);

}  // namespace fapkit
