// Writing numbers into text formats (.fap, CSV): shortest round-trip form, no locale.
#pragma once

#include <charconv>
#include <string>

namespace fapkit {

template <typename T>
void append_number(std::string& out, T v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  out.append(buf, end);
}

}  // namespace fapkit
