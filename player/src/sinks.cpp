#include "fapkit/player/sinks.h"

#include <pthread.h>
#include <sched.h>

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/output_plan.h"
#include "fapkit/base/plugin.h"

namespace fs = std::filesystem;

namespace fapkit {
namespace {

bool only_frames(const fs::path& folder) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::string n = e.path().filename().string();
    if (!(n.starts_with("frame_") && e.path().extension() == ".png")) return false;
  }
  return !ec;
}

class PngSink final : public FrameSink {
 public:
  PngSink(const fs::path& folder, int threads)
      // "frames/" names the folder "frames": without the separator, the temporary is its
      // sibling, not a file inside it.
      : folder_(folder.has_filename() ? folder : folder.parent_path()),
        tmp_(temp_path_beside(folder_)) {
    std::error_code ec;
    if (fs::exists(folder_, ec) && (!fs::is_directory(folder_) || !only_frames(folder_)))
      throw Error(
          "exists and is not a folder of frame_*.png from an earlier run; choose another output",
          folder_.string());
    fs::remove_all(tmp_, ec);
    make_output_folder(tmp_.parent_path());
    if (!fs::create_directories(tmp_, ec) || ec)  // as make_output_folder: the path's fault
      throw Error(
          "cannot create the output folder" + (ec ? " (" + ec.message() + ")" : std::string{}),
          folder_.string());
    const int n = threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
    for (int i = 0; i < n; ++i) workers_.emplace_back([this] { work(); });
  }
  ~PngSink() override {
    stop();
    std::error_code ec;
    if (!closed_) fs::remove_all(tmp_, ec);
  }
  void write(const cv::Mat& bgr) override {
    std::unique_lock lock(mutex_);
    space_.wait(lock, [&] { return queue_.size() < 2 * workers_.size() + 2 || failure_; });
    if (failure_) std::rethrow_exception(failure_);
    queue_.push_back({next_++, bgr});
    ready_.notify_one();
  }
  void close() override {
    stop();
    if (failure_) std::rethrow_exception(failure_);
    move_into_place(tmp_, folder_);
    closed_ = true;
  }
  std::string description() const override { return folder_.string() + "/frame_%05d.png"; }

 private:
  struct Job {
    int index;
    cv::Mat image;
  };
  void work() {
    // Encoding takes the cores the renderer leaves idle (llvmpipe's rasteriser threads wait
    // on each other every frame): preempting them would cost more frames than it encodes.
    sched_param idle{};
    pthread_setschedparam(pthread_self(), SCHED_IDLE, &idle);
    while (true) {
      Job job;
      {
        std::unique_lock lock(mutex_);
        ready_.wait(lock, [&] { return !queue_.empty() || done_; });
        if (queue_.empty()) return;
        job = std::move(queue_.front());
        queue_.pop_front();
        space_.notify_one();
      }
      try {
        const std::string name = png_frame_name(job.index);
        const std::vector<unsigned char> png = encode_png(job.image);
        // Straight into the sink's own temporary folder: it moves into place as a whole.
        write_file_here(tmp_ / name,
                        std::string_view(reinterpret_cast<const char*>(png.data()), png.size()),
                        folder_ / name);
      } catch (...) {
        std::lock_guard lock(mutex_);
        if (!failure_) failure_ = std::current_exception();
        space_.notify_all();
      }
    }
  }
  void stop() {
    {
      std::lock_guard lock(mutex_);
      done_ = true;
    }
    ready_.notify_all();
    for (auto& w : workers_)
      if (w.joinable()) w.join();
  }

  fs::path folder_, tmp_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable ready_, space_;
  std::deque<Job> queue_;
  int next_ = 0;
  bool done_ = false, closed_ = false;
  std::exception_ptr failure_;
};

}  // namespace

std::unique_ptr<FrameSink> make_png_sink(const fs::path& folder, int threads) {
  return std::make_unique<PngSink>(folder, threads);
}

std::unique_ptr<FrameSink> make_video_sink(const fs::path& file, double fps, cv::Size size) {
  // In libfapkit_video (OpenCV's videoio, FFmpeg, GStreamer), opened on the first video.
  using Factory = FrameSink* (*)(const fs::path&, double, cv::Size);
  static const auto factory =
      reinterpret_cast<Factory>(plugin_symbol("libfapkit_video.so", "fapkit_make_video_sink",
                                              reinterpret_cast<const void*>(&make_png_sink)));
  return std::unique_ptr<FrameSink>(factory(file, fps, size));
}

std::string png_frame_name(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05d.png", index);
  return name;
}

std::unique_ptr<FrameSink> make_sink(const fs::path& output, double fps, cv::Size size) {
  if (output.extension().empty()) return make_png_sink(output);
  return make_video_sink(output, fps, size);
}

namespace {

class TeeSink : public FrameSink {
 public:
  explicit TeeSink(std::vector<std::unique_ptr<FrameSink>> sinks) : sinks_(std::move(sinks)) {}
  void write(const cv::Mat& bgr) override {
    for (auto& s : sinks_) s->write(bgr);
  }
  void close() override {
    for (auto& s : sinks_) s->close();
  }
  std::string description() const override {
    std::string d;
    for (const auto& s : sinks_) d += (d.empty() ? "" : " and ") + s->description();
    return d;
  }

 private:
  std::vector<std::unique_ptr<FrameSink>> sinks_;
};

}  // namespace

std::unique_ptr<FrameSink> make_tee_sink(std::vector<std::unique_ptr<FrameSink>> sinks) {
  return std::make_unique<TeeSink>(std::move(sinks));
}

cv::Mat contact_sheet(const std::vector<cv::Mat>& frames, const std::vector<int>& numbers,
                      int columns, int thumb_width) {
  if (frames.empty()) return {};
  columns = std::max(1, std::min(columns, static_cast<int>(frames.size())));
  const int rows = (static_cast<int>(frames.size()) + columns - 1) / columns;
  const int tw = thumb_width;
  const int th =
      static_cast<int>(std::lround(static_cast<double>(frames[0].rows) * tw / frames[0].cols));
  const int pad = 4, label = 18;
  cv::Mat sheet(rows * (th + label + pad) + pad, columns * (tw + pad) + pad, CV_8UC3,
                cv::Scalar(30, 30, 30));
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    const int x = pad + c * (tw + pad), y = pad + r * (th + label + pad);
    cv::Mat thumb;
    cv::resize(frames[i], thumb, {tw, th}, 0, 0, cv::INTER_AREA);
    thumb.copyTo(sheet(cv::Rect(x, y + label, tw, th)));
    cv::putText(sheet,
                "frame " + std::to_string(i < numbers.size() ? numbers[i] : static_cast<int>(i)),
                {x + 2, y + label - 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(230, 230, 230),
                1, cv::LINE_AA);
  }
  return sheet;
}

}  // namespace fapkit
