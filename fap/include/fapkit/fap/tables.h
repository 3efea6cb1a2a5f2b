// The MPEG-4 facial animation tables: the 68 FAPs and the 84 FDP feature points.
//
// Compiled in from ../shared/reference/*.tsv by scripts/gen_fap_tables.py. Axes are the
// standard's: +x towards the face's own left, +y up, +z towards the viewer.
#pragma once

#include <span>
#include <string_view>

namespace fapkit {

inline constexpr int kNumFaps = 68;

// The unit a FAP value is counted in (value × unit = displacement or angle).
enum class FapUnit { None, MNS, MW, ENS, ES, IRISD, AU };

enum class FapKind {
  Viseme,       // FAP 1: structured fields
  Expression,   // FAP 2: structured fields
  Translation,  // moves its FDP point along `axis` by sign × value × FAPU
  Rotation,     // turns about `axis` by sign × value × 1e-5 rad (eyeballs, head, tongue)
  Scale,        // grows the pupil (FAPs 29, 30)
};

enum class Axis { None, X, Y, Z };

struct FapInfo {
  int number;                      // 1..68
  std::string_view name;           // ISO name, e.g. "stretch_l_cornerlip"
  std::string_view bifs_name;      // BIFS field name; differs for FAPs 6, 7, 10, 11, 53, 54
  FapUnit unit;
  bool bidirectional;
  FapKind kind;
  Axis axis;                       // translation direction or rotation axis
  int sign;                        // +1 or -1: positive value moves along sign × axis
  std::string_view positive_motion;  // "down", "left", … as the standard words it
  int group;                       // 1..10
  std::string_view fdp;            // FDP point it moves, e.g. "2.1"; empty for FAPs 1, 2
  int quant_step;
  int i_min, i_max;                // intra-frame value range
  int p_min, p_max;                // predictive-frame range
  std::string_view description;
};

struct FdpInfo {
  std::string_view name;  // "8.3"
  int group;
  int index;
  std::string_view description;
  char side;                   // 'L' (face's left), 'R' or 'C'
  std::string_view moved_by;   // comma-separated FAP numbers
  std::string_view fapu_role;  // which FAPU it helps define, if any
};

// All 68 FAPs, index = number - 1.
std::span<const FapInfo> fap_table();
// Throws fapkit::Error unless 1 <= number <= 68.
const FapInfo& fap_info(int number);
// By ISO name, BIFS alias, or number ("3", "fap3"); case-sensitive names. Null if unknown.
const FapInfo* find_fap(std::string_view name);

std::span<const FdpInfo> fdp_table();
const FdpInfo* find_fdp(std::string_view name);

// The same motion on the face's other side (6 ↔ 7, 19 ↔ 20, …), or 0.
int mirror_fap(int number);
// The same motion on the other lip contour (inner 4..13 ↔ outer 51..60), or 0.
int lip_contour_fap(int number);

std::string_view to_string(FapUnit unit);
std::string_view to_string(FapKind kind);

}  // namespace fapkit
