// What an image file's header says, read without decoding it: so that a 45-byte file
// claiming 100000x100000 pixels costs nothing, in the readers that decode (player's
// read_image) and in those that only pass the bytes on (a glTF's embedded texture).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace fapkit {

struct ImageSize {
  std::int64_t width = 0, height = 0;
};

// The size a PNG, JPEG or BMP file's header claims; nullopt for other formats and for
// headers too broken to tell.
std::optional<ImageSize> claimed_image_size(std::string_view file_bytes);

// A PNG or JPEG file that can be passed on whole: its header names a size within
// limits() and the file ends as its format ends (PNG's IEND chunk, JPEG's EOI marker),
// so a truncated download is caught. Throws fapkit::Error naming `file` otherwise.
void check_image_file(std::string_view file_bytes, std::string_view file);

}  // namespace fapkit
