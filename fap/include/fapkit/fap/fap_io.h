// The ASCII `.fap` file (version 2.x): reader and writer.
//
// The reader accepts the variants real writers produce (see ../shared/reference/FORMATS.md):
// versions 2.0–2.2, CRLF/LF, tabs, `#` comments anywhere, names with spaces or paths,
// 0/1-based or millisecond frame numbers, 69-token masks, one-value or multi-field
// FAP 1/2, headerless streams, per-frame masks, and stray lines before or between frames
// (a lone number, a timestamp, a word: skipped with a warning unless `strict`). Anything
// else, an empty file included, is a fapkit::Error naming the source and line. The writer produces
// standard 2.1 and keeps the mask it is given.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "fapkit/fap/stream.h"

namespace fapkit {

struct FapReadOptions {
  // One 2.0 writer stores 20× the FAP values; divide them back.
  bool values_x20 = false;
  // Refuse lines that are neither a header, a mask nor a value line, instead of
  // skipping them with a warning.
  bool strict = false;
};
// Streams longer than limits().frames are refused.

enum class FrameNumbering { Empty, ZeroBased, OneBased, Milliseconds, Constant, Irregular };
std::string_view to_string(FrameNumbering numbering);

// What the reader saw besides the stream itself.
struct FapReadReport {
  bool had_header = false;
  std::string version;                // header version token ("2.0", "2.1", …); empty without one
  std::int64_t declared_frames = -1;  // from the header; -1 without one
  FrameNumbering numbering = FrameNumbering::Empty;
  int fap1_fields = 0;                      // value tokens FAP 1 had (1 or 4); 0 if never masked
  int fap2_fields = 0;                      // value tokens FAP 2 had (1 or 6)
  std::vector<std::int64_t> skipped_lines;  // stray lines skipped (1-based line numbers)
  std::vector<std::string> warnings;        // "line 12: …" for oddities that were accepted
};

// Parses `text`; `source` names it in errors ("file.fap"). `report` may be null.
FapStream read_fap(std::string_view text, std::string_view source = "<memory>",
                   const FapReadOptions& options = {}, FapReadReport* report = nullptr);
FapStream read_fap(std::istream& in, std::string_view source = "<stream>",
                   const FapReadOptions& options = {}, FapReadReport* report = nullptr);
FapStream read_fap_file(const std::filesystem::path& path, const FapReadOptions& options = {},
                        FapReadReport* report = nullptr);

// The frame rates a .fap header may carry (the reader refuses others; the writer too,
// rather than write a file no reader takes): one frame in 100 s to a million a second.
inline constexpr double kMinFapFps = 0.01, kMaxFapFps = 1e6;

// Writes standard 2.1 in the form the strictest players read (Greta's C++ player scans
// the header with "%f %s %d %d" and every mask bit, frame number and value with "%d"):
// header "2.1 <name> <fps> <frames>" with the name as one token (fap_header_name), then
// per frame a 68-bit mask line and a value line of integers (FAP 1 as 4 fields, FAP 2 as
// 6; FAP values rounded to the nearest integer, as the standard's FAPs are). A stream
// with a one-token name and integer values reads back exactly: read(write(s)) == s; any
// stream's written text reads back to the same text.
std::string write_fap(const FapStream& stream);
// The header's name: `name` with each run of whitespace made one '_', or, when `name`
// has no other character, `fallback` made so, or "fapkit".
std::string fap_header_name(std::string_view name, std::string_view fallback = {});
// A FAP value as written: rounded to the nearest integer (saturating).
std::int32_t fap_integer(float value);
// What a strict reader of the written file would get wrong (a frame rate that is not an
// integer); empty when nothing.
std::vector<std::string> fap_write_warnings(const FapStream& stream);
// How many masked FAP values are not integers (the .fap file holds them rounded).
std::int64_t fap_values_rounded(const FapStream& stream);
void write_fap(std::ostream& out, const FapStream& stream);
// Writes to a temporary file beside `path`, then renames: never a half-written file. A
// stream without a name is named after the file (its stem).
void write_fap_file(const std::filesystem::path& path, const FapStream& stream);

}  // namespace fapkit
