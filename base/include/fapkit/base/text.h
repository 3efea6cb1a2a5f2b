// Numbers in text: writing them into text formats (.fap, CSV) in the shortest round-trip
// form, and reading one a user typed (an option's value). No locale.
#pragma once

#include <charconv>
#include <string>
#include <string_view>

namespace fapkit {

// What is wrong with `text` as a number within [lo, hi] (above lo, not at it, with
// `above_lo`): "" when it is one, else "expected a number at least 0.01 and at most
// 1000, found nan" (the text echoed printable and cut). NaN, inf, trailing bytes and
// empty text are refused. The command line's option checks use it.
std::string number_problem(std::string_view text, double lo, double hi, bool above_lo = false);

template <typename T>
void append_number(std::string& out, T v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  out.append(buf, end);
}

}  // namespace fapkit
