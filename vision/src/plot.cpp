// plot_series (track.h): line plots of per-frame series, like the paper's Fig. 3.
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "fapkit/vision/track.h"

namespace fapkit {

cv::Mat plot_series(const std::vector<std::vector<double>>& series,
                    const std::vector<std::string>& labels, const std::string& title,
                    const std::string& y_label, cv::Size size) {
  cv::Mat img(size, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 64, right = 16, top = 52, bottom = 44;  // title, then the y label, above
  const cv::Rect area(left, top, size.width - left - right, size.height - top - bottom);
  std::size_t n = 1;
  double ymax = 0;
  for (const auto& s : series) {
    n = std::max(n, s.size());
    for (double v : s) ymax = std::max(ymax, v);
  }
  ymax = ymax > 0 ? ymax * 1.1 : 1;
  const cv::Scalar ink(40, 40, 40), grid(225, 225, 225);
  for (int k = 0; k <= 5; ++k) {
    const int y = area.y + area.height - k * area.height / 5;
    cv::line(img, {area.x, y}, {area.x + area.width, y}, grid);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", ymax * k / 5);
    cv::putText(img, buf, {4, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1, cv::LINE_AA);
  }
  const auto last = static_cast<double>(std::max<std::size_t>(1, n - 1));
  for (int k = 0; k <= 5; ++k) {
    const int x = area.x + k * area.width / 5;
    // Centred on its tick, kept inside the image.
    const std::string tick = std::to_string(static_cast<int>(std::lround(last * k / 5)));
    const int w = cv::getTextSize(tick, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, nullptr).width;
    cv::putText(img, tick,
                {std::clamp(x - w / 2, 2, size.width - w - 2), area.y + area.height + 16},
                cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1, cv::LINE_AA);
  }
  cv::rectangle(img, area, ink);
  cv::putText(img, title, {left, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.55, ink, 1, cv::LINE_AA);
  cv::putText(img, "frame", {area.x + area.width / 2 - 20, size.height - 8},
              cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
  cv::putText(img, y_label, {4, top - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1, cv::LINE_AA);
  const cv::Scalar colours[] = {{200, 90, 30},  {40, 40, 210}, {40, 160, 40},
                                {160, 40, 160}, {0, 140, 220}, {120, 120, 0}};
  for (std::size_t s = 0; s < series.size(); ++s) {
    std::vector<cv::Point> pts;
    for (std::size_t i = 0; i < series[s].size(); ++i)
      pts.emplace_back(
          area.x + static_cast<int>(std::lround(area.width * static_cast<double>(i) / last)),
          area.y + area.height - static_cast<int>(std::lround(area.height * series[s][i] / ymax)));
    const cv::Scalar c = colours[s % 6];
    cv::polylines(img, pts, false, c, 2, cv::LINE_AA);
    const int ly = top + 16 + static_cast<int>(s) * 18;
    cv::line(img, {area.x + 10, ly - 4}, {area.x + 35, ly - 4}, c, 2, cv::LINE_AA);
    if (s < labels.size())
      cv::putText(img, labels[s], {area.x + 40, ly}, cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1,
                  cv::LINE_AA);
  }
  return img;
}

}  // namespace fapkit
