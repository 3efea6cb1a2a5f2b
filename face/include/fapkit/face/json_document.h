// fapkit's JSON files share one shape: an object with "format" ("fapkit.face",
// "fapkit.track", …) and "version". These two helpers make and read that envelope, so
// each format's code only says what is inside.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "fapkit/base/error.h"
#include "fapkit/base/limits.h"

namespace fapkit {

// {"format": format, "version": 1}, to add the format's fields to.
inline nlohmann::ordered_json json_document(std::string_view format) {
  nlohmann::ordered_json j;
  j["format"] = std::string(format);
  j["version"] = 1;
  return j;
}

// Coordinates and values are written to 1/1000 (of a pixel, a model unit): files stay
// small and diff well, far below any error the method makes.
inline double json_rounded(double v) { return std::round(v * 1000) / 1000; }

// A whole number within ±2⁵³ (a frame number, a size): 2.5, 1e30 or "7" is an error naming
// `what`, not a cast that truncates or overflows.
inline std::int64_t read_whole(const nlohmann::json& v, std::string_view what,
                               const std::string& source) {
  constexpr double kLimit = 9007199254740992.0;  // 2⁵³: every whole double below is exact
  const double d = v.is_number() ? v.get<double>() : NAN;
  if (!(std::abs(d) <= kLimit) || d != std::floor(d))
    throw Error(std::string(what) + ": expected a whole number within ±2^53, found " + v.dump(),
                source);
  return v.is_number_unsigned()  ? static_cast<std::int64_t>(v.get<std::uint64_t>())
         : v.is_number_integer() ? v.get<std::int64_t>()
                                 : static_cast<std::int64_t>(d);
}

// A vertex index, 0..2³¹−1, read whole (read_whole): 1.5 or 1e30 is an error naming `what`.
inline int read_index(const nlohmann::json& v, std::string_view what, const std::string& source) {
  const std::int64_t i = read_whole(v, what, source);
  if (i < 0 || i > 2147483647)
    throw Error(std::string(what) + ": expected an index 0..2147483647, found " + v.dump(), source);
  return static_cast<int>(i);
}

// [i, j, …] of read_index.
inline std::vector<int> read_indices(const nlohmann::json& list, std::string_view what,
                                     const std::string& source) {
  if (!list.is_array())
    throw Error(std::string(what) + ": expected a list of indices, found " + list.dump(), source);
  std::vector<int> out;
  out.reserve(list.size());
  for (const auto& v : list) out.push_back(read_index(v, what, source));
  return out;
}

// A finite number (|v| ≤ 1e7, as read_points): a weight, a UV, a radius.
inline double read_finite(const nlohmann::json& v, std::string_view what,
                          const std::string& source) {
  const double d = v.is_number() ? v.get<double>() : NAN;
  if (!(std::abs(d) <= 1e7))
    throw Error(std::string(what) + ": expected a finite number, found " + v.dump(), source);
  return d;
}

// "image_size": [width, height] in pixels, within the limits (fapkit/base/limits.h).
inline void read_image_size(const nlohmann::json& size, int& width, int& height,
                            const std::string& source) {
  if (!size.is_array() || size.size() != 2)
    throw Error("image_size: expected [width, height], found " + size.dump(), source);
  const std::int64_t w = read_whole(size[0], "image_size", source),
                     h = read_whole(size[1], "image_size", source);
  check_image_size(w, h, source);
  if (w > 2147483647 || h > 2147483647)  // --max-image-size set beyond what an int holds
    throw Error("image_size: expected at most 2147483647 pixels per side, found " + size.dump(),
                source);
  width = static_cast<int>(w);
  height = static_cast<int>(h);
}

// "model" ("builtin" when absent), "image" ("" when absent) and "image_size": the model a
// face document's vertices belong to and the photo whose pixel frame they are in.
inline void read_model_and_image(const nlohmann::json& j, std::string& model, std::string& image,
                                 int& width, int& height, const std::string& source) {
  model = j.value("model", "builtin");
  image = j.value("image", "");
  read_image_size(j.at("image_size"), width, height, source);
}

// "fps", 25 when absent, within 0..10000.
inline double read_fps(const nlohmann::json& j, const std::string& source) {
  const double fps = j.value("fps", 25.0);
  if (!(fps > 0) || fps > 1e4) throw Error("fps must be within 0..10000", source);
  return fps;
}

// The rows of `points` as [[x, y], …] or [[x, y, z], …], each value json_rounded: what
// read_points reads back.
template <typename Matrix>
nlohmann::ordered_json json_points(const Matrix& points) {
  auto rows = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    auto row = nlohmann::ordered_json::array();
    for (Eigen::Index c = 0; c < points.cols(); ++c) row.push_back(json_rounded(points(i, c)));
    rows.push_back(std::move(row));
  }
  return rows;
}

// [[x, y], …] or [[x, y, z], …]: rows of `Dims` finite numbers (|v| ≤ 1e7), as a
// rows × Dims matrix. `what` names a row in the error: "position 3 needs [x, y, z]".
template <int Dims>
Eigen::Matrix<double, Eigen::Dynamic, Dims, Eigen::RowMajor> read_points(
    const nlohmann::json& rows, std::string_view what, const std::string& source) {
  static_assert(Dims == 2 || Dims == 3);
  Eigen::Matrix<double, Eigen::Dynamic, Dims, Eigen::RowMajor> p(
      static_cast<Eigen::Index>(rows.size()), Dims);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    auto row = [&] { return std::string(what) + " " + std::to_string(i); };
    if (!rows[i].is_array() || rows[i].size() != Dims)
      throw Error(row() + (Dims == 2 ? " needs [x, y]" : " needs [x, y, z]"), source);
    for (int c = 0; c < Dims; ++c) {
      const double v = rows[i][c].is_number() ? rows[i][c].get<double>() : NAN;
      if (!(std::abs(v) <= 1e7))
        throw Error(row() + ": expected finite numbers, found " + rows[i].dump(), source);
      p(static_cast<Eigen::Index>(i), c) = v;
    }
  }
  return p;
}

// nlohmann's words for JSON that does not parse, without its prefix
// ("[json.exception.parse_error.101] parse error at line 5, column 19: "), made printable.
inline std::string json_words(const std::exception& e) {
  const std::string what = e.what();
  std::size_t at = what.find("] ");
  at = at == std::string::npos ? 0 : at + 2;
  if (const std::size_t col = what.find(", column ", at); col != std::string::npos)
    if (const std::size_t colon = what.find(": ", col); colon != std::string::npos) at = colon + 2;
  return printable(what.substr(at), 200);
}

// The line of `text` that holds nlohmann's 1-based byte position `byte`.
inline std::int64_t json_line(std::string_view text, std::size_t byte) {
  const std::size_t end = std::min(byte > 0 ? byte - 1 : 0, text.size());
  return 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(end), '\n');
}

// `text` parsed as JSON. Text that does not parse is an Error naming `source`, the line and
// what nlohmann expected:
//   clicks.json:5: not valid JSON: syntax error while parsing object separator - unexpected
//   string literal; expected '}'
inline nlohmann::json parse_json(std::string_view text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error("not valid JSON: " + json_words(e), source, json_line(text, e.byte));
  } catch (const nlohmann::json::exception& e) {  // a number past a double's range
    throw Error("not valid JSON: " + json_words(e), source);
  }
}

// Parses `text`, checks its "format", and returns a T filled by body(json, T&, source as a
// string) (the source names the file in the body's own errors); nlohmann's exceptions
// (missing keys, wrong types) become fapkit::Error naming `source`. `made_by` says
// which verb writes such files, for the error message.
template <typename T, typename Body>
T read_json_document(std::string_view text, std::string_view source, std::string_view format,
                     std::string_view made_by, Body&& body) {
  const std::string src(source);
  const nlohmann::json j = parse_json(text, src);
  if (!j.is_object() || !j.contains("format") || !j["format"].is_string() || j["format"] != format)
    throw Error("expected a JSON object with \"format\": \"" + std::string(format) + "\"" +
                    (made_by.empty() ? std::string() : " (" + std::string(made_by) + ")"),
                src);
  try {
    T out;
    body(j, out, src);
    return out;
  } catch (const nlohmann::json::exception& e) {
    throw Error("unexpected JSON content: " + json_words(e), src);
  }
}

}  // namespace fapkit
