#include "fapkit/base/text.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fapkit/base/error.h"

namespace fapkit {

std::string number_problem(std::string_view text, double lo, double hi, bool above_lo) {
  double v = 0;
  // from_chars reads no '+', no leading blanks, no locale: what a user typed, as typed.
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  const bool parsed = !text.empty() && ec == std::errc() && end == text.data() + text.size();
  if (parsed && std::isfinite(v) && v <= hi && (above_lo ? v > lo : v >= lo)) return {};
  char range[96];
  std::snprintf(range, sizeof range, "%s %g and at most %g", above_lo ? "above" : "at least", lo, hi);
  return "expected a number " + std::string(range) + ", found " + printable(text, 40);
}

}  // namespace fapkit
