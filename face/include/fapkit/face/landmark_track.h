// A face tracked by another tool: per frame the 68 iBUG landmarks, and where the tool
// gives them the head pose, the gaze and FACS action-unit intensities (OpenFace 2.0 gives
// all four; dlib, face-api and MediaPipe's 68-point layout give the landmarks).
//
// The 68 points are in the iBUG order (0–16 jaw from the image's left, 17–21 and 22–26
// the brows, 27–35 the nose, 36–41 and 42–47 the eyes, 48–59 the outer lips, 60–67 the
// inner lips), in pixels, y down. `landmark_fdp_map` maps them onto MPEG-4 FDP points
// (the face's own left is the image's right):
//   eye corners   3.12 ← 36, 3.8 ← 39, 3.11 ← 42, 3.7 ← 45
//   eyelids       3.2 ← mean 37 38, 3.4 ← mean 40 41 (right eye, upper and lower lid
//                 margins), 3.1 ← mean 43 44, 3.3 ← mean 46 47 (left eye)
//   pupils        3.6 ← mean 36–41, 3.5 ← mean 42–47 (estimates: the 68 points have no
//                 pupil; used to place the face, not to follow it)
//   brows         4.6 ← 17, 4.4 ← 19, 4.2 ← 21, 4.1 ← 22, 4.3 ← 24, 4.5 ← 26
//   nose          9.3 ← 30, 9.2 ← 31, 9.15 ← 33, 9.1 ← 35
//   outer lips    8.4 ← 48, 8.9 ← 50, 8.1 ← 51, 8.10 ← 52, 8.3 ← 54, 8.7 ← 56,
//                 8.2 ← 57, 8.8 ← 58 (corners, Cupid's bow, midpoints)
//   inner lips    2.5 ← 60, 2.7 ← 61, 2.2 ← 62, 2.6 ← 63, 2.4 ← 64, 2.8 ← 65,
//                 2.3 ← 66, 2.9 ← 67
//   chin          2.1 ← 8, 2.12 ← 6, 2.11 ← 10
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace fapkit {

using Landmarks68 = std::array<Eigen::Vector2d, 68>;

// The inner parts of the 68 points: brows 17–26, nose 27–35, eyes 36–47, mouth 48–67
// (kFacePartStart[k] up to kFacePartStart[k + 1]).
inline constexpr std::array<const char*, 4> kFacePartNames = {"brows", "nose", "eyes", "mouth"};
inline constexpr std::array<int, 5> kFacePartStart = {17, 27, 36, 48, 68};

// The action units OpenFace 2.0 estimates intensities (0–5) of, in its column order
// (AU01_r … AU45_r).
inline constexpr std::array<int, 17> kOpenFaceActionUnits = {1,  2,  4,  5,  6,  7,  9,  10, 12,
                                                             14, 15, 17, 20, 23, 25, 26, 45};

struct LandmarkFrame {
  std::int64_t number = 0;  // the tool's frame number
  double time_s = 0;
  double confidence = 1;  // the tool's, in [0, 1]
  bool success = true;    // the tool found the face
  std::optional<Landmarks68> points;
  // Head rotation and gaze in MPEG-4's sense, radians: pitch (+ down), yaw (+ to the
  // face's own left), roll (+ to its own right) — FAPs 48–50 × 1e-5; gaze yaw (+ left)
  // and pitch (+ down) — FAPs 23/24 and 25/26 × 1e-5.
  std::optional<Eigen::Vector3d> head;
  std::optional<Eigen::Vector2d> gaze;
  // Intensities 0–5 in kOpenFaceActionUnits order; NaN where the file has no column.
  std::array<double, 17> action_units;
  LandmarkFrame() { action_units.fill(std::numeric_limits<double>::quiet_NaN()); }
};

// A frame to trust: the tool found the face (success), with its 68 points, at a confidence
// of at least `min_confidence` (OpenFace's own threshold, 0.75, by default).
inline constexpr double kMinLandmarkConfidence = 0.75;
inline bool is_confident(const LandmarkFrame& f, double min_confidence = kMinLandmarkConfidence) {
  return f.points && f.success && f.confidence >= min_confidence;
}

struct LandmarkTrack {
  double fps = 25;
  // The video's size in pixels when the file says it (`fapkit landmarks` writes it);
  // 0 × 0 when it does not (OpenFace's CSV, a 68-point CSV).
  int image_width = 0, image_height = 0;
  std::vector<LandmarkFrame> frames;
};

// (FDP point, the iBUG indices whose mean it is), the mapping above.
struct LandmarkFdp {
  std::string fdp;
  std::vector<int> landmarks;
  bool estimate = false;  // a derived point (the pupils): placed, not followed
};
const std::vector<LandmarkFdp>& landmark_fdp_map();

// The FDP point's position from the landmarks (the mean of its indices).
Eigen::Vector2d landmark_fdp_position(const Landmarks68& points, const LandmarkFdp& entry);

// The inter-ocular distance (outer eye corners 36–45), the unit landmark errors are given in.
double interocular(const Landmarks68& points);

// Shut lips, as a detector reads them: dlib puts the facing inner-lip points (61–67, 62–66,
// 63–65) of closed lips 0.013–0.03 of the inter-ocular distance apart (cap12_edit,
// cap13_edit2, franck). A face fitted with that gap shows its teeth through it, and one
// tracked with it opens its lips where the person's are shut. So the inner lips are read
// relative to the neutral's: `LipRest` holds the neutral's gap per facing pair (signed,
// + apart, along the face's down direction, / inter-ocular distance), and `lips_at_rest`
// takes that gap off a frame's — a gap up to the rest's reads as shut, a wider one as
// that much less open, lips pressed past each other (a synthetic face's) stay so.
// A neutral counts as shut up to kShutLipsGap; a wider one is an open mouth, kept open.
inline constexpr double kShutLipsGap = 0.05;
struct LipRest {
  std::array<double, 3> gap{};  // pairs 61–67, 62–66, 63–65; zeros: read as detected
};
// The neutral's rest: its own gaps if its lips count as shut, else zeros.
LipRest lip_rest(const Landmarks68& neutral);
// The landmarks with the inner lips read relative to `rest` (the identity for zeros).
Landmarks68 lips_at_rest(const Landmarks68& points, const LipRest& rest);

}  // namespace fapkit
