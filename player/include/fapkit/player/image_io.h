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

#include "fapkit/base/image_header.h"  // claimed_image_size

namespace fapkit {

// An 8-bit BGR image; throws fapkit::Error naming the file when it cannot read one.
cv::Mat read_image(const std::filesystem::path& path);

// PNG bytes of an 8-bit BGR or grey image at zlib level 1 with the Sub filter (fast);
// throws fapkit::Failure on failure.
std::vector<unsigned char> encode_png(const cv::Mat& image);

// Before any work: `path` can take write_image's output — .png, .jpg or .jpeg, in a
// folder that exists. Throws fapkit::Error naming `path` and `what` ("--overlay").
void check_image_path(const std::filesystem::path& path, std::string_view what);

// Writes an image atomically, PNG or JPEG (quality 92) by extension.
void write_image(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace fapkit
