#include "fapkit/fap/validate.h"

#include <charconv>
#include <cmath>

namespace fapkit {
namespace {

std::string shortest(float v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}

}  // namespace

std::vector<ValidationIssue> validate(const FapStream& s, const FapReadReport* report) {
  std::vector<ValidationIssue> issues;
  if (!(s.fps > 0)) issues.push_back({-1, 0, "frame rate must be > 0"});
  if (report) {
    if (report->had_header && report->version != "2.1")
      issues.push_back({-1, 0, "version " + report->version + " (the standard writes 2.1)"});
    if (report->had_header && report->declared_frames != static_cast<std::int64_t>(s.frames.size()))
      issues.push_back({-1, 0,
                        "header declares " + std::to_string(report->declared_frames) +
                            " frames, the file has " + std::to_string(s.frames.size())});
    for (const std::int64_t line : report->skipped_lines)
      issues.push_back({-1, 0,
                        "line " + std::to_string(line) +
                            ": neither a header, a mask nor a value line (skipped)"});
    if (report->numbering == FrameNumbering::Constant ||
        report->numbering == FrameNumbering::Irregular)
      issues.push_back({-1, 0,
                        "frame numbers are " + std::string(to_string(report->numbering)) +
                            " (expected 0- or 1-based indices or milliseconds)"});
  }
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    const FapFrame& f = s.frames[i];
    const auto index = static_cast<std::int64_t>(i);
    if (f.has(1)) {
      const Viseme& v = f.viseme;
      if (v.select1 < 0 || v.select1 > 14 || v.select2 < 0 || v.select2 > 14)
        issues.push_back({index, 1, "viseme_select outside 0..14"});
      if (v.blend < 0 || v.blend > 63) issues.push_back({index, 1, "viseme_blend outside 0..63"});
    }
    if (f.has(2)) {
      const Expression& e = f.expression;
      if (e.select1 < 0 || e.select1 > 6 || e.select2 < 0 || e.select2 > 6)
        issues.push_back({index, 2, "expression_select outside 0..6"});
      if (e.intensity1 < 0 || e.intensity1 > 63 || e.intensity2 < 0 || e.intensity2 > 63)
        issues.push_back({index, 2, "expression_intensity outside 0..63"});
    }
    for (int fap = 3; fap <= kNumFaps; ++fap) {
      if (!f.has(fap)) continue;
      const FapInfo& info = fap_info(fap);
      const float v = f.get(fap);
      if (!std::isfinite(v)) {
        issues.push_back({index, fap, "value is not finite"});
      } else if (v < static_cast<float>(info.i_min) || v > static_cast<float>(info.i_max)) {
        issues.push_back({index, fap,
                          std::string(info.name) + " = " + shortest(v) + " outside " +
                              std::to_string(info.i_min) + ".." + std::to_string(info.i_max)});
      } else if (!info.bidirectional && v < 0) {
        issues.push_back({index, fap, std::string(info.name) + " is unidirectional but negative"});
      }
    }
  }
  return issues;
}

}  // namespace fapkit
