#include "fapkit/player/image_io.h"

#include <png.h>

#include <climits>
#include <cstdint>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <string_view>

// stb's decoder and JPEG writer, compiled into this file only (STB_*_STATIC), so that no
// other copy in the process (tinygltf brings one) can be mixed with this one.
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_NO_STDIO
#define STBI_FAILURE_USERMSG
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

#include "fapkit/fap/error.h"
#include "fapkit/fap/file_io.h"
#include "fapkit/fap/limits.h"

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

cv::Mat read_image(const std::filesystem::path& path) {
  const std::string bytes = read_file(path);
  if (bytes.size() > INT_MAX) throw Error("image file larger than 2 GiB", path.string());
  if (const auto size = claimed_image_size(bytes))
    check_image_size(size->width, size->height, path.string());
  int w = 0, h = 0, channels = 0;
  stbi_uc* rgb = stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()),
                                       static_cast<int>(bytes.size()), &w, &h, &channels, STBI_rgb);
  if (!rgb) throw Error("not an image fapkit can read (PNG, JPEG, BMP, TGA, GIF)", path.string());
  const std::unique_ptr<stbi_uc, void (*)(void*)> owned(rgb, stbi_image_free);
  check_image_size(w, h, path.string());
  cv::Mat bgr;
  cv::cvtColor(cv::Mat(h, w, CV_8UC3, rgb), bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

namespace {

// libpng's errors end up here: as an exception, not a longjmp across C++ frames.
[[noreturn]] void png_failed(png_structp, png_const_charp message) {
  throw Failure(std::string("PNG encoding failed: ") + message);
}

void png_append(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}

}  // namespace

std::vector<unsigned char> encode_png(const cv::Mat& image) {
  if (image.depth() != CV_8U || (image.channels() != 3 && image.channels() != 1))
    throw Failure("encode_png: an 8-bit BGR or grey image is expected");
  std::vector<unsigned char> out;
  out.reserve(image.total() * image.channels() / 2);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, png_failed, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw Failure("PNG encoding failed: out of memory");
  }
  try {
    png_set_write_fn(png, &out, png_append, nullptr);
    // The fast end of zlib, and one cheap filter (Sub) instead of trying all five per row:
    // frames compress nearly as well and encode several times faster.
    png_set_compression_level(png, 1);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    const bool colour = image.channels() == 3;
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols),
                 static_cast<png_uint_32>(image.rows), 8,
                 colour ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
    png_write_info(png, info);
    if (colour) png_set_bgr(png);
    for (int y = 0; y < image.rows; ++y)
      png_write_row(png, const_cast<png_bytep>(image.ptr<unsigned char>(y)));
    png_write_end(png, nullptr);
  } catch (...) {
    png_destroy_write_struct(&png, &info);
    throw;
  }
  png_destroy_write_struct(&png, &info);
  return out;
}

void write_image(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  const std::string ext = path.extension().string();
  if (ext == ".png") {
    bytes = encode_png(image);
  } else if (ext == ".jpg" || ext == ".jpeg") {
    if (image.type() != CV_8UC3)
      throw Failure("JPEG: an 8-bit BGR image is expected", path.string());
    cv::Mat rgb;
    cv::cvtColor(image, rgb, cv::COLOR_BGR2RGB);
    constexpr int kJpegQuality = 92;
    const auto append = [](void* context, void* data, int size) {
      auto* b = static_cast<std::vector<unsigned char>*>(context);
      b->insert(b->end(), static_cast<unsigned char*>(data),
                static_cast<unsigned char*>(data) + size);
    };
    if (!stbi_write_jpg_to_func(append, &bytes, rgb.cols, rgb.rows, 3, rgb.data, kJpegQuality))
      throw Failure("JPEG encoding failed", path.string());
  } else {
    throw Error("unknown image format '" + ext + "' (expected .png or .jpg)", path.string());
  }
  write_file_atomic(path,
                    std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace fapkit
