#include "fapkit/converters/landmark_formats.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "csv.h"
#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/limits.h"
#include "fapkit/base/text.h"
#include "fapkit/face/json_document.h"

namespace fapkit {
namespace {

constexpr double kMaxSeconds = 1e7;  // 116 days: a timestamp past it is not a video's
constexpr double kMaxPixel = 1e6;    // a landmark further out is not in any frame

Eigen::Vector2d pixel(const csv::Lines& lines, std::size_t x, std::size_t y) {
  return {lines.number(x, -kMaxPixel, kMaxPixel, "a pixel coordinate"),
          lines.number(y, -kMaxPixel, kMaxPixel, "a pixel coordinate")};
}

std::string au_name(int au, char kind) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "AU%02d_%c", au, kind);
  return buf;
}

// Every column of OpenFace 2.0's FeatureExtraction CSV, in its order.
const std::vector<std::string>& openface_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c = {"frame",       "face_id",  "timestamp", "confidence",
                                  "success",     "gaze_0_x", "gaze_0_y",  "gaze_0_z",
                                  "gaze_1_x",    "gaze_1_y", "gaze_1_z",  "gaze_angle_x",
                                  "gaze_angle_y"};
    auto series = [&](const std::string& prefix, int n) {
      for (int i = 0; i < n; ++i) c.push_back(prefix + std::to_string(i));
    };
    for (const char* p : {"eye_lmk_x_", "eye_lmk_y_", "eye_lmk_X_", "eye_lmk_Y_", "eye_lmk_Z_"})
      series(p, 56);
    for (const char* p : {"pose_Tx", "pose_Ty", "pose_Tz", "pose_Rx", "pose_Ry", "pose_Rz"})
      c.push_back(p);
    for (const char* p : {"x_", "y_", "X_", "Y_", "Z_"}) series(p, 68);
    for (const char* p : {"p_scale", "p_rx", "p_ry", "p_rz", "p_tx", "p_ty"}) c.push_back(p);
    series("p_", 34);
    for (int au : kOpenFaceActionUnits) c.push_back(au_name(au, 'r'));
    for (int au : {1, 2, 4, 5, 6, 7, 9, 10, 12, 14, 15, 17, 20, 23, 25, 26, 28, 45})
      c.push_back(au_name(au, 'c'));
    return c;
  }();
  return columns;
}

// Where each column the reader uses sits in a file's header (-1: absent).
struct OpenFaceLayout {
  int frame = -1, face_id = -1, timestamp = -1, confidence = -1, success = -1;
  std::array<int, 68> x{}, y{};
  bool has_points = false;
  std::array<int, 3> pose{-1, -1, -1};
  std::array<int, 2> gaze{-1, -1};
  std::array<int, 17> au{};
};

OpenFaceLayout openface_layout(const std::vector<std::string>& header, const csv::Lines& lines,
                               bool require_landmarks) {
  std::map<std::string, int> at;
  for (std::size_t i = 0; i < header.size(); ++i) at.emplace(header[i], static_cast<int>(i));
  auto col = [&](const std::string& name) {
    const auto it = at.find(name);
    return it == at.end() ? -1 : it->second;
  };
  OpenFaceLayout l;
  l.frame = col("frame");
  if (l.frame < 0)
    throw Error("expected OpenFace's header row (frame, face_id, timestamp, confidence, …)",
                lines.source(), lines.line_number());
  l.face_id = col("face_id");
  l.timestamp = col("timestamp");
  l.confidence = col("confidence");
  l.success = col("success");
  int found = 0;
  for (int i = 0; i < 68; ++i) {
    l.x[i] = col("x_" + std::to_string(i));
    l.y[i] = col("y_" + std::to_string(i));
    found += (l.x[i] >= 0) + (l.y[i] >= 0);
  }
  if (found > 0 && found < 136)
    for (int i = 0; i < 68; ++i)
      for (const auto& [c, name] : {std::pair{l.x[i], "x_"}, std::pair{l.y[i], "y_"}})
        if (c < 0)
          throw Error("the header has some landmark columns but no '" + std::string(name) +
                          std::to_string(i) + "'",
                      lines.source(), lines.line_number());
  l.has_points = found == 136;
  if (require_landmarks && !l.has_points)
    throw Error("no landmark columns x_0 … x_67, y_0 … y_67 (OpenFace writes them with -2Dfp)",
                lines.source(), lines.line_number());
  l.pose = {col("pose_Rx"), col("pose_Ry"), col("pose_Rz")};
  l.gaze = {col("gaze_angle_x"), col("gaze_angle_y")};
  for (std::size_t k = 0; k < kOpenFaceActionUnits.size(); ++k)
    l.au[k] = col(au_name(kOpenFaceActionUnits[k], 'r'));
  return l;
}

// The median frame step of the timestamps as a rate; 25 without timestamps. Throws naming
// `source` when the steps give no frame rate a video has (0.01 to 1000 per second).
double fps_from_times(const std::vector<LandmarkFrame>& frames, std::string_view source) {
  std::vector<double> dt;
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const double d =
        (frames[i].time_s - frames[i - 1].time_s) /
        static_cast<double>(std::max<std::int64_t>(1, frames[i].number - frames[i - 1].number));
    if (d > 0) dt.push_back(d);
  }
  if (dt.empty()) return 25;
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  const double fps = std::round(1000 / dt[dt.size() / 2]) / 1000;
  if (!(fps >= 0.01 && fps <= 1000))
    throw Error("the timestamps step " + std::to_string(dt[dt.size() / 2]) +
                    " s per frame: not a frame rate within 0.01..1000 per second",
                std::string(source));
  return fps;
}

std::string list(const std::set<std::int64_t>& ids) {
  std::string out;
  for (std::int64_t id : ids) {
    if (!out.empty()) out += ", ";
    out += std::to_string(id);
  }
  return out;
}

}  // namespace

LandmarkTrack read_openface_csv(std::string_view text, std::string_view source, int face_id,
                                bool require_landmarks) {
  csv::Lines lines(text, source);
  if (!lines.next()) throw Error("empty file: expected OpenFace's header row", lines.source());
  const std::vector<std::string> header(lines.cells().begin(), lines.cells().end());
  lines.set_header(header);
  const OpenFaceLayout l = openface_layout(header, lines, require_landmarks);
  LandmarkTrack track;
  std::set<std::int64_t> faces;
  while (lines.next()) {
    lines.expect_header_width();
    const std::int64_t id = l.face_id >= 0 ? lines.whole(l.face_id) : 0;
    faces.insert(id);
    if (face_id >= 0 ? id != face_id : faces.size() > 1) continue;
    check_frames(static_cast<std::int64_t>(track.frames.size()) + 1, lines.source(),
                 lines.line_number());
    LandmarkFrame f;
    f.number = lines.whole(l.frame);
    if (l.timestamp >= 0) f.time_s = lines.number(l.timestamp, 0, kMaxSeconds, "a time in seconds");
    if (l.confidence >= 0) f.confidence = lines.number(l.confidence, 0, 1, "a confidence");
    if (l.success >= 0) f.success = lines.number(l.success) != 0;
    if (l.has_points) {
      Landmarks68 p;
      for (int i = 0; i < 68; ++i) p[i] = pixel(lines, l.x[i], l.y[i]);
      f.points = p;
    }
    if (l.pose[0] >= 0 && l.pose[1] >= 0 && l.pose[2] >= 0)
      f.head =
          Eigen::Vector3d(lines.angle(l.pose[0]), -lines.angle(l.pose[1]), -lines.angle(l.pose[2]));
    if (l.gaze[0] >= 0 && l.gaze[1] >= 0)
      f.gaze = Eigen::Vector2d(lines.angle(l.gaze[0]), lines.angle(l.gaze[1]));
    for (std::size_t k = 0; k < l.au.size(); ++k)
      if (l.au[k] >= 0) f.action_units[k] = lines.number(l.au[k], 0, 5, "an AU intensity");
    track.frames.push_back(f);
  }
  if (face_id < 0 && faces.size() > 1)
    throw Error("holds faces " + list(faces) + ": choose one (--face-id)", lines.source());
  if (face_id >= 0 && !faces.count(face_id))
    throw Error("no face " + std::to_string(face_id) +
                    (faces.empty() ? " (the file has no rows)" : " (faces: " + list(faces) + ")"),
                lines.source());
  if (track.frames.empty()) throw Error("no rows after the header", lines.source());
  track.fps = fps_from_times(track.frames, lines.source());
  return track;
}

LandmarkTrack read_landmarks_csv(std::string_view text, std::string_view source) {
  csv::Lines lines(text, source);
  std::vector<std::string> want = {"frame"};
  for (int i = 0; i < 68; ++i) {
    want.push_back("x" + std::to_string(i));
    want.push_back("y" + std::to_string(i));
  }
  if (!lines.next() || std::vector<std::string>(lines.cells().begin(), lines.cells().end()) != want)
    throw Error("expected the header row 'frame,x0,y0,x1,y1,…,x67,y67'", lines.source(),
                lines.line_number());
  lines.set_header(want);
  LandmarkTrack track;
  while (lines.next()) {
    lines.expect_header_width();
    check_frames(static_cast<std::int64_t>(track.frames.size()) + 1, lines.source(),
                 lines.line_number());
    LandmarkFrame f;
    f.number = lines.whole(0);
    Landmarks68 p;
    for (int i = 0; i < 68; ++i) p[i] = pixel(lines, 1 + 2 * i, 2 + 2 * i);
    f.points = p;
    track.frames.push_back(f);
  }
  if (track.frames.empty()) throw Error("no rows after the header", lines.source());
  return track;
}

namespace {

// The fapkit.landmarks object's fields around its frames: "fps" and "image_size".
void read_landmarks_header(const nlohmann::json& j, LandmarkTrack& track, const std::string& src) {
  if (j.contains("format") && j["format"] != "fapkit.landmarks")
    throw Error("expected format \"fapkit.landmarks\", found " + j["format"].dump(), src);
  if (j.contains("fps")) {
    track.fps = read_finite(j["fps"], "fps", src);
    if (!(track.fps >= 0.01 && track.fps <= 1000))
      throw Error("fps: expected a frame rate within 0.01..1000, found " + j["fps"].dump(), src);
  }
  if (j.contains("image_size"))
    read_image_size(j["image_size"], track.image_width, track.image_height, src);
}

}  // namespace

LandmarkTrack read_landmarks_json(std::string_view text, std::string_view source) {
  const std::string src(source);
  const nlohmann::json doc = parse_json(text, src);
  LandmarkTrack track;
  const bool with_header = doc.is_object() && doc.contains("frames");
  if (with_header) read_landmarks_header(doc, track, src);
  const nlohmann::json& j = with_header ? doc["frames"] : doc;
  if (!j.is_array() || j.empty())
    throw Error(
        "expected {\"format\": \"fapkit.landmarks\", \"frames\": [{\"frame\": n, \"points\": "
        "[[x, y] × 68]}, …]} or the array of frames alone",
        src);
  check_frames(static_cast<std::int64_t>(j.size()), src);
  try {
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string entry = "entry " + std::to_string(i);
      const auto& e = j[i];
      if (!e.is_object() || !e.contains("points") || !e["points"].is_array())
        throw Error(entry + ": expected {\"frame\": n, \"points\": [[x, y] × 68]}", src);
      if (e["points"].size() != 68)
        throw Error(entry + ": expected 68 points, found " + std::to_string(e["points"].size()),
                    src);
      const auto p = read_points<2>(e["points"], entry + ": point", src);
      LandmarkFrame f;
      f.number = e.contains("frame") ? read_whole(e["frame"], entry + ": frame", src)
                                     : static_cast<std::int64_t>(i);
      if (e.contains("confidence")) {
        const auto& c = e["confidence"];
        f.confidence = c.is_number() ? c.get<double>() : NAN;
        if (!(f.confidence >= 0 && f.confidence <= 1))
          throw Error(entry + ": confidence: expected a number within 0..1, found " + c.dump(),
                      src);
      }
      Landmarks68 l;
      for (int k = 0; k < 68; ++k) l[k] = p.row(k).transpose();
      f.points = l;
      track.frames.push_back(f);
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error("unexpected JSON content: " + json_words(e), src);
  }
  return track;
}

LandmarkTrack read_landmarks_file(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  return path.extension() == ".json" ? read_landmarks_json(text, path.string())
                                     : read_landmarks_csv(text, path.string());
}

std::string write_landmarks_json(const LandmarkTrack& track) {
  nlohmann::ordered_json head = json_document("fapkit.landmarks");
  head["fps"] = track.fps;
  if (track.image_width > 0 && track.image_height > 0)
    head["image_size"] = {track.image_width, track.image_height};
  std::string out = head.dump();
  out.pop_back();  // the frames, one a line, inside the object
  out += ",\"frames\":[";
  const std::size_t first = out.size();
  for (const LandmarkFrame& f : track.frames) {
    if (!f.points) continue;
    nlohmann::ordered_json j;
    j["frame"] = f.number;
    auto& ps = j["points"] = nlohmann::ordered_json::array();
    for (const Eigen::Vector2d& p : *f.points)
      ps.push_back({json_rounded(p.x()), json_rounded(p.y())});
    out += (out.size() > first ? ",\n " : "\n ") + j.dump();
  }
  return out + "\n]}\n";
}

std::string write_openface_csv(const LandmarkTrack& track, bool full) {
  const std::vector<std::string>& all = openface_columns();
  std::map<std::string, std::size_t> at;
  for (std::size_t i = 0; i < all.size(); ++i) at.emplace(all[i], i);
  // The columns each value goes to, and which columns are written.
  std::array<std::size_t, 68> xs{}, ys{};
  for (int i = 0; i < 68; ++i) {
    xs[i] = at.at("x_" + std::to_string(i));
    ys[i] = at.at("y_" + std::to_string(i));
  }
  const std::array<std::size_t, 3> pose = {at.at("pose_Rx"), at.at("pose_Ry"), at.at("pose_Rz")};
  const std::array<std::size_t, 2> gaze = {at.at("gaze_angle_x"), at.at("gaze_angle_y")};
  std::array<std::size_t, 17> aus{};
  for (std::size_t k = 0; k < aus.size(); ++k)
    aus[k] = at.at(au_name(kOpenFaceActionUnits[k], 'r'));
  std::vector<bool> used(all.size(), full);
  for (std::size_t i = 0; i < 5; ++i) used[i] = true;  // frame … success
  if (!track.frames.empty()) {
    const LandmarkFrame& f = track.frames[0];
    for (int i = 0; i < 68 && f.points; ++i) used[xs[i]] = used[ys[i]] = true;
    for (std::size_t c : pose) used[c] = used[c] || f.head.has_value();
    for (std::size_t c : gaze) used[c] = used[c] || f.gaze.has_value();
    for (std::size_t k = 0; k < aus.size(); ++k)
      used[aus[k]] = used[aus[k]] || !std::isnan(f.action_units[k]);
  }
  std::string out;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (used[i]) {
      if (!out.empty()) out += ", ";
      out += all[i];
    }
  out += '\n';
  std::vector<double> row(all.size());
  for (const LandmarkFrame& f : track.frames) {
    std::fill(row.begin(), row.end(), 0.0);
    row[0] = static_cast<double>(f.number);
    row[2] = f.time_s;
    row[3] = f.confidence;
    row[4] = f.success ? 1 : 0;
    for (int i = 0; i < 68 && f.points; ++i) {
      row[xs[i]] = (*f.points)[i].x();
      row[ys[i]] = (*f.points)[i].y();
    }
    if (f.head) {  // MPEG-4's sense → OpenFace's (the header's note)
      row[pose[0]] = f.head->x();
      row[pose[1]] = -f.head->y();
      row[pose[2]] = -f.head->z();
    }
    if (f.gaze) row[gaze[0]] = f.gaze->x(), row[gaze[1]] = f.gaze->y();
    for (std::size_t k = 0; k < aus.size(); ++k)
      if (!std::isnan(f.action_units[k])) row[aus[k]] = f.action_units[k];
    bool lead = true;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (!used[i]) continue;
      if (!lead) out += ", ";
      lead = false;
      append_number(out, row[i] + 0.0);
    }
    out += '\n';
  }
  return out;
}

}  // namespace fapkit
