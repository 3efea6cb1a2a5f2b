#include "fapkit/base/limits.h"

#include "fapkit/base/error.h"

namespace fapkit {
namespace {

Limits g_limits;

// "too many frames (1000001; the limit is 1000000, raise it with --max-frames)"
[[noreturn]] void exceeded(const std::string& what, const std::string& found,
                           const std::string& limit, const char* option, std::string_view file,
                           std::int64_t line) {
  throw Error(what + " (" + found + "; the limit is " + limit + ", raise it with " + option + ")",
              std::string(file), line);
}

}  // namespace

const Limits& limits() { return g_limits; }
void set_limits(const Limits& limits) { g_limits = limits; }

void check_frames(std::int64_t frames, std::string_view file, std::int64_t line) {
  if (frames > g_limits.frames)
    exceeded("too many frames", std::to_string(frames), std::to_string(g_limits.frames),
             "--max-frames", file, line);
}

void check_vertices(std::int64_t vertices, std::string_view file, std::int64_t line) {
  if (vertices > g_limits.vertices)
    exceeded("too many vertices", std::to_string(vertices), std::to_string(g_limits.vertices),
             "--max-vertices", file, line);
}

void check_image_size(std::int64_t width, std::int64_t height, std::string_view file,
                      std::int64_t line) {
  if (width <= 0 || height <= 0)
    throw Error(
        "image size " + std::to_string(width) + "x" + std::to_string(height) + " is not positive",
        std::string(file), line);
  if (width > g_limits.image_side || height > g_limits.image_side)
    exceeded("image too large", std::to_string(width) + "x" + std::to_string(height),
             std::to_string(g_limits.image_side) + " pixels per side", "--max-image-size", file,
             line);
  if (width > g_limits.image_pixels / height)  // width × height could overflow
    exceeded("image too large", std::to_string(width) + "x" + std::to_string(height),
             std::to_string(g_limits.image_pixels) + " pixels", "--max-image-pixels", file, line);
}

void check_file_bytes(std::uint64_t bytes, std::string_view file) {
  if (bytes > g_limits.file_bytes)
    exceeded("file too large", std::to_string(bytes) + " bytes",
             std::to_string(g_limits.file_bytes) + " bytes", "--max-file-size", file, 0);
}

}  // namespace fapkit
