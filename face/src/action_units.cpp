#include "fapkit/face/action_units.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "fapkit/face/unit_table.h"
#include "fapkit/base/error.h"
#include "fapkit/fap/tables.h"

namespace fapkit {
namespace {

constexpr double kMaxIntensity = 5;

// The table as FAP rows × AU columns, the FAP value per unit of intensity.
const UnitTable& unit_table() {
  static const UnitTable t = [] {
    std::vector<std::vector<UnitTerm>> columns;
    for (const ActionUnit& a : action_unit_table()) {
      columns.emplace_back();
      for (const AuFap& f : a.faps) columns.back().push_back({f.fap, f.at5 / kMaxIntensity});
    }
    return UnitTable(columns, kMaxIntensity, 0, false);
  }();
  return t;
}

}  // namespace

const std::vector<ActionUnit>& action_unit_table() {
  static const std::vector<ActionUnit> table = {
      {1, "inner brow raiser", {{31, 300}, {32, 300}}},
      {2, "outer brow raiser", {{35, 300}, {36, 300}, {33, 150}, {34, 150}}},
      {4, "brow lowerer", {{31, -200}, {32, -200}, {33, -150}, {34, -150}, {37, 150}, {38, 150}}},
      {5, "upper lid raiser", {{19, -450}, {20, -450}}},
      {6, "cheek raiser", {{41, 250}, {42, 250}, {21, 300}, {22, 300}}},
      {7, "lid tightener", {{21, 250}, {22, 250}}},
      {9, "nose wrinkler", {{63, 150}, {61, 100}, {62, 100}, {4, -100}, {51, -100}}},
      {10, "upper lip raiser", {{4, -400}, {51, -400}, {8, -300}, {9, -300}, {55, -300}, {56, -300}}},
      {12,
       "lip corner puller",
       {{12, 600}, {13, 600}, {59, 600}, {60, 600}, {53, 250}, {54, 250}, {6, 200}, {7, 200}}},
      {14, "dimpler", {{6, 100}, {7, 100}}},
      {15, "lip corner depressor", {{12, -500}, {13, -500}, {59, -500}, {60, -500}}},
      {17, "chin raiser", {{18, 250}, {5, 300}}},
      {20, "lip stretcher", {{6, 300}, {7, 300}, {53, 300}, {54, 300}}},
      {23, "lip tightener", {{4, 100}, {5, 100}}},
      {25, "lips part", {{4, -100}, {5, -250}}},
      {26, "jaw drop", {{3, 900}}},
      {45, "blink", {{19, 1000}, {20, 1000}, {21, 100}, {22, 100}}},
  };
  return table;
}

std::string action_unit_table_text() {
  std::string out = "AU  name                  FAP (value at intensity 5)\n";
  for (const ActionUnit& a : action_unit_table()) {
    char head[64];
    std::snprintf(head, sizeof head, "%-3d %-21s", a.au, std::string(a.name).c_str());
    out += head;
    for (std::size_t i = 0; i < a.faps.size(); ++i) {
      char term[32];
      std::snprintf(term, sizeof term, "%s%d %+g", i ? ", " : " ", a.faps[i].fap, a.faps[i].at5);
      out += term;
    }
    out += '\n';
  }
  return out;
}

FapFrame action_unit_faps(const std::array<double, 17>& intensities) {
  const UnitTable& t = unit_table();
  Eigen::VectorXd x(static_cast<Eigen::Index>(intensities.size()));
  for (std::size_t k = 0; k < intensities.size(); ++k)
    x(static_cast<Eigen::Index>(k)) =
        std::isnan(intensities[k]) ? 0 : std::clamp(intensities[k], 0.0, kMaxIntensity);
  const Eigen::VectorXd v = t.values(x);
  FapFrame frame;
  for (std::size_t r = 0; r < t.faps().size(); ++r) {
    const int fap = t.faps()[r];
    double value = std::round(v(static_cast<Eigen::Index>(r)));
    if (!fap_info(fap).bidirectional) value = std::max(0.0, value);
    frame.set(fap, static_cast<float>(value + 0.0));
  }
  return frame;
}

FapStream faps_from_action_units(const LandmarkTrack& track, std::string_view source) {
  // The frames the tool measured: with intensities and success. Failed rows and skipped
  // frame numbers are placed on the timeline between them (the tool's frame numbers kept),
  // each AU interpolated linearly and held at the ends.
  std::vector<const LandmarkFrame*> measured;
  for (const LandmarkFrame& f : track.frames) {
    if (std::all_of(f.action_units.begin(), f.action_units.end(),
                    [](double v) { return std::isnan(v); }))
      throw Error(
          "frame " + std::to_string(f.number) + " has no action-unit intensities (AU01_r … AU45_r)",
          std::string(source));
    if (!measured.empty() && f.number <= measured.back()->number)
      throw Error("frame numbers must increase: frame " + std::to_string(f.number) +
                      " comes after frame " + std::to_string(measured.back()->number),
                  std::string(source));
    if (f.success) measured.push_back(&f);
  }
  if (measured.empty()) throw Error("no frame has the face (success 1)", std::string(source));
  const std::int64_t first = track.frames.front().number, last = track.frames.back().number;
  const auto rows = static_cast<std::int64_t>(track.frames.size());
  if (last - first + 1 > 64 * rows + 64)
    throw Error("frame numbers " + std::to_string(first) + " to " + std::to_string(last) +
                    " leave too many frames to interpolate between " + std::to_string(rows) +
                    " rows",
                std::string(source));
  FapStream out;
  out.fps = track.fps;
  std::size_t k = 0;  // measured[k] is the first measured frame at or after n
  for (std::int64_t n = first; n <= last; ++n) {
    while (k < measured.size() && measured[k]->number < n) ++k;
    std::array<double, 17> au;
    if (k == measured.size()) {
      au = measured.back()->action_units;
    } else if (measured[k]->number == n || k == 0) {
      au = measured[k]->action_units;
    } else {
      const LandmarkFrame &a = *measured[k - 1], &b = *measured[k];
      const double w = static_cast<double>(n - a.number) / static_cast<double>(b.number - a.number);
      for (std::size_t i = 0; i < au.size(); ++i)
        au[i] = a.action_units[i] + w * (b.action_units[i] - a.action_units[i]);
    }
    FapFrame frame = action_unit_faps(au);
    frame.number = n - first;
    out.frames.push_back(frame);
  }
  return out;
}

LandmarkTrack action_units_from_faps(const FapStream& stream) {
  const UnitTable& t = unit_table();
  LandmarkTrack out;
  out.fps = stream.fps;
  for (const FapFrame& f : stream.frames) {
    Eigen::VectorXd x;  // bounded least squares, 0 ≤ x ≤ 5: 17 unknowns
    t.solve(f, x);
    LandmarkFrame lf;
    lf.number = f.number;
    lf.time_s = stream.fps > 0 ? static_cast<double>(f.number) / stream.fps : 0;
    for (Eigen::Index k = 0; k < x.size(); ++k)
      lf.action_units[static_cast<std::size_t>(k)] = std::round(x(k) * 1000) / 1000;
    out.frames.push_back(lf);
  }
  return out;
}

}  // namespace fapkit
