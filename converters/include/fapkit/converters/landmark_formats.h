// Landmark tracks other tools write (fapkit/face/landmark_track.h), read and written.
//
// OpenFace 2.0 CSV (FeatureExtraction, FaceLandmarkVidMulti): a header row, then one row
// per frame and face. Columns are found by name; names and values may carry a leading
// space (OpenFace writes ", "). Read: `frame`, `face_id` (absent: one face), `timestamp`,
// `confidence`, `success`, `x_0 … x_67`, `y_0 … y_67` (pixels), and where present
// `pose_Rx, pose_Ry, pose_Rz`, `gaze_angle_x, gaze_angle_y` (radians) and `AU01_r … AU45_r`
// (0–5). OpenFace's camera frame is x right, y down, z away from the camera; its pose is
// the head's rotation in that frame (pitch Rx, yaw Ry, roll Rz), its gaze angles the mean
// gaze direction's (x: + to the camera's right, y: + down). In MPEG-4's sense (FAPs 48–50:
// pitch + down, yaw + to the face's own left, roll + to its own right; FAPs 23–26: + left,
// + down) that is
//     head = (Rx, −Ry, −Rz),   gaze = (gaze_angle_x, gaze_angle_y).
//
// 68-point CSV: a header `frame,x0,y0,x1,y1,…,x67,y67`, one row per frame.
// 68-point JSON, what `fapkit landmarks` writes: {"format": "fapkit.landmarks", "version": 1,
// "fps": 25, "image_size": [width, height], "frames": [{"frame": n, "points": [[x, y] × 68]},
// …]}, frames without a face left out. The array of frames alone is read too (fapkit
// before 2026-12-24 wrote that), with no fps or size: 25 and unknown.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "fapkit/face/landmark_track.h"

namespace fapkit {

// `face_id` < 0: the file must hold one face (several: an error listing them).
// `require_landmarks`: false reads files with AU columns only (convert --from-au).
LandmarkTrack read_openface_csv(std::string_view text, std::string_view source, int face_id = -1,
                                bool require_landmarks = true);

LandmarkTrack read_landmarks_csv(std::string_view text, std::string_view source);
LandmarkTrack read_landmarks_json(std::string_view text, std::string_view source);
// .json → read_landmarks_json, otherwise read_landmarks_csv.
LandmarkTrack read_landmarks_file(const std::filesystem::path& path);

std::string write_landmarks_json(const LandmarkTrack& track);

// OpenFace 2.0's column layout. `full`: every column FeatureExtraction writes, in its order
// (the ones the track has no value for are 0: eye landmarks, 3-D points, shape
// parameters, AU presence); otherwise frame, face_id, timestamp, confidence, success and
// the columns the track has values for.
std::string write_openface_csv(const LandmarkTrack& track, bool full = false);

}  // namespace fapkit
