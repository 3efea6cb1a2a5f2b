#include <charconv>
#include <cmath>
#include <cstdint>
#include <ostream>

#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/text.h"
#include "fapkit/fap/fap_io.h"

namespace fapkit {
namespace {

std::string write_fap_named(const FapStream& s, std::string_view fallback_name) {
  if (!(s.fps >= kMinFapFps && s.fps <= kMaxFapFps)) {
    std::string fps;
    append_number(fps, s.fps);
    throw Error("the stream's frame rate " + fps +
                " is outside 0.01..1e6: no reader would take it");
  }
  std::string out;
  out.reserve(64 + s.frames.size() * (2 * kNumFaps + 8 + 5 * kNumFaps));
  out += "2.1 ";
  out += fap_header_name(s.name, fallback_name);
  out += ' ';
  append_number(out, s.fps);
  out += ' ';
  append_number(out, s.frames.size());
  out += '\n';
  for (const FapFrame& f : s.frames) {
    char mask[2 * kNumFaps];
    for (int i = 0; i < kNumFaps; ++i) {
      mask[2 * i] = f.mask.test(i) ? '1' : '0';
      mask[2 * i + 1] = ' ';
    }
    mask[2 * kNumFaps - 1] = '\n';
    out.append(mask, sizeof mask);
    append_number(out, f.number);
    if (f.mask.test(0)) {
      for (int v : {f.viseme.select1, f.viseme.select2, f.viseme.blend, f.viseme.def}) {
        out += ' ';
        append_number(out, v);
      }
    }
    if (f.mask.test(1)) {
      const Expression& e = f.expression;
      for (int v : {e.select1, e.intensity1, e.select2, e.intensity2, e.init_face, e.def}) {
        out += ' ';
        append_number(out, v);
      }
    }
    for (int i = 2; i < kNumFaps; ++i) {
      if (!f.mask.test(i)) continue;
      out += ' ';
      append_number(out, fap_integer(f.values[i]));
    }
    out += '\n';
  }
  return out;
}

}  // namespace

std::int32_t fap_integer(float value) {
  if (!(std::abs(value) < 2e9f)) return value > 0 ? INT32_MAX : value < 0 ? INT32_MIN : 0;
  return static_cast<std::int32_t>(std::lround(value));
}

std::string fap_header_name(std::string_view name, std::string_view fallback) {
  std::string token;
  bool gap = false;
  for (const char c : name) {
    const bool space = c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
    if (space) {
      gap = !token.empty();
      continue;
    }
    if (gap) token += '_';
    gap = false;
    token += c;
  }
  if (!token.empty()) return token;
  return fallback.empty() ? std::string("fapkit") : fap_header_name(fallback, {});
}

std::int64_t fap_values_rounded(const FapStream& s) {
  std::int64_t rounded = 0;
  for (const FapFrame& f : s.frames)
    for (int i = 2; i < kNumFaps; ++i)
      if (f.mask.test(i) && f.values[i] != std::round(f.values[i])) ++rounded;
  return rounded;
}

std::vector<std::string> fap_write_warnings(const FapStream& s) {
  std::vector<std::string> w;
  if (s.fps != std::floor(s.fps))
    w.push_back("frame rate " +
                [&] {
                  std::string t;
                  append_number(t, s.fps);
                  return t;
                }() +
                " is not an integer: players that read the header's fps as an integer "
                "(Greta, Xface) will misread it");
  return w;
}

std::string write_fap(const FapStream& s) { return write_fap_named(s, {}); }

void write_fap(std::ostream& out, const FapStream& stream) {
  const std::string text = write_fap(stream);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

void write_fap_file(const std::filesystem::path& path, const FapStream& stream) {
  write_file_atomic(path, write_fap_named(stream, path.stem().string()));
}

}  // namespace fapkit
