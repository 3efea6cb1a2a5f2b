// fapkit's JSON files share one shape: an object with "format" ("fapkit.face",
// "fapkit.track", …) and "version". These two helpers make and read that envelope, so
// each format's code only says what is inside.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "fapkit/fap/error.h"

namespace fapkit {

// {"format": format, "version": 1}, to add the format's fields to.
inline nlohmann::ordered_json json_document(std::string_view format) {
  nlohmann::ordered_json j;
  j["format"] = std::string(format);
  j["version"] = 1;
  return j;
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
