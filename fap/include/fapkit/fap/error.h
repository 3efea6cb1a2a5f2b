// fapkit's exception types. `Error`: bad input or a broken contract (the command line
// exits 2). `Failure`, an `Error` too: the input was fine but the machine failed — a
// full disk, a file that could not be written or moved into place, an OpenGL context
// that could not be made, an encoder that failed (the command line exits 1).
//
// The message names the file and line of the input at fault when there is one:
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

class Failure : public Error {
 public:
  using Error::Error;
};

}  // namespace fapkit
