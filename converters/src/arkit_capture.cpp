#include "fapkit/converters/arkit_capture.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "csv.h"
#include "fapkit/base/error.h"
#include "fapkit/base/limits.h"
#include "fapkit/face/json_document.h"

namespace fapkit {
namespace {

constexpr std::size_t kShapes = 52;
const int kTongueOut = arkit_shape_index("tongueOut");

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// A weight as captured: [0, 1], with the few thousandths over that captures write (Live
// Link Face's 1.003) clamped; anything further off is not a weight.
bool weight_ok(double v) { return v >= -0.01 && v <= 1.01; }
float weight(double v) { return static_cast<float>(std::clamp(v, 0.0, 1.0)); }

// One CSV row's weights, from the shapes' columns (-1: the file has none, 0).
void read_weights(const csv::Lines& lines, const std::vector<int>& columns, ArkitWeights& w) {
  for (std::size_t k = 0; k < kShapes; ++k) {
    w[k] = 0;
    if (columns[k] < 0) continue;
    const auto c = static_cast<std::size_t>(columns[k]);
    const double v = lines.number(c);
    if (!weight_ok(v))
      lines.fail(c, "expected a weight in [0, 1], found " + std::string(lines.cells()[c]));
    w[k] = weight(v);
  }
}

ArkitWeights no_weights() {
  ArkitWeights w;
  w.fill(std::numeric_limits<float>::quiet_NaN());
  return w;
}

// The shapes a file gives no values for: an error, except tongueOut (MediaPipe has none).
void check_shapes(const std::vector<bool>& given, ArkitCapture& c, const std::string& source,
                  std::int64_t line) {
  for (std::size_t k = 0; k < kShapes; ++k) {
    if (given[k]) continue;
    const std::string name(arkit_shapes()[k].name);
    if (static_cast<int>(k) != kTongueOut)
      throw Error("no column for the blendshape '" + name + "'", source, line);
    c.missing.push_back(name);
  }
}

// "hh:mm:ss:ff.fff" (or ';' before ff) → whole seconds and frames (with their fraction).
bool parse_timecode(std::string_view s, double& seconds, double& frames) {
  int part[4] = {0, 0, 0, 0};
  std::size_t i = 0;
  for (int p = 0; p < 4; ++p) {
    if (p > 0) {
      if (i >= s.size() || (s[i] != ':' && !(p == 3 && s[i] == ';'))) return false;
      ++i;
    }
    const std::size_t b = i;
    while (i < s.size() && i - b < 4 && std::isdigit(static_cast<unsigned char>(s[i])))
      part[p] = part[p] * 10 + (s[i++] - '0');
    if (i == b) return false;
  }
  double fraction = 0;
  if (i < s.size()) {
    if (s[i] != '.' || !csv::parse_number(std::string("0") + std::string(s.substr(i)), fraction))
      return false;
  }
  if (part[0] > 23 || part[1] > 59 || part[2] > 59 || part[3] > 119) return false;
  seconds = part[0] * 3600.0 + part[1] * 60.0 + part[2];
  frames = part[3] + fraction;
  return true;
}

// Live Link Face's columns, found by name (-1: absent).
struct LiveLinkColumns {
  std::vector<int> shape = std::vector<int>(kShapes, -1);
  int timecode = -1, count = -1;
  int head[3] = {-1, -1, -1};     // HeadPitch, HeadYaw, HeadRoll
  int eye[4] = {-1, -1, -1, -1};  // Left/RightEyeYaw, Left/RightEyePitch
  bool has_head() const { return head[0] >= 0 && head[1] >= 0 && head[2] >= 0; }
  bool has_eyes() const { return eye[0] >= 0 && eye[1] >= 0 && eye[2] >= 0 && eye[3] >= 0; }
};

LiveLinkColumns live_link_columns(const std::vector<std::string>& header) {
  LiveLinkColumns c;
  const char* head_names[3] = {"headpitch", "headyaw", "headroll"};
  const char* eye_names[4] = {"lefteyeyaw", "righteyeyaw", "lefteyepitch", "righteyepitch"};
  for (std::size_t i = 0; i < header.size(); ++i) {
    const std::string n = lower(header[i]);
    const int col = static_cast<int>(i);
    const int k = arkit_shape_index(n);
    if (k >= 0) c.shape[static_cast<std::size_t>(k)] = col;
    if (n == "timecode") c.timecode = col;
    if (n == "blendshapecount") c.count = col;
    for (int a = 0; a < 3; ++a)
      if (n == head_names[a]) c.head[a] = col;
    for (int a = 0; a < 4; ++a)
      if (n == eye_names[a]) c.eye[a] = col;
  }
  return c;
}

// One row's weights and angles (MPEG-4 signs: arkit_capture.h), or a row without the face.
void read_live_link_values(const csv::Lines& lines, const LiveLinkColumns& col, ArkitSample& s) {
  const auto& cells = lines.cells();
  // A row where the capture lost the face: BlendShapeCount 0 and nothing after it.
  if (col.count >= 0 && static_cast<std::size_t>(col.count) < cells.size() &&
      cells[static_cast<std::size_t>(col.count)] == "0" &&
      std::all_of(cells.begin() + col.count + 1, cells.end(),
                  [](std::string_view v) { return v.empty(); })) {
    s.face = false;
    s.weights = no_weights();
    return;
  }
  lines.expect_header_width();
  read_weights(lines, col.shape, s.weights);
  auto angle = [&](int c) { return lines.angle(static_cast<std::size_t>(c)); };
  if (col.has_head())
    s.head = Eigen::Vector3d(angle(col.head[0]), -angle(col.head[1]), angle(col.head[2]));
  if (col.has_eyes())
    s.eyes = Eigen::Vector4d(-angle(col.eye[0]), -angle(col.eye[1]), angle(col.eye[2]),
                             angle(col.eye[3]));
}

// Times from the timecodes (whole seconds, frames): the frame base is the smallest common
// rate above every frame number seen, and the rate the base over the median step.
void time_live_link(ArkitCapture& c, const std::vector<std::pair<double, double>>& codes) {
  double max_frame = 0;
  for (const auto& code : codes) max_frame = std::max(max_frame, code.second);
  double base = 120;
  for (double r : {24.0, 25.0, 30.0, 50.0, 60.0, 100.0, 120.0})
    if (r > std::floor(max_frame)) {
      base = r;
      break;
    }
  std::vector<double> steps;
  for (std::size_t i = 0; i < codes.size(); ++i) {
    c.samples[i].time_s = codes[i].first + codes[i].second / base;
    if (i == 0) continue;
    const double d = std::round((c.samples[i].time_s - c.samples[i - 1].time_s) * base);
    if (d > 0) steps.push_back(d);
  }
  if (steps.empty()) return;
  // The lower median: of two steps, a take's own and a gap (a take stopped and started
  // again), the take's; a gap as the step made 2.6e-5 fps of a 10-hour one.
  const auto mid = steps.begin() + static_cast<std::ptrdiff_t>((steps.size() - 1) / 2);
  std::nth_element(steps.begin(), mid, steps.end());
  c.fps = base / *mid;
}

ArkitCapture read_live_link(csv::Lines& lines) {
  ArkitCapture c;
  c.format = "Live Link Face CSV";
  const std::string& src = lines.source();
  const std::vector<std::string> header(lines.cells().begin(), lines.cells().end());
  lines.set_header(header);
  const LiveLinkColumns col = live_link_columns(header);
  if (col.timecode < 0) throw Error("no 'Timecode' column", src, lines.line_number());
  std::vector<bool> given(kShapes);
  for (std::size_t k = 0; k < kShapes; ++k) given[k] = col.shape[k] >= 0;
  check_shapes(given, c, src, lines.line_number());
  const auto tc = static_cast<std::size_t>(col.timecode);
  std::vector<std::pair<double, double>> codes;  // whole seconds, frames
  while (lines.next()) {
    check_frames(static_cast<std::int64_t>(c.samples.size()) + 1, src, lines.line_number());
    ArkitSample s;
    s.line = lines.line_number();
    double sec = 0, fr = 0;
    const std::string cell = tc < lines.cells().size() ? std::string(lines.cells()[tc]) : "";
    if (!parse_timecode(cell, sec, fr))
      lines.fail(tc, "expected a timecode hh:mm:ss:ff.fff, found '" + cell + "'");
    codes.emplace_back(sec, fr);
    read_live_link_values(lines, col, s);
    c.samples.push_back(s);
  }
  if (c.samples.empty()) throw Error("no rows after the header", src);
  time_live_link(c, codes);
  return c;
}

ArkitCapture read_mediapipe_csv(csv::Lines& lines) {
  ArkitCapture c;
  c.format = "MediaPipe CSV";
  const std::string& src = lines.source();
  std::vector<std::string> header(lines.cells().begin(), lines.cells().end());
  lines.set_header(header);
  std::vector<int> shape(kShapes, -1);
  int ms = -1, sec = -1;
  for (std::size_t i = 0; i < header.size(); ++i) {
    const int k = arkit_shape_index(header[i]);
    if (k >= 0) shape[static_cast<std::size_t>(k)] = static_cast<int>(i);
    const std::string n = lower(header[i]);
    if (n == "timestamp_ms" || n == "timestampms") ms = static_cast<int>(i);
    if (n == "time_s") sec = static_cast<int>(i);
  }
  std::vector<bool> given(kShapes);
  for (std::size_t k = 0; k < kShapes; ++k) given[k] = shape[k] >= 0;
  check_shapes(given, c, src, lines.line_number());
  while (lines.next()) {
    check_frames(static_cast<std::int64_t>(c.samples.size()) + 1, src, lines.line_number());
    lines.expect_header_width();
    ArkitSample s;
    s.line = lines.line_number();
    if (ms >= 0) s.time_s = lines.number(static_cast<std::size_t>(ms)) / 1000;
    if (sec >= 0) s.time_s = lines.number(static_cast<std::size_t>(sec));
    if ((ms >= 0 || sec >= 0) && !(s.time_s >= 0 && s.time_s < 1e7))
      lines.fail(static_cast<std::size_t>(ms >= 0 ? ms : sec), "expected a time within 0..1e7 s");
    read_weights(lines, shape, s.weights);
    c.samples.push_back(s);
  }
  if (c.samples.empty()) throw Error("no rows after the header", src);
  return c;
}

// The categories of one MediaPipe frame (first face), or null: no face in the frame.
const nlohmann::json* categories(const nlohmann::json& frame) {
  const nlohmann::json* f = &frame;
  if (f->is_object()) {
    if (f->contains("faceBlendshapes"))
      f = &(*f)["faceBlendshapes"];
    else if (f->contains("people"))
      f = &(*f)["people"];
    else if (f->contains("categories"))
      return &(*f)["categories"];
    else
      throw std::runtime_error("expected \"faceBlendshapes\", \"people\" or \"categories\"");
    if (!f->is_array()) throw std::runtime_error("expected a list of faces");
    if (f->empty()) return nullptr;
    f = &(*f)[0];
    if (f->is_object() && f->contains("categories")) f = &(*f)["categories"];
  }
  if (!f->is_array()) throw std::runtime_error("expected a list of categories");
  return f;
}

ArkitCapture read_mediapipe_json(std::string_view text, const std::string& src) {
  ArkitCapture c;
  c.format = "MediaPipe JSON";
  const nlohmann::json j = parse_json(text, src);
  // One frame (an object, or the categories themselves), or an array of frames.
  const bool one = j.is_object() || (j.is_array() && !j.empty() && j[0].is_object() &&
                                     (j[0].contains("categoryName") || j[0].contains("name")));
  std::vector<const nlohmann::json*> frames;
  if (one)
    frames.push_back(&j);
  else if (j.is_array())
    for (const auto& f : j) frames.push_back(&f);
  if (frames.empty()) throw Error("no frames", src);
  check_frames(static_cast<std::int64_t>(frames.size()), src);
  std::vector<bool> first_given;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::string where = "frame " + std::to_string(i) + ": ";
    ArkitSample s;
    s.line = static_cast<std::int64_t>(i);
    try {
      const nlohmann::json& f = *frames[i];
      if (f.is_object() && f.contains("timestampMs")) {
        const nlohmann::json& ms = f["timestampMs"];
        const double t = ms.is_number() ? ms.get<double>() / 1000 : NAN;
        if (!(t >= 0 && t < 1e7))
          throw std::runtime_error("timestampMs: expected milliseconds within 0..1e10, found " +
                                   ms.dump());
        s.time_s = t;
      }
      const nlohmann::json* cats = categories(f);
      if (!cats) {
        s.face = false;
        s.weights = no_weights();
        c.samples.push_back(s);
        continue;
      }
      std::vector<bool> given(kShapes);
      s.weights.fill(0);
      for (const auto& cat : *cats) {
        if (!cat.is_object()) throw std::runtime_error("expected {\"categoryName\", \"score\"}");
        const auto name_it =
            cat.contains("categoryName") ? cat.find("categoryName") : cat.find("name");
        if (name_it == cat.end() || !name_it->is_string() || !cat.contains("score") ||
            !cat["score"].is_number())
          throw std::runtime_error("expected {\"categoryName\": name, \"score\": number}");
        const std::string name = name_it->get<std::string>();
        const double v = cat["score"].get<double>();
        if (name == "_neutral") continue;
        const int k = arkit_shape_index(name);
        if (k < 0) throw std::runtime_error("'" + name + "' is not an ARKit blendshape");
        if (!std::isfinite(v) || !weight_ok(v))
          throw std::runtime_error("'" + name + "': expected a score in [0, 1]");
        s.weights[static_cast<std::size_t>(k)] = weight(v);
        given[static_cast<std::size_t>(k)] = true;
      }
      if (first_given.empty()) {
        first_given = given;
        check_shapes(given, c, src, 0);
      } else if (given != first_given) {
        throw std::runtime_error("its blendshapes are not the first frame's");
      }
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {
      throw Error(where + e.what(), src);
    }
    c.samples.push_back(s);
  }
  if (first_given.empty()) throw Error("no frame has a face", src);
  return c;
}

}  // namespace

ArkitCapture read_arkit_capture(std::string_view text, std::string_view source) {
  const std::string src(source);
  const std::size_t first = text.find_first_not_of(" \t\r\n\xef\xbb\xbf");
  if (first == std::string_view::npos) throw Error("empty file: no header, no rows", src);
  if (text[first] == '{' || text[first] == '[') return read_mediapipe_json(text, src);
  csv::Lines lines(text, src);
  lines.next();
  for (std::string_view cell : lines.cells())
    if (lower(cell) == "timecode" || lower(cell) == "blendshapecount") return read_live_link(lines);
  for (std::string_view cell : lines.cells())
    if (arkit_shape_index(cell) >= 0) return read_mediapipe_csv(lines);
  throw Error(
      "not a blendshape capture: expected a header with Timecode (Live Link Face) or "
      "the ARKit shape names (MediaPipe)",
      src, lines.line_number());
}

namespace {

// The capture's own rate: from its timecodes, else its median time step; 0: untimed.
double capture_rate(const ArkitCapture& c, bool timed) {
  if (c.fps > 0 || !timed) return c.fps;
  std::vector<double> dt;
  for (std::size_t i = 1; i < c.samples.size(); ++i)
    if (c.samples[i].time_s > c.samples[i - 1].time_s)
      dt.push_back(c.samples[i].time_s - c.samples[i - 1].time_s);
  if (dt.empty()) return 0;
  const auto mid = dt.begin() + static_cast<std::ptrdiff_t>((dt.size() - 1) / 2);  // lower median
  std::nth_element(dt.begin(), mid, dt.end());
  return 1 / *mid;
}

// The rows placed on the capture's timeline, one time step each, and what was repaired.
struct Timeline {
  std::int64_t steps = 0;
  std::vector<std::int64_t> row;       // per step: the row there (the first), -1: none
  std::vector<std::int64_t> measured;  // the steps whose row has the face
  std::int64_t duplicates = 0, lost = 0, filled = 0;
  std::vector<std::pair<std::int64_t, std::int64_t>> lost_spans;  // first and last step
};

Timeline place_rows(const ArkitCapture& c, double rate, bool timed, const std::string& src) {
  for (std::size_t i = 1; timed && i < c.samples.size(); ++i)
    if (c.samples[i].time_s < c.samples[i - 1].time_s)
      throw Error("the time goes back (" + std::to_string(c.samples[i].time_s) + " s after " +
                      std::to_string(c.samples[i - 1].time_s) + " s): rows must be in time order",
                  src, c.format == "MediaPipe JSON" ? 0 : c.samples[i].line);
  std::vector<std::int64_t> step(c.samples.size());
  for (std::size_t i = 0; i < c.samples.size(); ++i)
    step[i] = timed ? std::llround((c.samples[i].time_s - c.samples.front().time_s) * rate)
                    : static_cast<std::int64_t>(i);
  const auto rows = static_cast<std::int64_t>(c.samples.size());
  Timeline t;
  t.steps = step.back() + 1;
  if (t.steps > 64 * rows + 64)
    throw Error("the timecodes span " + std::to_string(t.steps) + " frames for " +
                    std::to_string(rows) + " rows: too many to fill in",
                src);
  check_frames(t.steps, src);
  t.row.assign(static_cast<std::size_t>(t.steps), -1);
  for (std::size_t i = 0; i < c.samples.size(); ++i) {
    auto& r = t.row[static_cast<std::size_t>(step[i])];
    if (r >= 0) {
      ++t.duplicates;
      continue;
    }
    r = static_cast<std::int64_t>(i);
    if (c.samples[i].face) continue;
    ++t.lost;
    if (!t.lost_spans.empty() && t.lost_spans.back().second + 1 == step[i])
      t.lost_spans.back().second = step[i];
    else
      t.lost_spans.emplace_back(step[i], step[i]);
  }
  for (std::int64_t n = 0; n < t.steps; ++n) {
    const std::int64_t r = t.row[static_cast<std::size_t>(n)];
    if (r >= 0 && c.samples[static_cast<std::size_t>(r)].face) t.measured.push_back(n);
  }
  if (t.measured.empty()) throw Error("no row has the face", src);
  t.filled = t.steps - (rows - t.duplicates);
  return t;
}

// The FAP frame at capture time `t` (in steps): linear between the measured steps around
// it, held at the ends. `k` walks forwards with t.
FapFrame frame_at(const ArkitCapture& c, const Timeline& tl, double t, std::size_t& k,
                  int& bounded) {
  while (k < tl.measured.size() && static_cast<double>(tl.measured[k]) < t - 1e-9) ++k;
  auto at = [&](std::size_t m) -> const ArkitSample& {
    return c.samples[static_cast<std::size_t>(tl.row[static_cast<std::size_t>(tl.measured[m])])];
  };
  const ArkitSample* a = &at(std::min(k, tl.measured.size() - 1));
  const ArkitSample* b = a;
  double w = 0;
  if (k > 0 && k < tl.measured.size() &&
      std::abs(static_cast<double>(tl.measured[k]) - t) >= 1e-9) {
    a = &at(k - 1);
    w = (t - static_cast<double>(tl.measured[k - 1])) /
        static_cast<double>(tl.measured[k] - tl.measured[k - 1]);
  }
  ArkitWeights weights;
  for (std::size_t s = 0; s < weights.size(); ++s)
    weights[s] = static_cast<float>(a->weights[s] + w * (b->weights[s] - a->weights[s]));
  FapFrame f = arkit_faps(weights, &bounded);
  if (a->eyes && b->eyes) {
    const Eigen::Vector4d e = *a->eyes + w * (*b->eyes - *a->eyes);
    for (int i = 0; i < 4; ++i) f.set(23 + i, static_cast<float>(std::round(e(i) * 1e5)));
  }
  if (a->head && b->head) {
    const Eigen::Vector3d h = *a->head + w * (*b->head - *a->head);
    for (int i = 0; i < 3; ++i) f.set(48 + i, static_cast<float>(std::round(h(i) * 1e5)));
  }
  return f;
}

std::string plural(std::int64_t n, const std::string& what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

// The summary import prints: the rate, what was repaired, what the file lacks.
std::vector<std::string> import_notes(const ArkitCapture& c, const Timeline& t, double rate,
                                      double fps, bool timed, int bounded) {
  std::vector<std::string> notes;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s, %zu rows at %.6g frames/s%s", c.format.c_str(),
                c.samples.size(), rate,
                c.fps > 0 ? " (from the timecodes)" : (timed ? " (from the times)" : ""));
  notes.emplace_back(buf);
  if (std::abs(rate - fps) > 1e-9) {
    std::snprintf(buf, sizeof buf, "resampled to %.6g frames/s", fps);
    notes.emplace_back(buf);
  }
  if (t.lost) {
    std::string spans;
    for (std::size_t i = 0; i < t.lost_spans.size() && i < 5; ++i) {
      spans += (i ? ", " : "") + std::to_string(t.lost_spans[i].first);
      if (t.lost_spans[i].second != t.lost_spans[i].first)
        spans += "-" + std::to_string(t.lost_spans[i].second);
    }
    if (t.lost_spans.size() > 5) spans += ", ...";
    notes.push_back(plural(t.lost, "row") + " without the face, interpolated (capture frames " +
                    spans + ")");
  }
  if (t.duplicates)
    notes.push_back(plural(t.duplicates, "row") +
                    " on a time step another row had (duplicated timecodes), dropped");
  if (t.filled)
    notes.push_back(plural(t.filled, "time step") +
                    " no row had (dropped timecodes), interpolated");
  if (bounded)
    notes.push_back(plural(bounded, "FAP value") +
                    " bounded by a face's range (shapes that add up past it)");
  if (!c.missing.empty()) {
    std::string names;
    for (const std::string& m : c.missing) names += (names.empty() ? "" : ", ") + m;
    notes.push_back("not in the file, left at 0: " + names);
  }
  const ArkitSample& first =
      c.samples[static_cast<std::size_t>(t.row[static_cast<std::size_t>(t.measured.front())])];
  notes.push_back(
      std::string("head rotation (FAPs 48-50): ") +
      (first.head ? "from the capture's angles" : "none in the file") +
      "; gaze (FAPs 23-26): " + (first.eyes ? "from the eye angles" : "from the eyeLook shapes"));
  return notes;
}

}  // namespace

ArkitImport faps_from_arkit(const ArkitCapture& c, double fps, std::string_view source) {
  const std::string src(source);
  if (c.samples.empty()) throw Error("no rows", src);
  const bool timed = c.samples.front().time_s >= 0;
  // Rows go on the capture's own timeline (its rate, else the one asked for, else 30),
  // are repaired there, and are resampled to `fps` after.
  double rate = capture_rate(c, timed);
  if (rate > 0 && !(rate >= 1 && rate <= 1e4)) {  // two rows an hour apart, or a µs
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "the rows' times step by %.6g s: that is no capture's rate (1..10000 frames/s)",
                  1 / rate);
    throw Error(buf, src);
  }
  if (!(fps > 0)) fps = rate > 0 ? rate : 30;
  if (!(rate > 0)) rate = fps;
  if (!(fps <= 1000) || !(rate <= 1e4)) throw Error("the frame rate must be within 0..1000", src);
  const Timeline t = place_rows(c, rate, timed, src);
  const auto frames =
      static_cast<std::int64_t>(std::floor(static_cast<double>(t.steps - 1) / rate * fps + 1e-6)) +
      1;
  check_frames(frames, src);
  ArkitImport out;
  out.stream.fps = fps;
  int bounded = 0;
  std::size_t k = 0;
  for (std::int64_t n = 0; n < frames; ++n) {
    out.stream.frames.push_back(frame_at(c, t, static_cast<double>(n) * rate / fps, k, bounded));
    out.stream.frames.back().number = n;
  }
  out.notes = import_notes(c, t, rate, fps, timed, bounded);
  return out;
}

}  // namespace fapkit
