// fapkit's JSON files share one shape: an object with "format" ("fapkit.face",
// "fapkit.track", …) and "version". These two helpers make and read that envelope, so
// each format's code only says what is inside.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "fapkit/fap/error.h"
#include "fapkit/fap/limits.h"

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

// "image_size": [width, height] in pixels, within the limits (fapkit/fap/limits.h).
inline void read_image_size(const nlohmann::json& size, int& width, int& height,
                            const std::string& source) {
  width = size.at(0).get<int>();
  height = size.at(1).get<int>();
  check_image_size(width, height, source);
}

// Parses `text`, checks its "format", and calls body(json); nlohmann's exceptions
// (missing keys, wrong types) become fapkit::Error naming `source`. `made_by` says
// which verb writes such files, for the error message.
template <typename Body>
auto read_json_document(std::string_view text, std::string_view source, std::string_view format,
                        std::string_view made_by, Body&& body) {
  const std::string src(source);
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) throw Error("not valid JSON", src);
  if (!j.is_object() || !j.contains("format") || !j["format"].is_string() || j["format"] != format)
    throw Error("expected a JSON object with \"format\": \"" + std::string(format) + "\"" +
                    (made_by.empty() ? std::string() : " (" + std::string(made_by) + ")"),
                src);
  try {
    return body(j);
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("unexpected JSON content: ") + e.what(), src);
  }
}

}  // namespace fapkit
