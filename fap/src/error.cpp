#include "fapkit/fap/error.h"

namespace fapkit {
namespace {

std::string compose(const std::string& what, const std::string& file, std::int64_t line) {
  if (file.empty()) return what;
  if (line <= 0) return file + ": " + what;
  return file + ":" + std::to_string(line) + ": " + what;
}

}  // namespace

Error::Error(const std::string& what, std::string file, std::int64_t line)
    : std::runtime_error(compose(what, file, line)),
      file_(std::move(file)),
      line_(line),
      reason_(what) {}

}  // namespace fapkit
