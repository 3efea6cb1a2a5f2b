// The one image reader: sizes are checked from the header, before decoding.
#include "fapkit/player/image_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "error_message.h"
#include "fapkit/base/error.h"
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
  l.image_pixels = std::int64_t{1} << 40;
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

// fapkit's own PNG writer (igzip): libpng, through OpenCV (it checks every chunk's CRC),
// reads back the same pixels, colour and grey, at odd sizes too.
TEST(WriteImage, PngsReadBackExactlyByLibpng) {
  for (const cv::Size size : {cv::Size(512, 512), cv::Size(37, 11), cv::Size(1, 1)}) {
    cv::Mat colour(size, CV_8UC3), grey(size, CV_8UC1);
    cv::randu(colour, 0, 256);
    colour(cv::Rect(0, 0, size.width, size.height / 2)).setTo(cv::Scalar(40, 50, 60));  // flat, as backgrounds are
    cv::randu(grey, 0, 256);
    for (const cv::Mat& image : {colour, grey}) {
      const std::vector<unsigned char> png = encode_png(image);
      const cv::Mat back = cv::imdecode(png, cv::IMREAD_UNCHANGED);
      ASSERT_EQ(back.type(), image.type()) << size;
      EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0) << size << " " << image.channels();
    }
  }
  // A 512² frame of the player's compresses: its flat half to nearly nothing.
  cv::Mat frame(512, 512, CV_8UC3, cv::Scalar(30, 30, 30));
  cv::circle(frame, {256, 256}, 150, cv::Scalar(120, 150, 200), cv::FILLED);
  EXPECT_LT(encode_png(frame).size(), 20000u);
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
