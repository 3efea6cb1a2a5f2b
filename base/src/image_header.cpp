#include "fapkit/base/image_header.h"

#include <cstring>
#include <string>

#include "fapkit/base/error.h"
#include "fapkit/base/limits.h"

namespace fapkit {
namespace {

std::uint32_t be16(std::string_view b, std::size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(b[at])) << 8 |
         static_cast<unsigned char>(b[at + 1]);
}
std::uint32_t be32(std::string_view b, std::size_t at) {
  return be16(b, at) << 16 | be16(b, at + 2);
}
std::uint32_t le32(std::string_view b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i)
    v = v << 8 | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
  return v;
}

std::optional<ImageSize> positive(std::int64_t width, std::int64_t height) {
  if (width <= 0 || height <= 0) return std::nullopt;
  return ImageSize{width, height};
}

}  // namespace

std::optional<ImageSize> claimed_image_size(std::string_view b) {
  if (b.size() >= 24 && b.substr(0, 8) == "\x89PNG\r\n\x1a\n" && b.substr(12, 4) == "IHDR")
    return positive(be32(b, 16), be32(b, 20));
  if (b.size() >= 26 && b.substr(0, 2) == "BM") {
    const auto h = static_cast<std::int32_t>(le32(b, 22));
    return positive(static_cast<std::int32_t>(le32(b, 18)),
                    h < 0 ? -static_cast<std::int64_t>(h) : h);
  }
  if (b.size() >= 4 && b.substr(0, 2) == "\xff\xd8") {
    // Walk the marker segments to the first start-of-frame (SOF0..SOF15 but DHT, JPG, DAC).
    std::size_t at = 2;
    while (at + 4 <= b.size()) {
      if (static_cast<unsigned char>(b[at]) != 0xff) return std::nullopt;
      const unsigned marker = static_cast<unsigned char>(b[at + 1]);
      if (marker == 0xff) {  // fill byte
        ++at;
        continue;
      }
      if (marker == 0x01 || (marker >= 0xd0 && marker <= 0xd8)) {  // no length
        at += 2;
        continue;
      }
      const std::uint32_t length = be16(b, at + 2);
      if (length < 2) return std::nullopt;
      if (marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc) {
        if (at + 9 > b.size()) return std::nullopt;
        return positive(be16(b, at + 7), be16(b, at + 5));
      }
      at += 2 + length;
    }
  }
  return std::nullopt;
}


void check_image_file(std::string_view b, std::string_view file) {
  const bool png = b.size() > 8 && std::memcmp(b.data(), "\x89PNG\r\n\x1a\n", 8) == 0;
  const bool jpeg = b.size() > 3 && static_cast<unsigned char>(b[0]) == 0xFF &&
                    static_cast<unsigned char>(b[1]) == 0xD8;
  if (!png && !jpeg) throw Error("not a PNG or JPEG file", std::string(file));
  const std::optional<ImageSize> size = claimed_image_size(b);
  if (!size) throw Error("the image's header is broken (no size in it)", std::string(file));
  check_image_size(size->width, size->height, file);
  // PNG ends with the IEND chunk (length 0, "IEND", its CRC); JPEG with EOI (FF D9),
  // which some writers follow with padding.
  const std::string_view end = b.substr(b.size() >= 12 ? b.size() - 12 : 0);
  std::string_view tail = b;
  while (!tail.empty() && tail.back() == '\0') tail.remove_suffix(1);
  const bool whole = png ? end.size() == 12 && end.substr(4, 4) == "IEND"
                         : tail.size() >= 2 && static_cast<unsigned char>(tail[tail.size() - 2]) == 0xFF &&
                               static_cast<unsigned char>(tail.back()) == 0xD9;
  if (!whole)
    throw Error(std::string("the ") + (png ? "PNG" : "JPEG") +
                    " file ends before its end marker (truncated?)",
                std::string(file));
}

}  // namespace fapkit
