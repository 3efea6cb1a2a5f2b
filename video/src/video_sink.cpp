// libfapkit_video: the video sink through OpenCV's FFmpeg backend, in a library of its
// own so that only a process that writes a video loads videoio (and FFmpeg, GStreamer).
// make_video_sink (sinks.cpp) opens it.
#include <opencv2/videoio.hpp>

#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/output_plan.h"
#include "fapkit/player/sinks.h"

namespace fs = std::filesystem;

namespace fapkit {
namespace {

class VideoSink final : public FrameSink {
 public:
  VideoSink(fs::path file, double fps, cv::Size size) : file_(std::move(file)) {
    const std::string ext = file_.extension().string();
    std::vector<int> fourccs;
    if (ext == ".mp4") {
      // H.264 plays in browsers; MPEG-4 Part 2 is the fallback where libx264 is missing.
      fourccs = {cv::VideoWriter::fourcc('a', 'v', 'c', '1'),
                 cv::VideoWriter::fourcc('m', 'p', '4', 'v')};
    } else if (ext == ".avi") {
      fourccs = {cv::VideoWriter::fourcc('M', 'J', 'P', 'G')};
    } else if (ext == ".mkv") {
      fourccs = {cv::VideoWriter::fourcc('F', 'F', 'V', '1')};
    } else {
      throw Error("unknown video format '" + ext + "' (expected .mp4, .avi or .mkv, or a folder)",
                  file_.string());
    }
    check_writable(file_);
    tmp_ = temp_path_beside(file_);
    for (int fourcc : fourccs) {
      if (writer_.open(tmp_.string(), cv::CAP_FFMPEG, fourcc, fps, size)) {
        codec_ = std::string{
            static_cast<char>(fourcc & 255), static_cast<char>((fourcc >> 8) & 255),
            static_cast<char>((fourcc >> 16) & 255), static_cast<char>((fourcc >> 24) & 255)};
        break;
      }
    }
    if (codec_.empty()) {
      // A folder the user may not write to (OpenCV says only that it failed) is the user's
      // to fix; otherwise it is FFmpeg's.
      write_file_here(tmp_, "", file_);
      std::error_code ec;
      fs::remove(tmp_, ec);
      throw Failure("OpenCV's FFmpeg backend cannot write this file", file_.string());
    }
  }
  ~VideoSink() override {
    if (!closed_) {
      writer_.release();
      std::error_code ec;
      fs::remove(tmp_, ec);
    }
  }
  void write(const cv::Mat& bgr) override {
    writer_.write(bgr);
    ++frames_;
  }
  void close() override {
    writer_.release();
    // OpenCV's writer reports no write errors (a full disk leaves a truncated file and
    // says nothing): the file is read back, and must hold the frames written.
    cv::VideoCapture check(tmp_.string(), cv::CAP_FFMPEG);
    const double count = check.isOpened() ? check.get(cv::CAP_PROP_FRAME_COUNT) : 0;
    cv::Mat first;
    const bool readable = check.isOpened() && check.read(first) && !first.empty();
    check.release();
    if (frames_ > 0 && (!readable || count < 0.9 * static_cast<double>(frames_)))
      throw Failure("the video was not written whole (" + std::to_string(static_cast<long>(count)) +
                        " of " + std::to_string(frames_) + " frames readable; disk full?)",
                    file_.string());
    move_into_place(tmp_, file_);
    closed_ = true;
  }
  std::string description() const override { return file_.string() + " (" + codec_ + ")"; }

 private:
  fs::path file_, tmp_;
  std::string codec_;
  cv::VideoWriter writer_;
  long frames_ = 0;
  bool closed_ = false;
};

}  // namespace
}  // namespace fapkit

// The library's entry point: a new sink, owned by the caller; throws fapkit::Error.
extern "C" fapkit::FrameSink* fapkit_make_video_sink(const std::filesystem::path& file, double fps,
                                                     cv::Size size) {
  return new fapkit::VideoSink(file, fps, size);
}
