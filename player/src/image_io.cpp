#include "fapkit/player/image_io.h"

#include <isa-l/crc.h>
#include <isa-l/igzip_lib.h>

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

#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/limits.h"
#include "fapkit/base/output_plan.h"

namespace fapkit {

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

void put_u32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<unsigned char>(v >> shift));
}

// One PNG chunk: length, type, data, and the CRC of type and data.
void put_chunk(std::vector<unsigned char>& out, const char (&type)[5], const unsigned char* data,
               std::size_t size) {
  put_u32(out, static_cast<std::uint32_t>(size));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data, data + size);
  put_u32(out, crc32_gzip_refl(0, out.data() + start, size + 4));  // PNG's CRC is gzip's
}

}  // namespace

std::vector<unsigned char> encode_png(const cv::Mat& image) {
  if (image.depth() != CV_8U || (image.channels() != 3 && image.channels() != 1))
    throw Failure("encode_png: an 8-bit BGR or grey image is expected");
  const int channels = image.channels();
  const std::size_t stride = static_cast<std::size_t>(image.cols) * static_cast<std::size_t>(channels);
  // Each row filtered with Up (the byte above subtracted: one cheap filter, not a search
  // over all five per row; a face's rows resemble the row above), BGR stored as RGB; then
  // one zlib stream by ISA-L's igzip at level 1. On a 512² head frame: 1.0 ms and 119 kB,
  // against 4.6 ms (110 kB) for libdeflate's fastest level and 7–10 ms (137 kB) for
  // libpng with zlib at level 1 — encoding no longer holds the player back.
  std::vector<unsigned char> raw(static_cast<std::size_t>(image.rows) * (stride + 1));
  for (int y = 0; y < image.rows; ++y) {
    unsigned char* r = &raw[static_cast<std::size_t>(y) * (stride + 1)];
    const unsigned char* p = image.ptr<unsigned char>(y);
    const unsigned char* above = y > 0 ? image.ptr<unsigned char>(y - 1) : nullptr;
    *r++ = 2;  // Up
    if (channels == 3) {
      for (int x = 0; x < image.cols; ++x, p += 3, r += 3) {
        const unsigned char* q = above ? above + 3 * x : nullptr;
        r[0] = static_cast<unsigned char>(p[2] - (q ? q[2] : 0));
        r[1] = static_cast<unsigned char>(p[1] - (q ? q[1] : 0));
        r[2] = static_cast<unsigned char>(p[0] - (q ? q[0] : 0));
      }
    } else {
      for (std::size_t x = 0; x < stride; ++x)
        r[x] = static_cast<unsigned char>(p[x] - (above ? above[x] : 0));
    }
  }
  std::vector<unsigned char> idat(raw.size() + raw.size() / 16 + 1024);
  thread_local std::vector<std::uint8_t> level_buffer(ISAL_DEF_LVL1_DEFAULT);
  isal_zstream z;
  isal_deflate_init(&z);
  z.end_of_stream = 1;
  z.flush = NO_FLUSH;
  z.level = 1;
  z.level_buf = level_buffer.data();
  z.level_buf_size = static_cast<std::uint32_t>(level_buffer.size());
  z.gzip_flag = IGZIP_ZLIB;
  z.next_in = raw.data();
  z.avail_in = static_cast<std::uint32_t>(raw.size());
  z.next_out = idat.data();
  z.avail_out = static_cast<std::uint32_t>(idat.size());
  if (isal_deflate(&z) != COMP_OK || z.internal_state.state != ZSTATE_END)
    throw Failure("PNG encoding failed: the compressed frame did not fit");
  const std::size_t packed = z.total_out;
  std::vector<unsigned char> out;
  out.reserve(packed + 64);
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  out.insert(out.end(), kSignature, kSignature + 8);
  std::vector<unsigned char> ihdr;
  put_u32(ihdr, static_cast<std::uint32_t>(image.cols));
  put_u32(ihdr, static_cast<std::uint32_t>(image.rows));
  ihdr.insert(ihdr.end(), {8, static_cast<unsigned char>(channels == 3 ? 2 : 0), 0, 0, 0});
  put_chunk(out, "IHDR", ihdr.data(), ihdr.size());
  put_chunk(out, "IDAT", idat.data(), packed);
  put_chunk(out, "IEND", kSignature, 0);  // no data
  return out;
}

void check_image_path(const std::filesystem::path& path, std::string_view what) {
  const std::string ext = path.extension().string();
  if (ext != ".png" && ext != ".jpg" && ext != ".jpeg")
    throw Error(std::string(what) + ": unknown image format '" + ext + "' (expected .png or .jpg)",
                path.string());
  check_writable(path, what);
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
