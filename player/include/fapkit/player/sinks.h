// Where rendered frames go: a folder of PNG frames or a video file.
//
// Both write to a temporary name and rename on close(), so an interrupted or failed
// run leaves no half-written output. PNG encoding runs on worker threads (igzip level 1,
// image_io.h) off the render thread, scheduled SCHED_IDLE: they take the cores the renderer
// leaves idle and never preempt llvmpipe's rasteriser (500 frames at 512² to PNG: 6.1–7.6 s
// against 8.2–9.1 s at normal priority, measured alternately in one session).
#pragma once

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "fapkit/player/image_io.h"

namespace fapkit {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // Frames arrive in order, 8-bit BGR, all the same size.
  virtual void write(const cv::Mat& bgr) = 0;
  // Finishes the output and moves it into place; throws fapkit::Error on failure.
  virtual void close() = 0;
  virtual std::string description() const = 0;
};

// `folder/frame_00000.png`, … The folder is created (or replaced if it holds only
// frame_*.png files from an earlier run). `threads` = 0: one per core.
std::unique_ptr<FrameSink> make_png_sink(const std::filesystem::path& folder, int threads = 0);
// frame_00042.png: the name of frame `index` in such a folder.
std::string png_frame_name(int index);

// A video through OpenCV's FFmpeg backend, codec by extension: .mp4 → avc1 (H.264,
// plays in browsers; mp4v where libx264 is missing), .avi → MJPG, .mkv → FFV1 (lossless). Throws
// fapkit::Error for other extensions or when the backend cannot open the file.
std::unique_ptr<FrameSink> make_video_sink(const std::filesystem::path& file, double fps,
                                           cv::Size size);

// A folder (no extension) or a video file, by `output`'s extension.
std::unique_ptr<FrameSink> make_sink(const std::filesystem::path& output, double fps,
                                     cv::Size size);

// Each frame to every one of `sinks`, in order (PNG frames and a video from one render);
// close() closes them all.
std::unique_ptr<FrameSink> make_tee_sink(std::vector<std::unique_ptr<FrameSink>> sinks);

// A grid of frames, each labelled with its frame number, `columns` wide, each scaled
// to `thumb_width` pixels.
cv::Mat contact_sheet(const std::vector<cv::Mat>& frames, const std::vector<int>& numbers,
                      int columns = 6, int thumb_width = 192);

}  // namespace fapkit
