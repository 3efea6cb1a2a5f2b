#include "fapkit/converters/arkit_capture.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "csv.h"
#include "fapkit/base/error.h"
#include "fapkit/base/limits.h"

namespace fapkit {
namespace {

constexpr int kShapes = 52;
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

ArkitWeights no_weights() {
  ArkitWeights w;
  w.fill(std::numeric_limits<float>::quiet_NaN());
  return w;
}

// The shapes a file gives no values for: an error, except tongueOut (MediaPipe has none).
void check_shapes(const std::vector<bool>& given, ArkitCapture& c, const std::string& source,
                  std::int64_t line) {
  for (int k = 0; k < kShapes; ++k) {
    if (given[static_cast<std::size_t>(k)]) continue;
    const std::string name(arkit_shapes()[static_cast<std::size_t>(k)].name);
    if (k != kTongueOut) throw Error("no column for the blendshape '" + name + "'", source, line);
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

ArkitCapture read_live_link(csv::Lines& lines) {
  ArkitCapture c;
  c.format = "Live Link Face CSV";
  const std::string& src = lines.source();
  std::vector<std::string> header(lines.cells().begin(), lines.cells().end());
  lines.set_header(header);
  std::vector<int> shape(kShapes, -1);
  int timecode = -1, count = -1;
  int head[3] = {-1, -1, -1}, eye[4] = {-1, -1, -1, -1};
  const char* head_names[3] = {"headpitch", "headyaw", "headroll"};
  const char* eye_names[4] = {"lefteyeyaw", "righteyeyaw", "lefteyepitch", "righteyepitch"};
  for (std::size_t i = 0; i < header.size(); ++i) {
    const std::string n = lower(header[i]);
    const int k = arkit_shape_index(n);
    if (k >= 0) shape[static_cast<std::size_t>(k)] = static_cast<int>(i);
    if (n == "timecode") timecode = static_cast<int>(i);
    if (n == "blendshapecount") count = static_cast<int>(i);
    for (int a = 0; a < 3; ++a)
      if (n == head_names[a]) head[a] = static_cast<int>(i);
    for (int a = 0; a < 4; ++a)
      if (n == eye_names[a]) eye[a] = static_cast<int>(i);
  }
  if (timecode < 0) throw Error("no 'Timecode' column", src, lines.line_number());
  std::vector<bool> given(kShapes);
  for (int k = 0; k < kShapes; ++k) given[static_cast<std::size_t>(k)] = shape[static_cast<std::size_t>(k)] >= 0;
  check_shapes(given, c, src, lines.line_number());
  const bool has_head = head[0] >= 0 && head[1] >= 0 && head[2] >= 0;
  const bool has_eyes = eye[0] >= 0 && eye[1] >= 0 && eye[2] >= 0 && eye[3] >= 0;
  std::vector<std::pair<double, double>> codes;  // whole seconds, frames
  double max_frame = 0;
  while (lines.next()) {
    check_frames(static_cast<std::int64_t>(c.samples.size()) + 1, src, lines.line_number());
    ArkitSample s;
    s.line = lines.line_number();
    double sec = 0, fr = 0;
    if (static_cast<std::size_t>(timecode) >= lines.cells().size() ||
        !parse_timecode(lines.cells()[static_cast<std::size_t>(timecode)], sec, fr))
      lines.fail(static_cast<std::size_t>(timecode), "expected a timecode hh:mm:ss:ff.fff, found '" +
                     std::string(static_cast<std::size_t>(timecode) < lines.cells().size()
                                     ? lines.cells()[static_cast<std::size_t>(timecode)]
                                     : "") +
                     "'");
    codes.emplace_back(sec, fr);
    max_frame = std::max(max_frame, fr);
    // A row where the capture lost the face: BlendShapeCount 0 and nothing after it.
    const bool lost = count >= 0 && static_cast<std::size_t>(count) < lines.cells().size() &&
                      lines.cells()[static_cast<std::size_t>(count)] == "0" &&
                      std::all_of(lines.cells().begin() + count + 1, lines.cells().end(),
                                  [](std::string_view v) { return v.empty(); });
    if (lost) {
      s.face = false;
      s.weights = no_weights();
    } else {
      lines.expect_header_width();
      for (int k = 0; k < kShapes; ++k) {
        const int col = shape[static_cast<std::size_t>(k)];
        if (col < 0) {
          s.weights[static_cast<std::size_t>(k)] = 0;
          continue;
        }
        const double v = lines.number(static_cast<std::size_t>(col));
        if (!weight_ok(v))
          lines.fail(static_cast<std::size_t>(col), "expected a weight in [0, 1], found " +
                                                        std::string(lines.cells()[static_cast<std::size_t>(col)]));
        s.weights[static_cast<std::size_t>(k)] = weight(v);
      }
      if (has_head)
        s.head = Eigen::Vector3d(lines.angle(static_cast<std::size_t>(head[0])),
                                 -lines.angle(static_cast<std::size_t>(head[1])),
                                 lines.angle(static_cast<std::size_t>(head[2])));
      if (has_eyes)
        s.eyes = Eigen::Vector4d(-lines.angle(static_cast<std::size_t>(eye[0])),
                                 -lines.angle(static_cast<std::size_t>(eye[1])),
                                 lines.angle(static_cast<std::size_t>(eye[2])),
                                 lines.angle(static_cast<std::size_t>(eye[3])));
    }
    c.samples.push_back(s);
  }
  if (c.samples.empty()) throw Error("no rows after the header", src);
  // The frame base: the smallest common rate above every frame number seen.
  double base = 120;
  for (double r : {24.0, 25.0, 30.0, 50.0, 60.0, 100.0, 120.0})
    if (r > std::floor(max_frame)) {
      base = r;
      break;
    }
  std::vector<double> steps;
  for (std::size_t i = 0; i < codes.size(); ++i) {
    c.samples[i].time_s = codes[i].first + codes[i].second / base;
    if (i > 0) {
      const double d = std::round((c.samples[i].time_s - c.samples[i - 1].time_s) * base);
      if (d > 0) steps.push_back(d);
    }
  }
  if (!steps.empty()) {
    std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
    c.fps = base / steps[steps.size() / 2];
  }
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
  for (int k = 0; k < kShapes; ++k) given[static_cast<std::size_t>(k)] = shape[static_cast<std::size_t>(k)] >= 0;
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
    for (int k = 0; k < kShapes; ++k) {
      const int col = shape[static_cast<std::size_t>(k)];
      s.weights[static_cast<std::size_t>(k)] = 0;
      if (col < 0) continue;
      const double v = lines.number(static_cast<std::size_t>(col));
      if (!weight_ok(v)) lines.fail(static_cast<std::size_t>(col), "expected a weight in [0, 1]");
      s.weights[static_cast<std::size_t>(k)] = weight(v);
    }
    c.samples.push_back(s);
  }
  if (c.samples.empty()) throw Error("no rows after the header", src);
  return c;
}

// The categories of one MediaPipe frame (first face), or null: no face in the frame.
const nlohmann::json* categories(const nlohmann::json& frame) {
  const nlohmann::json* f = &frame;
  if (f->is_object()) {
    if (f->contains("faceBlendshapes")) f = &(*f)["faceBlendshapes"];
    else if (f->contains("people")) f = &(*f)["people"];
    else if (f->contains("categories")) return &(*f)["categories"];
    else throw std::runtime_error("expected \"faceBlendshapes\", \"people\" or \"categories\"");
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
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) throw Error("not valid JSON", src);
  // One frame (an object, or the categories themselves), or an array of frames.
  const bool one = j.is_object() || (j.is_array() && !j.empty() && j[0].is_object() &&
                                     (j[0].contains("categoryName") || j[0].contains("name")));
  std::vector<const nlohmann::json*> frames;
  if (one) frames.push_back(&j);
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
        const double t = f["timestampMs"].get<double>() / 1000;
        if (!(t >= 0 && t < 1e7)) throw std::runtime_error("timestampMs out of 0..1e10");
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
        const auto name_it = cat.contains("categoryName") ? cat.find("categoryName") : cat.find("name");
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
  throw Error("not a blendshape capture: expected a header with Timecode (Live Link Face) or "
              "the ARKit shape names (MediaPipe)",
              src, lines.line_number());
}

ArkitImport faps_from_arkit(const ArkitCapture& c, double fps, std::string_view source) {
  const std::string src(source);
  ArkitImport out;
  if (c.samples.empty()) throw Error("no rows", src);
  const bool timed = c.samples.front().time_s >= 0;
  for (std::size_t i = 1; timed && i < c.samples.size(); ++i)
    if (c.samples[i].time_s < c.samples[i - 1].time_s)
      throw Error("the time goes back (" + std::to_string(c.samples[i].time_s) + " s after " +
                      std::to_string(c.samples[i - 1].time_s) + " s): rows must be in time order",
                  src, c.format == "MediaPipe JSON" ? 0 : c.samples[i].line);
  // The capture's own rate: from its timecodes, else its median time step, else the one
  // asked for (or 30). Its rows are placed on that timeline first, repaired there, and
  // resampled to `fps` after.
  double rate = c.fps;
  if (!(rate > 0) && timed) {
    std::vector<double> dt;
    for (std::size_t i = 1; i < c.samples.size(); ++i)
      if (c.samples[i].time_s > c.samples[i - 1].time_s) dt.push_back(c.samples[i].time_s - c.samples[i - 1].time_s);
    if (!dt.empty()) {
      std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
      rate = 1 / dt[dt.size() / 2];
    }
  }
  if (!(fps > 0)) fps = rate > 0 ? rate : 30;
  if (!(rate > 0)) rate = fps;
  if (!(fps <= 1000) || !(rate <= 1e4)) throw Error("the frame rate must be within 0..1000", src);
  std::vector<std::int64_t> step(c.samples.size());
  for (std::size_t i = 0; i < c.samples.size(); ++i)
    step[i] = timed ? static_cast<std::int64_t>(std::llround((c.samples[i].time_s - c.samples.front().time_s) * rate))
                    : static_cast<std::int64_t>(i);
  const auto rows = static_cast<std::int64_t>(c.samples.size());
  const std::int64_t steps = step.back() + 1;
  if (steps > 64 * rows + 64)
    throw Error("the timecodes span " + std::to_string(steps) + " frames for " +
                    std::to_string(rows) + " rows: too many to fill in",
                src);
  check_frames(steps, src);
  // The row that fills each step (the first one there), -1: none.
  std::vector<std::int64_t> row(static_cast<std::size_t>(steps), -1);
  std::int64_t duplicates = 0, lost = 0;
  std::vector<std::pair<std::int64_t, std::int64_t>> lost_spans;  // steps, first and last
  for (std::size_t i = 0; i < c.samples.size(); ++i) {
    auto& r = row[static_cast<std::size_t>(step[i])];
    if (r >= 0) {
      ++duplicates;
      continue;
    }
    r = static_cast<std::int64_t>(i);
    if (!c.samples[i].face) {
      ++lost;
      if (!lost_spans.empty() && lost_spans.back().second + 1 == step[i]) lost_spans.back().second = step[i];
      else lost_spans.emplace_back(step[i], step[i]);
    }
  }
  std::vector<std::int64_t> measured;  // steps with a row that has the face
  for (std::int64_t n = 0; n < steps; ++n) {
    const std::int64_t r = row[static_cast<std::size_t>(n)];
    if (r >= 0 && c.samples[static_cast<std::size_t>(r)].face) measured.push_back(n);
  }
  if (measured.empty()) throw Error("no row has the face", src);
  const std::int64_t filled = steps - (rows - duplicates);
  const ArkitSample& first = c.samples[static_cast<std::size_t>(row[static_cast<std::size_t>(measured.front())])];
  const bool eyes = first.eyes.has_value(), head = first.head.has_value();
  // The value at capture time `t` (in steps): linear between the measured steps around it,
  // held at the ends.
  auto at = [&](std::int64_t m) -> const ArkitSample& {
    return c.samples[static_cast<std::size_t>(row[static_cast<std::size_t>(m)])];
  };
  int bounded = 0;
  const auto frames = static_cast<std::int64_t>(std::floor(static_cast<double>(steps - 1) / rate * fps + 1e-6)) + 1;
  check_frames(frames, src);
  out.stream.fps = fps;
  std::size_t k = 0;  // measured[k]: the first measured step at or after t
  for (std::int64_t n = 0; n < frames; ++n) {
    const double t = static_cast<double>(n) * rate / fps;
    while (k < measured.size() && static_cast<double>(measured[k]) < t - 1e-9) ++k;
    const ArkitSample *a, *b;
    double w = 0;
    if (k == measured.size()) a = b = &at(measured.back());
    else if (k == 0 || std::abs(static_cast<double>(measured[k]) - t) < 1e-9) a = b = &at(measured[k]);
    else {
      a = &at(measured[k - 1]);
      b = &at(measured[k]);
      w = (t - static_cast<double>(measured[k - 1])) / static_cast<double>(measured[k] - measured[k - 1]);
    }
    ArkitWeights weights;
    for (std::size_t s = 0; s < weights.size(); ++s)
      weights[s] = static_cast<float>(a->weights[s] + w * (b->weights[s] - a->weights[s]));
    FapFrame f = arkit_faps(weights, &bounded);
    if (eyes && a->eyes && b->eyes) {
      const Eigen::Vector4d e = *a->eyes + w * (*b->eyes - *a->eyes);
      for (int i = 0; i < 4; ++i) f.set(23 + i, static_cast<float>(std::round(e(i) * 1e5)));
    }
    if (head && a->head && b->head) {
      const Eigen::Vector3d h = *a->head + w * (*b->head - *a->head);
      for (int i = 0; i < 3; ++i) f.set(48 + i, static_cast<float>(std::round(h(i) * 1e5)));
    }
    f.number = n;
    out.stream.frames.push_back(f);
  }
  // The summary.
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s, %lld rows at %.6g frames/s%s", c.format.c_str(),
                static_cast<long long>(rows), rate,
                c.fps > 0 ? " (from the timecodes)" : (timed ? " (from the times)" : ""));
  out.notes.emplace_back(buf);
  if (std::abs(rate - fps) > 1e-9) {
    std::snprintf(buf, sizeof buf, "resampled to %.6g frames/s", fps);
    out.notes.emplace_back(buf);
  }
  if (lost) {
    std::string spans;
    for (std::size_t i = 0; i < lost_spans.size() && i < 5; ++i) {
      spans += (i ? ", " : "") + std::to_string(lost_spans[i].first);
      if (lost_spans[i].second != lost_spans[i].first) spans += "-" + std::to_string(lost_spans[i].second);
    }
    if (lost_spans.size() > 5) spans += ", ...";
    out.notes.push_back(std::to_string(lost) + " row" + (lost == 1 ? "" : "s") +
                        " without the face, interpolated (capture frames " + spans + ")");
  }
  if (duplicates)
    out.notes.push_back(std::to_string(duplicates) + " row" + (duplicates == 1 ? "" : "s") +
                        " on a time step another row had (duplicated timecodes), dropped");
  if (filled)
    out.notes.push_back(std::to_string(filled) + " time step" + (filled == 1 ? "" : "s") +
                        " no row had (dropped timecodes), interpolated");
  if (bounded)
    out.notes.push_back(std::to_string(bounded) + " FAP value" + (bounded == 1 ? "" : "s") +
                        " bounded by a face's range (shapes that add up past it)");
  if (!c.missing.empty()) {
    std::string names;
    for (const std::string& m : c.missing) names += (names.empty() ? "" : ", ") + m;
    out.notes.push_back("not in the file, left at 0: " + names);
  }
  out.notes.push_back(std::string("head rotation (FAPs 48-50): ") +
                      (head ? "from the capture's angles" : "none in the file") +
                      "; gaze (FAPs 23-26): " + (eyes ? "from the eye angles" : "from the eyeLook shapes"));
  return out;
}

}  // namespace fapkit
