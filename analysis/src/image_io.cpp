#include "fapkit/analysis/image_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <climits>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <string_view>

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

// libpng and libjpeg print their own complaints ("libpng error: …") to stderr before
// OpenCV returns an empty image; fapkit reports the failure itself, in one line naming
// the file, so while a decoder runs stderr goes to /dev/null.
class QuietStderr {
 public:
  QuietStderr() : lock_(mutex()) {
    std::fflush(stderr);
    saved_ = ::dup(STDERR_FILENO);
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null >= 0) {
      ::dup2(null, STDERR_FILENO);
      ::close(null);
    }
  }
  ~QuietStderr() {
    if (saved_ < 0) return;
    std::fflush(stderr);
    ::dup2(saved_, STDERR_FILENO);
    ::close(saved_);
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  int saved_ = -1;
};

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
  const cv::Mat buf(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
  cv::Mat img;
  {
    const QuietStderr quiet;
    img = cv::imdecode(buf, cv::IMREAD_COLOR);
  }
  if (img.empty()) throw Error("not an image OpenCV can read (PNG, JPEG, …)", path.string());
  check_image_size(img.cols, img.rows, path.string());
  return img;
}

}  // namespace fapkit
