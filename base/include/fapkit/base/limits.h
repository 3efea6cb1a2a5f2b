// How much fapkit agrees to read: the limits that protect memory and time from broken or
// hostile input. One process-wide set, read by every parser and image reader, so a limit
// means the same everywhere; the command line raises them (`fapkit --max-frames N …`).
//
// Each check throws fapkit::Error naming the file, the size found, the limit and the
// option that raises it:
//   "big.fap:2000003: too many frames (1000001; the limit is 1000000, raise it with --max-frames)"
#pragma once

#include <cstdint>
#include <string_view>

namespace fapkit {

struct Limits {
  std::uint64_t file_bytes = std::uint64_t{1} << 30;  // one input file (1 GiB)
  std::int64_t frames = 1'000'000;    // a stream, track, animation or video (11 h at 25 fps)
  std::int64_t vertices = 1'000'000;  // a face model
  std::int64_t image_side = 16'384;   // pixels per side of an image, video frame or declared size
  // Pixels of one image or frame: 50 MP (a 48 MP phone photo) decodes to 150 MB; the
  // 16384² the side limit allows would be 805 MB from a 300 KB PNG.
  std::int64_t image_pixels = 50'000'000;
};

// The limits in force; set_limits replaces them (call it before work starts: it is not
// synchronised with readers on other threads).
const Limits& limits();
void set_limits(const Limits& limits);

// Throw unless the count is within the limit. `line` 0 when unknown. Cheap when within
// it (no allocation): the .fap reader calls check_frames once per frame.
void check_frames(std::int64_t frames, std::string_view file, std::int64_t line = 0);
void check_vertices(std::int64_t vertices, std::string_view file, std::int64_t line = 0);
void check_image_size(std::int64_t width, std::int64_t height, std::string_view file,
                      std::int64_t line = 0);
void check_file_bytes(std::uint64_t bytes, std::string_view file);

}  // namespace fapkit
