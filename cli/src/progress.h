// Progress on stderr: a bar on a terminal, plain lines (every 10 %) otherwise, and a
// one-line summary with the elapsed time at the end.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace fapkit::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label)
      : label_(std::move(label)),
        tty_(::isatty(2) != 0),
        start_(std::chrono::steady_clock::now()) {}

  void operator()(int done, int total) {
    if (total <= 0) return;
    const int percent = static_cast<int>(100.0 * done / total);
    if (tty_) {
      const int width = 30, filled = width * done / total;
      std::fprintf(stderr, "\r%s [%s%s] %3d%% %d/%d", label_.c_str(),
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                   percent, done, total);
      if (done == total) std::fprintf(stderr, "\n");
    } else if (percent / 10 != last_ / 10 || done == total) {
      std::fprintf(stderr, "%s: %d/%d (%d%%)\n", label_.c_str(), done, total, percent);
    }
    last_ = percent;
  }

  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::string label_;
  bool tty_;
  int last_ = -1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace fapkit::cli
