// The one exception type of fapkit: bad input or a broken contract.
//
// Its message names the file and line of the input at fault when there is one:
//   "anger.fap:12: expected 68 mask bits, found 40"
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace fapkit {

class Error : public std::runtime_error {
 public:
  // `file` may be empty (no file involved); `line` is 1-based, 0 when unknown.
  explicit Error(const std::string& what, std::string file = {}, std::int64_t line = 0);

  const std::string& file() const noexcept { return file_; }
  std::int64_t line() const noexcept { return line_; }
  // The message without the "file:line: " prefix.
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string file_;
  std::int64_t line_;
  std::string reason_;
};

}  // namespace fapkit
