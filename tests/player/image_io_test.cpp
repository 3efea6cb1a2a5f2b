// The one image reader: sizes are checked from the header, before decoding.
#include "fapkit/player/image_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "error_message.h"
#include "fapkit/fap/error.h"
#include "scoped_limits.h"

namespace fapkit {
namespace {

namespace fs = std::filesystem;

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("fapkit_image_" + std::to_string(::getpid()) + "_" + name);
}

std::string message_of(const fs::path& p) {
  return test::message_of([&] { read_image(p); });
}

void put_be32(std::string& s, std::uint32_t v) {
  for (int i = 3; i >= 0; --i) s += static_cast<char>((v >> (8 * i)) & 0xff);
}

// 33 bytes: the PNG signature and an IHDR chunk claiming width x height RGB pixels; no
// image data follows (decoding it would need width*height*3 bytes).
std::string png_header(std::uint32_t width, std::uint32_t height) {
  std::string s = "\x89PNG\r\n\x1a\n";
  put_be32(s, 13);
  s += "IHDR";
  put_be32(s, width);
  put_be32(s, height);
  s += std::string("\x08\x02\x00\x00\x00", 5);
  put_be32(s, 0);  // CRC, not checked by the size probe
  return s;
}

TEST(ReadImage, ClaimedSizeIsRefusedBeforeDecoding) {
  const fs::path p = temp("huge.png");
  std::ofstream(p, std::ios::binary) << png_header(100000, 100000);
  EXPECT_EQ(message_of(p),
            p.string() +
                ": image too large (100000x100000; the limit is 16384 pixels per side, raise it "
                "with --max-image-size)");
  Limits l;
  l.image_side = 200000;
  const test::ScopedLimits scoped(l);
  // Past the limit the decoder runs, and finds no data.
  EXPECT_EQ(message_of(p), p.string() + ": not an image fapkit can read (PNG, JPEG, BMP, TGA, GIF)");
  fs::remove(p);
}

TEST(ReadImage, ReadsRealImagesWithinTheLimit) {
  const fs::path p = temp("small.png");
  cv::Mat img(20, 30, CV_8UC3, cv::Scalar(10, 20, 30));
  ASSERT_TRUE(cv::imwrite(p.string(), img));
  const cv::Mat back = read_image(p);
  EXPECT_EQ(back.cols, 30);
  EXPECT_EQ(back.rows, 20);
  EXPECT_EQ(back.at<cv::Vec3b>(5, 5), cv::Vec3b(10, 20, 30));
  Limits l;
  l.image_side = 25;
  const test::ScopedLimits scoped(l);
  EXPECT_NE(message_of(p).find("image too large (30x20; the limit is 25"), std::string::npos);
  fs::remove(p);
}

TEST(ClaimedImageSize, ReadsPngJpegAndBmpHeaders) {
  const cv::Mat img(20, 30, CV_8UC3, cv::Scalar(10, 20, 30));
  for (const char* ext : {".png", ".jpg", ".bmp"}) {
    SCOPED_TRACE(ext);
    std::vector<unsigned char> bytes;
    ASSERT_TRUE(cv::imencode(ext, img, bytes));
    const auto size = claimed_image_size(
        std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
    ASSERT_TRUE(size.has_value());
    EXPECT_EQ(size->width, 30);
    EXPECT_EQ(size->height, 20);
    // Cut before the size: nothing claimed, nothing read past the end.
    EXPECT_FALSE(
        claimed_image_size(std::string_view(reinterpret_cast<const char*>(bytes.data()), 12))
            .has_value());
  }
  EXPECT_FALSE(claimed_image_size("GIF89a....").has_value());
  EXPECT_FALSE(claimed_image_size(png_header(0, 5)).has_value());
  const auto huge = claimed_image_size(png_header(100000, 70000));
  ASSERT_TRUE(huge.has_value());
  EXPECT_EQ(huge->width, 100000);
  EXPECT_EQ(huge->height, 70000);
}

TEST(ReadImage, MissingAndGarbageFilesNameTheFile) {
  EXPECT_EQ(message_of("/nonexistent/x.png"), "/nonexistent/x.png: cannot open for reading");
  const fs::path p = temp("garbage.png");
  std::ofstream(p, std::ios::binary) << "not an image at all";
  EXPECT_EQ(message_of(p), p.string() + ": not an image fapkit can read (PNG, JPEG, BMP, TGA, GIF)");
  fs::remove(p);
}

}  // namespace
}  // namespace fapkit
