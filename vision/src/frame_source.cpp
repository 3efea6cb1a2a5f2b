// FrameSource (track.h): a video file or a folder of frames, checked as it is read.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "fapkit/base/error.h"
#include "fapkit/base/limits.h"
#include "fapkit/base/output_plan.h"
#include "fapkit/player/image_io.h"
#include "fapkit/vision/track.h"

namespace fs = std::filesystem;

namespace fapkit {

struct FrameSource::Impl {
  std::string input;
  std::vector<std::string> warnings;
  cv::VideoCapture video;
  std::vector<fs::path> files;
  std::size_t next = 0;
  int index = -1;
  bool ended = false;  // the end came before the frame count the header declares
  cv::Size size;       // the first frame's: every frame has it
};

FrameSource::FrameSource(const std::string& input) : impl_(std::make_unique<Impl>()) {
  impl_->input = input;
  std::error_code ec;
  if (fs::is_directory(input, ec)) {
    for (const auto& e : fs::directory_iterator(input)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(),
                     [](unsigned char c) { return std::tolower(c); });
      if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp")
        impl_->files.push_back(e.path());
    }
    if (impl_->files.empty()) throw Error("folder holds no .png/.jpg/.bmp frames", input);
    check_frames(static_cast<std::int64_t>(impl_->files.size()), input);
    std::sort(impl_->files.begin(), impl_->files.end());
    // The number at the end of each name (frame_00012.png → 12), if every name has one.
    auto number = [](const fs::path& p) -> long long {
      const std::string stem = p.stem().string();
      std::size_t b = stem.size();
      while (b > 0 && std::isdigit(static_cast<unsigned char>(stem[b - 1]))) --b;
      return b == stem.size() || stem.size() - b > 15 ? -1 : std::stoll(stem.substr(b));
    };
    bool numbered = true;
    for (const auto& f : impl_->files) numbered &= number(f) >= 0;
    if (numbered) {
      auto by_number = impl_->files;
      std::stable_sort(by_number.begin(), by_number.end(),
                       [&](const fs::path& a, const fs::path& b) { return number(a) < number(b); });
      if (by_number != impl_->files) {
        impl_->warnings.push_back(
            "frames taken in the order of their numbers, not their names (e.g. " +
            by_number[1].filename().string() + " after " + by_number[0].filename().string() + ")");
        impl_->files = by_number;
      }
      for (std::size_t i = 1; i < impl_->files.size(); ++i) {
        const long long gap = number(impl_->files[i]) - number(impl_->files[i - 1]);
        if (gap > 1)
          impl_->warnings.push_back(impl_->files[i].filename().string() + ": " +
                                    std::to_string(gap - 1) +
                                    " frame(s) missing before it (dropped?)");
        else if (gap == 0)
          impl_->warnings.push_back(impl_->files[i].filename().string() +
                                    ": same frame number as " +
                                    impl_->files[i - 1].filename().string());
      }
    }
    count_ = static_cast<int>(impl_->files.size());
    return;
  }
  if (!fs::exists(input, ec)) throw Error("cannot open for reading", input);
  if (!fs::is_regular_file(input, ec))
    throw Error("is not a regular file (a FIFO, a device or a socket)", input);
  check_file_bytes(fs::file_size(input, ec), input);
  note_input(input);
  if (!impl_->video.open(input, cv::CAP_FFMPEG))
    throw Error("not a video OpenCV's FFmpeg backend can read", input);
  // The size the container declares, before the first frame is decoded (0 when unknown).
  const auto width = static_cast<std::int64_t>(impl_->video.get(cv::CAP_PROP_FRAME_WIDTH));
  const auto height = static_cast<std::int64_t>(impl_->video.get(cv::CAP_PROP_FRAME_HEIGHT));
  if (width > 0 && height > 0) check_image_size(width, height, input);
  const double fps = impl_->video.get(cv::CAP_PROP_FPS);
  if (fps > 0 && fps < 1000) fps_ = fps;
  const double n = impl_->video.get(cv::CAP_PROP_FRAME_COUNT);
  if (n > 0) count_ = static_cast<int>(n);
}

FrameSource::~FrameSource() = default;

bool FrameSource::next(cv::Mat& frame) {
  Impl& s = *impl_;
  if (!s.files.empty()) {
    if (s.next >= s.files.size()) return false;
    frame = read_image(s.files[s.next]);
    ++s.next;
    ++s.index;
    if (s.index == 0) s.size = frame.size();
    if (frame.size() != s.size)
      throw Error("the frame is " + std::to_string(frame.cols) + "x" + std::to_string(frame.rows) +
                      ", the folder's first (" + s.files[0].filename().string() + ") " +
                      std::to_string(s.size.width) + "x" + std::to_string(s.size.height) +
                      ": a video's frames have one size",
                  s.files[s.next - 1].string());
    return true;
  }
  if (!s.video.read(frame) || frame.empty()) {
    if (count_ > s.index + 1 && !s.ended) {
      s.warnings.push_back(s.input + ": ended after " + std::to_string(s.index + 1) + " of the " +
                           std::to_string(count_) + " frames its header declares (truncated?)");
      s.ended = true;
    }
    return false;
  }
  ++s.index;
  check_frames(s.index + 1, s.input);
  return true;
}

const std::vector<std::string>& FrameSource::warnings() const { return impl_->warnings; }
const std::string& FrameSource::input() const { return impl_->input; }

std::string FrameSource::current_name() const {
  if (!impl_->files.empty() && impl_->next > 0)
    return impl_->files[impl_->next - 1].filename().string();
  return "frame " + std::to_string(impl_->index);
}

}  // namespace fapkit
