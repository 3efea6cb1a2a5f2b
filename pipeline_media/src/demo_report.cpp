#include "demo_report.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "fapkit/face/landmark_track.h"

namespace fapkit::pipeline {

extern const char* const kDemoReportTemplate;  // demo_report.html, demo_report_html.cpp.in

namespace {

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else
      o += c;
  }
  return o;
}

// printf into a std::string.
template <typename... Args>
std::string format(const char* f, Args... args) {
  char buffer[1024];
  std::snprintf(buffer, sizeof buffer, f, args...);
  return buffer;
}

// A round-trip table row: expression, then two (error, flipped) pairs.
std::string round_trip_row(const std::string& expression, double error_a, int flipped_a,
                           double error_b, int flipped_b) {
  return format(
      "<tr><td class=\"name\">%s</td><td>%.1f %%</td><td>%d</td><td>%.1f %%</td><td>%d</td></tr>\n",
      expression.c_str(), 100 * error_a, flipped_a, 100 * error_b, flipped_b);
}

std::string dispersion_rows(const AnalyzeSummary& analysis) {
  std::string rows;
  for (const ExpressionResult& r : analysis.expressions) {
    int caught = 0;
    for (const auto& p : r.planted_outliers)
      caught += std::find(r.trimmed_ids.begin(), r.trimmed_ids.end(), p) != r.trimmed_ids.end();
    rows += format(
        "<tr><td class=\"name\">%s</td><td>%d</td><td>%zu</td><td>%d of %zu</td><td>%.4f</td>"
        "<td>%.4f</td><td>%.5f</td><td>%.5f</td></tr>\n",
        r.analysis.expression.c_str(), r.analysis.models, r.trimmed_ids.size(), caught,
        r.planted_outliers.size(), r.analysis.mad_untrimmed, r.analysis.mad,
        r.analysis.objective_exact, r.analysis.objective_greedy);
  }
  return rows;
}

// "happy 0.81 ✓" (the class read, its probability, whether it is the expected one).
std::string judged_text(const DemoJudged& j) {
  if (j.read.empty()) return format("no face in %d frames ✗", j.judged);
  return format("%s %.2f %s", j.read.c_str(), j.p_read, j.recognized ? "✓" : "✗");
}

std::string verdict_rows(const DemoSummary& s) {
  std::string rows;
  int head = 0, target = 0;
  for (const DemoVerdict& v : s.verdicts) {
    rows += format(
        "<tr><td class=\"name\">%s</td><td class=\"name\">%s</td><td>%s</td><td>%.2f</td>"
        "<td>%d of %d</td><td>%s</td><td>%.2f</td><td>%d of %d</td></tr>\n",
        v.expression.c_str(), v.expected.c_str(), judged_text(v.head).c_str(), v.head.p_expected,
        v.head.found, v.head.judged, judged_text(v.target).c_str(), v.target.p_expected,
        v.target.found, v.target.judged);
    head += v.head.recognized;
    target += v.target.recognized;
  }
  return rows + format(
                    "<tr><th class=\"name\" colspan=\"2\">recognized</th><th>%d of %zu</th>"
                    "<th></th><th></th><th>%d of %zu</th><th></th><th></th></tr>\n",
                    head, s.verdicts.size(), target, s.verdicts.size());
}

// Per representative: the built-in head and the fitted target side by side.
std::string media_cards(const DemoSummary& s, const AnalyzeSummary& analysis,
                        std::string& representatives) {
  std::string cards;
  for (const ExpressionResult& r : analysis.expressions) {
    const std::string e = r.analysis.expression;
    representatives +=
        "<p><img src=\"analysis/" + r.picture.filename().string() + "\" alt=\"" + e + "\"></p>\n";
    std::string verdict;
    for (const DemoVerdict& v : s.verdicts)
      if (v.expression == e)
        verdict = "<p class=\"verdict\">face-api reads: head " + judged_text(v.head) +
                  " · target " + judged_text(v.target) + "</p>";
    cards += "<div class=\"card\"><h3>" + e + "</h3><div class=\"pair\">";
    for (const char* d : {"head", "target"})
      cards += std::string("<div><p>") + (d[0] == 'h' ? "the built-in head" : "the target") +
               "</p><video src=\"" + d + "/" + e +
               ".mp4\" controls loop muted playsinline></video><img src=\"" + d + "/" + e +
               "_sheet.png\" alt=\"" + e + " on the " + d + "\"></div>";
    cards += "</div>" + verdict + "<p><a href=\"analysis/" + e + ".fap\">" + e +
             ".fap</a> · <a href=\"target/" + e + ".glb\">" + e +
             ".glb</a> · frames: <a href=\"head/" + e +
             "_frames/frame_00000.png\">head</a>, <a href=\"target/" + e +
             "_frames/frame_00000.png\">target</a></p></div>\n";
  }
  return cards;
}

}  // namespace

std::string fill_template(std::string text, const std::map<std::string, std::string>& values,
                          const std::map<std::string, bool>& sections) {
  for (const auto& [name, keep] : sections) {
    const std::string open = "{{#" + name + "}}", close = "{{/" + name + "}}";
    const std::size_t a = text.find(open), b = text.find(close);
    if (a == std::string::npos || b == std::string::npos || b < a)
      throw std::out_of_range("the template has no section " + name);
    if (keep)
      text.erase(b, close.size()).erase(a, open.size());
    else
      text.erase(a, b + close.size() - a);
  }
  std::string out;
  for (std::size_t at = 0;;) {
    const std::size_t a = text.find("{{", at);
    if (a == std::string::npos) return out + text.substr(at);
    const std::size_t b = text.find("}}", a);
    if (b == std::string::npos) throw std::out_of_range("an unclosed {{ in the template");
    out += text.substr(at, a - at) + values.at(text.substr(a + 2, b - a - 2));
    at = b + 2;
  }
}

std::string demo_report_html(const DemoOptions& o, const DemoSummary& s,
                             const AnalyzeSummary& analysis, double alpha) {
  std::string round_trip, guard, motion, timings, representatives;
  for (const DemoRoundTrip& r : s.round_trip)
    round_trip +=
        round_trip_row(r.expression, r.error_model, r.flipped_model, r.error_klt, r.flipped_klt);
  for (const GuardRoundTrip& r : s.guard_round_trip)
    guard += round_trip_row(r.expression, r.error_tracked, r.flipped_tracked, r.error_truth,
                            r.flipped_truth);
  for (const DemoMotion& m : s.motion)
    motion += format("<tr><td class=\"name\">%s</td><td>%d</td><td>%.2f</td><td>%.2f</td></tr>\n",
                     m.fdp.c_str(), m.sequences, m.followed_model, m.followed_klt);
  double total = 0;
  for (const DemoStage& st : s.stages) {
    timings += format("<tr><td class=\"name\">%s</td><td>%.2f</td></tr>\n",
                      html_escape(st.name).c_str(), st.seconds);
    total += st.seconds;
  }
  const std::string cards = media_cards(s, analysis, representatives);
  std::string real;
  if (s.real_video) {
    const DemoRealVideo& r = *s.real_video;
    real = format(
        "<p><code>%s</code>: %d frames, tracked at %.0f frames/s (dlib's landmarks %.0f %% of "
        "that time), %d FAPs encoded (%d bounded by the human range somewhere).</p>\n"
        "<table><tr><th class=\"name\">stream played on the fitted face</th><th>median error / "
        "IOD</th></tr>\n"
        "<tr><td class=\"name\">the encoded .fap</td><td>%.4f</td></tr>\n"
        "<tr><td class=\"name\">a still face (its first frame)</td><td>%.4f</td></tr>\n"
        "<tr><th class=\"name\">ratio (goal ≤ 0.70)</th><th>%.2f</th></tr></table>\n",
        html_escape(r.video.filename().string()).c_str(), r.frames, r.track_fps,
        100 * r.landmark_share, r.faps, r.bounded_faps, r.median, r.still_median, r.ratio);
    real +=
        "<table><tr><th class=\"name\">by part</th><th>the .fap</th><th>a still face</th></tr>\n";
    for (std::size_t k = 0; k < r.part.size(); ++k)
      real += format("<tr><td class=\"name\">%s</td><td>%.4f</td><td>%.4f</td></tr>\n",
                     kFacePartNames[k], r.part[k], r.still_part[k]);
    real += format(
        "</table>\n<p>Every %d-th frame compared: %d, a face in %d real frames and %d "
        "played.</p>\n",
        r.every, r.compared, r.real_found, r.played_found);
  }
  return fill_template(
      kDemoReportTemplate,
      {{"sequences", std::to_string(s.sequences)},
       {"outliers", std::to_string(s.outliers)},
       {"frames", std::to_string(s.frames)},
       {"dispersion_rows", dispersion_rows(analysis)},
       {"alpha", format("%g", alpha)},
       {"round_trip_rows", round_trip},
       {"guard_model", html_escape(o.guard_model.filename().string())},
       {"guard_rows", guard},
       {"motion_rows", motion},
       {"tracking_error",
        format("%.2f px model-based (%.0f frames/s), %.2f px KLT + deformation (%.0f frames/s)",
               s.mean_error_model_px, s.track_fps_model, s.mean_error_klt_px, s.track_fps_klt)},
       {"representatives", representatives},
       {"synthesis_cards", cards},
       {"real_video_summary", real},
       {"verdict_rows", verdict_rows(s)},
       {"judge_missing", html_escape(s.judge_missing)},
       {"timing_rows", timings},
       {"total_seconds", format("%.2f", total)}},
      {{"guard", !s.guard_round_trip.empty()},
       {"real_video", s.real_video.has_value()},
       {"verdicts", !s.verdicts.empty()},
       {"no_verdicts", s.verdicts.empty()}});
}

}  // namespace fapkit::pipeline
