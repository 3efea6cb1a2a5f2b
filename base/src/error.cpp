#include "fapkit/base/error.h"

#include <cstdio>

namespace fapkit {
namespace {

std::string compose(const std::string& what, const std::string& file, std::int64_t line) {
  if (file.empty()) return what;
  if (line <= 0) return file + ": " + what;
  return file + ":" + std::to_string(line) + ": " + what;
}

// The length of the well-formed UTF-8 character at s[i] that is not a C1 control
// (U+0080–U+009F, which some terminals obey like ESC), or 0.
std::size_t printable_utf8(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const unsigned char c = b(0);
  const std::size_t n = c >= 0xF0 && c <= 0xF4 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 && c < 0xE0 ? 2 : 0;
  if (n == 0 || c > 0xF4 || i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((b(k) & 0xC0) != 0x80) return 0;
  if (n == 2 && c == 0xC2 && b(1) < 0xA0) return 0;  // C1 controls
  return n;
}

}  // namespace

std::string printable(std::string_view text, std::size_t max_bytes) {
  std::string out;
  std::size_t i = 0;
  for (; i < text.size() && out.size() < max_bytes; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
    } else if (const std::size_t n = c >= 0x80 ? printable_utf8(text, i) : 0; n > 0) {
      out.append(text.substr(i, n));
      i += n - 1;
    } else {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\x%02X", c);
      out += esc;
    }
  }
  if (i < text.size()) out += "… (" + std::to_string(text.size() - i) + " more bytes)";
  return out;
}

Error::Error(const std::string& what, std::string file, std::int64_t line)
    : std::runtime_error(compose(printable(what), printable(file, 512), line)),
      file_(std::move(file)),
      line_(line),
      reason_(printable(what)) {}

}  // namespace fapkit
