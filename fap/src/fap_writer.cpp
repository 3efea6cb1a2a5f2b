#include <charconv>
#include <cmath>
#include <ostream>

#include "fapkit/fap/error.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/fap/file_io.h"

namespace fapkit {
namespace {

template <typename T>
void append_number(std::string& out, T v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, end);
}

// FAP values are integers in nearly every file: print those as integers (the same
// text the shortest float form gives, faster), anything else in shortest form.
void append_value(std::string& out, float v) {
  const auto i = static_cast<std::int32_t>(v);
  if (static_cast<float>(i) == v && i > -10'000'000 && i < 10'000'000 && !(v == 0 && std::signbit(v)))
    append_number(out, i);
  else
    append_number(out, v);
}

}  // namespace

std::string write_fap(const FapStream& s) {
  std::string out;
  out.reserve(64 + s.frames.size() * (2 * kNumFaps + 8 + 5 * kNumFaps));
  std::string name = s.name;
  for (char& c : name)
    if (c == '\n' || c == '\r') c = ' ';  // the header is one line
  out += "2.1 ";
  out += name;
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
      append_value(out, f.values[i]);
    }
    out += '\n';
  }
  return out;
}

void write_fap(std::ostream& out, const FapStream& stream) {
  const std::string text = write_fap(stream);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

void write_fap_file(const std::filesystem::path& path, const FapStream& stream) {
  write_file_atomic(path, write_fap(stream));
}

}  // namespace fapkit
