#include "csv.h"

#include <charconv>
#include <cmath>

#include "fapkit/base/error.h"

namespace fapkit::csv {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

bool parse_number(std::string_view cell, double& out) {
  const char* b = cell.data();
  const char* e = cell.data() + cell.size();
  if (b != e && *b == '+') ++b;
  const auto [end, ec] = std::from_chars(b, e, out);
  return ec == std::errc() && end == e && b != e && std::isfinite(out);
}

bool Lines::next() {
  while (pos_ < text_.size()) {
    std::size_t nl = text_.find('\n', pos_);
    if (nl == std::string_view::npos) nl = text_.size();
    line_ = trim(text_.substr(pos_, nl - pos_));
    pos_ = nl + 1;
    ++line_no_;
    if (line_.empty()) continue;
    cells_.clear();
    std::size_t b = 0;
    while (true) {
      const std::size_t c = line_.find(',', b);
      cells_.push_back(trim(line_.substr(b, c == std::string_view::npos ? line_.npos : c - b)));
      if (c == std::string_view::npos) break;
      b = c + 1;
    }
    return true;
  }
  return false;
}

double Lines::number(std::size_t column) const {
  double v = 0;
  if (column >= cells_.size()) fail(column, "missing");
  if (!parse_number(cells_[column], v))
    fail(column, "expected a number, found '" + std::string(cells_[column]) + "'");
  return v;
}

double Lines::number(std::size_t column, double lo, double hi, const char* what) const {
  const double v = number(column);
  if (!(v >= lo && v <= hi)) {
    char range[64];
    if (lo == -hi)
      std::snprintf(range, sizeof range, "within ±%g", hi);
    else
      std::snprintf(range, sizeof range, "within %g..%g", lo, hi);
    fail(column, std::string("expected ") + what + " " + range + ", found '" +
                     std::string(cells_[column]) + "'");
  }
  return v;
}

std::int64_t Lines::whole(std::size_t column) const {
  const double v = number(column);
  constexpr double kLimit = 9007199254740992.0;  // 2⁵³: every whole double below is exact
  if (!(std::abs(v) <= kLimit) || v != std::floor(v))
    fail(column, "expected a whole number within ±2^53, found '" + std::string(cells_[column]) + "'");
  return static_cast<std::int64_t>(v);
}

double Lines::angle(std::size_t column) const {
  const double v = number(column);
  if (!(std::abs(v) <= 3.14159266))
    fail(column, "expected an angle in radians within ±π, found '" + std::string(cells_[column]) + "'");
  return v;
}

void Lines::expect_header_width() const {
  if (cells_.size() != header_.size())
    throw Error("expected " + std::to_string(header_.size()) +
                    " columns as the header has, found " + std::to_string(cells_.size()),
                source_, line_no_);
}

void Lines::fail(std::size_t column, const std::string& what) const {
  std::string where = "column " + std::to_string(column + 1);
  if (column < header_.size()) where += " '" + header_[column] + "'";
  throw Error(where + ": " + what, source_, line_no_);
}

}  // namespace fapkit::csv
