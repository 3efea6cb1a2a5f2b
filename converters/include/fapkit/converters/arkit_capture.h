// Blendshape captures in: Live Link Face CSV and MediaPipe FaceLandmarker results → a FAP
// stream through the ARKit table (fapkit/converters/arkit.h).
//
// Formats, told apart by their content:
//   Live Link Face CSV  `Timecode,BlendShapeCount,EyeBlinkLeft,…,TongueOut,HeadYaw,
//                       HeadPitch,HeadRoll,LeftEyeYaw,…,RightEyeRoll`; columns found by
//                       name. Timecodes `hh:mm:ss:ff.fff` (a frame number and its fraction;
//                       the frame base is the smallest of 24, 25, 30, 50, 60, 100, 120 above
//                       every `ff` seen). A row with BlendShapeCount 0 and nothing after it
//                       is one where the capture lost the face.
//   MediaPipe CSV       one column per camelCase shape name (`_neutral` ignored), and
//                       optionally `timestamp_ms` or `time_s`.
//   MediaPipe JSON      one frame, or an array of frames. A frame is the Tasks API's result
//                       ({"faceBlendshapes": [{"categories": [{"categoryName", "score"}…]}]},
//                       also [[…]] per face), {"people": [[{"name", "score"}…]]}, or the list
//                       of categories itself; "timestampMs" where it has one. A frame with
//                       no face is one where the capture lost it.
// Every shape is required except tongueOut (MediaPipe has none; it stays 0 and is named).
//
// Angles (Live Link Face, radians) become FAPs 48–50 and 23–26 × 1e5 with MPEG-4's signs
// (pitch + down, yaw + to the face's own left, roll + to its own right):
//   FAP 48 = HeadPitch, FAP 49 = −HeadYaw, FAP 50 = HeadRoll,
//   FAP 23 = −LeftEyeYaw, FAP 24 = −RightEyeYaw, FAP 25 = LeftEyePitch, FAP 26 = RightEyePitch.
// The eyes' signs are measured on a real take: LeftEyeYaw follows eyeLookIn − eyeLookOut of
// the left eye (correlation 0.999), so Live Link Face's yaw is + to the face's right, and
// its pitch follows eyeLookDown − eyeLookUp (0.996), + down. The head is taken to use the
// eyes' convention, and its roll + to the face's own right (Unreal's, the app's target);
// the sample take's head angles are all 0 (head tracking was off), so these three are not
// measured.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fapkit/converters/arkit.h"
#include "fapkit/fap/stream.h"

namespace fapkit {

struct ArkitSample {
  std::int64_t line = 0;  // where it is in the file (JSON: the frame's index)
  double time_s = -1;     // from the file; < 0: not timed
  bool face = true;       // false: the capture lost the face here
  ArkitWeights weights{};
  std::optional<Eigen::Vector3d> head;  // FAPs 48, 49, 50 in radians (MPEG-4 signs)
  std::optional<Eigen::Vector4d> eyes;  // FAPs 23, 24, 25, 26 in radians
};

struct ArkitCapture {
  std::string format;         // "Live Link Face CSV", "MediaPipe CSV", "MediaPipe JSON"
  double fps = 0;             // from the timecodes; 0: the file does not say
  std::vector<ArkitSample> samples;
  std::vector<std::string> missing;  // shapes the file has no values for
};

// Throws fapkit::Error naming the file, the line and the column of the first bad value.
ArkitCapture read_arkit_capture(std::string_view text, std::string_view source);

struct ArkitImport {
  FapStream stream;
  std::vector<std::string> notes;  // the summary: rate, repaired rows, shapes not given
};

// One FAP frame per time step at `fps` (0: the capture's, else 30): the table's FAPs from
// the weights, FAPs 48–50 and 23–26 from the angles where the capture has them. Rows
// without the face and time steps no row fills are interpolated from their neighbours
// (held at the ends) and reported; rows that fall on a step another row already filled
// (duplicated timecodes) are dropped and reported. Timecodes that go back are an error.
ArkitImport faps_from_arkit(const ArkitCapture& capture, double fps, std::string_view source);

}  // namespace fapkit
