// The ASCII `.fap` file (version 2.x): reader and writer.
//
// The reader accepts the variants real writers produce (see ../shared/reference/FORMATS.md):
// versions 2.0–2.2, CRLF/LF, tabs, `#` comments anywhere, names with spaces or paths,
// 0/1-based or millisecond frame numbers, 69-token masks, one-value or multi-field
// FAP 1/2, headerless streams, per-frame masks. Anything else is a fapkit::Error naming
// the source and line. The writer produces standard 2.1 and keeps the mask it is given.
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
  int fap1_fields = 0;  // value tokens FAP 1 had (1 or 4); 0 if never masked
  int fap2_fields = 0;  // value tokens FAP 2 had (1 or 6)
  std::vector<std::string> warnings;  // "line 12: …" for oddities that were accepted
};

// Parses `text`; `source` names it in errors ("file.fap"). `report` may be null.
FapStream read_fap(std::string_view text, std::string_view source = "<memory>",
                   const FapReadOptions& options = {}, FapReadReport* report = nullptr);
FapStream read_fap(std::istream& in, std::string_view source = "<stream>",
                   const FapReadOptions& options = {}, FapReadReport* report = nullptr);
FapStream read_fap_file(const std::filesystem::path& path, const FapReadOptions& options = {},
                        FapReadReport* report = nullptr);

// Writes standard 2.1: header, then per frame a 68-bit mask line and a value line
// (FAP 1 as 4 fields, FAP 2 as 6). Values print in the shortest form that reads back
// to the same float, so read(write(s)) == s.
std::string write_fap(const FapStream& stream);
void write_fap(std::ostream& out, const FapStream& stream);
// Writes to a temporary file beside `path`, then renames: never a half-written file.
void write_fap_file(const std::filesystem::path& path, const FapStream& stream);

}  // namespace fapkit
