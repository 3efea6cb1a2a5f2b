// FACS action units ↔ MPEG-4 FAPs, for trackers that estimate AU intensities (OpenFace
// 2.0's AU01_r … AU45_r, 0–5).
//
// A documented mapping, not a standard one. Which FAPs each AU moves, and in which
// direction, follows the appearance changes FACS describes for the AU (Ekman & Friesen,
// 1978) and the AU–FAP correspondences used for MPEG-4 expression synthesis by Raouzaiou,
// Tsapatsoulis, Karpouzis & Kollias, "Parameterized facial expression synthesis based on
// MPEG-4", EURASIP JASP 2002. A FAP moves linearly with the intensity, and at intensity 5
// (FACS's E, "maximum"; OpenFace's top) it reaches `at5`, in its FAPU: the feature's
// largest displacement in a maximal action, the millimetres fap/human_range.h sets out
// (MNS0 20 mm, ENS0 40 mm, MW0 50 mm, IRISD0 11 mm, ES0 63 mm), so that a full AU moves a
// face as far as a face moves. Lip corners rise 12 mm (AU 12: 600 MNS) or fall 10 mm
// (AU 15), the upper lip rises 8 mm (AU 10), the lips widen 15 mm each (AU 20), the jaw
// drops 18 mm without stretching the mouth (AU 26; AU 27 would go further), the brows rise
// 12 mm (AU 1, 2) and fall 8 mm (AU 4), the upper lid lifts 5 mm (AU 5), the cheek rises
// 10 mm and pushes the lower lid up 3 mm (AU 6). AU 9 wrinkles the nose and lifts the upper
// lip; it leaves the brows to AU 4 (with an inner-brow drop of 80 ENS, face-api's classifier
// read our disgust as anger). FAPs moved by several AUs add up. The table:
//
//   AU  name                  FAP (value at intensity 5)
//   1   inner brow raiser     31 +300, 32 +300
//   2   outer brow raiser     35 +300, 36 +300, 33 +150, 34 +150
//   4   brow lowerer          31 −200, 32 −200, 33 −150, 34 −150, 37 +150, 38 +150
//   5   upper lid raiser      19 −450, 20 −450
//   6   cheek raiser          41 +250, 42 +250, 21 +300, 22 +300
//   7   lid tightener         21 +250, 22 +250
//   9   nose wrinkler         63 +150, 61 +100, 62 +100, 4 −100, 51 −100
//   10  upper lip raiser      4 −400, 51 −400, 8 −300, 9 −300, 55 −300, 56 −300
//   12  lip corner puller     12 +600, 13 +600, 59 +600, 60 +600, 53 +250, 54 +250, 6 +200,
//                             7 +200
//   14  dimpler               6 +100, 7 +100
//   15  lip corner depressor  12 −500, 13 −500, 59 −500, 60 −500
//   17  chin raiser           18 +250, 5 +300
//   20  lip stretcher         6 +300, 7 +300, 53 +300, 54 +300
//   23  lip tightener         4 +100, 5 +100
//   25  lips part             4 −100, 5 −250
//   26  jaw drop              3 +900
//   45  blink                 19 +1000, 20 +1000, 21 +100, 22 +100
//
// FAP → AU inverts the table where it can: per frame, the intensities in 0–5 whose FAPs
// come closest to the frame's (non-negative least squares over the FAPs the table uses).
#pragma once

#include <string_view>
#include <vector>

#include "fapkit/face/landmark_track.h"
#include "fapkit/fap/stream.h"

namespace fapkit {

struct AuFap {
  int fap;
  double at5;  // the FAP's value at intensity 5
};

struct ActionUnit {
  int au;
  std::string_view name;
  std::vector<AuFap> faps;
};

// The 17 AUs of kOpenFaceActionUnits, in that order.
const std::vector<ActionUnit>& action_unit_table();

// The table as text (the header comment's layout).
std::string action_unit_table_text();

// The FAP values of one frame's intensities (kOpenFaceActionUnits order; NaN: absent, 0),
// every FAP the table uses masked.
FapFrame action_unit_faps(const std::array<double, 17>& intensities);

// One FAP frame per track frame, at the track's fps; the FAPs the table uses are masked
// in every frame. Frames without AU values are an error.
FapStream faps_from_action_units(const LandmarkTrack& track, std::string_view source = "");

// AU intensities per FAP frame (frame numbers and times from the stream's fps).
LandmarkTrack action_units_from_faps(const FapStream& stream);

}  // namespace fapkit
