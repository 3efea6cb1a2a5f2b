// Reading photos and video frames: fapkit's one image reader.
//
// The size is read from the file's header and checked against limits().image_side
// before anything is decoded, so a small file claiming 100000x100000 pixels costs
// nothing; formats whose header claimed_image_size does not know (TIFF, WebP, …) are
// checked after decoding, within OpenCV's own 2^30-pixel guard.
#pragma once

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string_view>

namespace fapkit {

struct ImageSize {
  std::int64_t width = 0, height = 0;
};

// The size a PNG, JPEG or BMP file's header claims, read without decoding; nullopt for
// other formats and for headers too broken to tell (the decoder then reports them).
std::optional<ImageSize> claimed_image_size(std::string_view file_bytes);

// An 8-bit BGR image; throws fapkit::Error naming the file when it cannot read one.
cv::Mat read_image(const std::filesystem::path& path);

}  // namespace fapkit
