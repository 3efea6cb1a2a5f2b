// fapkit's one image reader and writer: PNG, JPEG (and BMP, TGA, GIF to read) through
// stb_image (reading, JPEG writing) and fapkit's own PNG writer (ISA-L's igzip deflates),
// not OpenCV's imgcodecs, which would bring GDAL and a hundred shared libraries into every
// process that shows a picture.
//
// The size is read from the file's header and checked against limits().image_side
// before anything is decoded, so a small file claiming 100000x100000 pixels costs
// nothing; other formats are checked after decoding.
#pragma once

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string_view>
#include <vector>

namespace fapkit {

struct ImageSize {
  std::int64_t width = 0, height = 0;
};

// The size a PNG, JPEG or BMP file's header claims, read without decoding; nullopt for
// other formats and for headers too broken to tell (the decoder then reports them).
std::optional<ImageSize> claimed_image_size(std::string_view file_bytes);

// An 8-bit BGR image; throws fapkit::Error naming the file when it cannot read one.
cv::Mat read_image(const std::filesystem::path& path);

// PNG bytes of an 8-bit BGR or grey image at zlib level 1 with the Sub filter (fast);
// throws fapkit::Failure on failure.
std::vector<unsigned char> encode_png(const cv::Mat& image);

// Writes an image atomically, PNG or JPEG (quality 92) by extension.
void write_image(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace fapkit
