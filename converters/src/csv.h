// Comma-separated text, the one reader of fapkit's CSV formats: lines, cells trimmed of
// blanks (OpenFace writes ", "), numbers read without locale. Errors name the file, the
// line and, once the header is known, the column.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace fapkit::csv {

std::string_view trim(std::string_view s);

class Lines {
 public:
  Lines(std::string_view text, std::string_view source) : text_(text), source_(source) {}

  // The next line that is not blank; false at the end. Its cells are split on commas.
  bool next();
  std::string_view line() const { return line_; }  // trimmed
  const std::vector<std::string_view>& cells() const { return cells_; }
  std::int64_t line_number() const { return line_no_; }
  const std::string& source() const { return source_; }

  // Names the columns (the header's cells) for error messages.
  void set_header(std::vector<std::string> names) { header_ = std::move(names); }
  // Cell `column` as a finite number; a clear error naming the line and column otherwise.
  double number(std::size_t column) const;
  // The same, within [lo, hi]: "expected a pixel coordinate within ±1e+06, found '1e308'".
  double number(std::size_t column, double lo, double hi, const char* what = "a number") const;
  // Cell `column` as a whole number within ±2⁵³ (a frame number, an id): 1e30 or 2.5 is an
  // error naming the line and column, not an undefined cast.
  std::int64_t whole(std::size_t column) const;
  // Cell `column` as an angle in radians within ±π (a head pose, a gaze): 1e308 is an
  // error naming the line and column, not an infinity written into a track.
  double angle(std::size_t column) const;
  // Throws unless the line has exactly the header's number of cells.
  void expect_header_width() const;
  // "file:line: column 'x_3': <what>".
  [[noreturn]] void fail(std::size_t column, const std::string& what) const;

 private:
  std::string_view text_;
  std::string source_;
  std::size_t pos_ = 0;
  std::int64_t line_no_ = 0;
  std::string_view line_;
  std::vector<std::string_view> cells_;
  std::vector<std::string> header_;
};

// A finite number, or nothing when `cell` is not one (no locale, a leading '+' allowed).
bool parse_number(std::string_view cell, double& out);

}  // namespace fapkit::csv
