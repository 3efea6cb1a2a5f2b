// fapkit's exception types. `Error`: bad input or a broken contract (the command line
// exits 2). `Failure`, an `Error` too: the input was fine but the machine failed — a
// full disk, a file that could not be written or moved into place, an OpenGL context
// that could not be made, an encoder that failed (the command line exits 1).
//
// The message names the file and line of the input at fault when there is one:
//   "anger.fap:12: expected 68 mask bits, found 40"
// and is safe to print: whatever it echoes of an input is made printable(), so a file
// cannot write terminal escapes through an error, nor a 10 MB line.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace fapkit {

// `text` as it may reach a terminal: control bytes, C1 controls and malformed UTF-8 as
// \xNN, well-formed UTF-8 kept, cut after `max_bytes` with a note of how much more.
std::string printable(std::string_view text, std::size_t max_bytes = 2000);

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

// Runs `f`; an Error that names no file is thrown again naming `file`, the input at
// fault ("no face found" → "photo.png: no face found"). Failures pass unchanged.
template <class F>
auto naming(const std::string& file, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const Failure&) {
    throw;
  } catch (const Error& e) {
    if (!e.file().empty()) throw;
    throw Error(e.reason(), file);
  }
}

}  // namespace fapkit
