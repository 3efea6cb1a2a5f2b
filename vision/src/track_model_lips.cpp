// The model-based tracker's lips: the mouth's opening measured down the inner lips'
// columns, and the samples of a lip hidden behind the other where pressed lips overlap.
#include "track_model_impl.h"

namespace fapkit {

namespace {

// The one vertex of FDP point `name`, or −1 (absent, or a mean of several).
int single_vertex(const FaceModel& model, const char* name) {
  const auto it = model.fdp.find(name);
  return it == model.fdp.end() || it->second.size() != 1 ? -1 : it->second[0];
}

}  // namespace

void ModelTracker::Impl::find_slit(const FaceModel& model) {
  std::vector<char> inner(static_cast<std::size_t>(n), 0);
  for (const char* name : {"2.2", "2.3", "2.4", "2.5", "2.6", "2.7", "2.8", "2.9"}) {
    const auto it = model.fdp.find(name);
    if (it != model.fdp.end())
      for (const int v : it->second) inner[static_cast<std::size_t>(v)] = 1;
  }
  slit_of.assign(model.triangles.size(), -1);
  for (std::size_t t = 0; t < model.triangles.size(); ++t) {
    const Triangle& tri = model.triangles[t];
    if (!model.regions.empty() && model.regions[t] == Region::Eye) continue;
    if (inner[tri[0]] || inner[tri[1]] || inner[tri[2]]) {
      slit_of[t] = static_cast<int>(slit.size());
      slit.push_back(tri);
    }
  }
}

bool ModelTracker::Impl::folded_under(const Sample& q, const Points2& P,
                                      const Eigen::VectorXd& z) const {
  const int own = slit_of[static_cast<std::size_t>(q.tri)];
  double x = 0, y = 0, d = 0;
  for (int i = 0; i < 3; ++i)
    x += q.b[i] * P(q.v[i], 0), y += q.b[i] * P(q.v[i], 1), d += q.b[i] * z(q.v[i]);
  for (std::size_t u = 0; u < slit.size(); ++u) {
    if (static_cast<int>(u) == own) continue;
    const Triangle& t = slit[u];
    const double ax = P(t[0], 0), ay = P(t[0], 1);
    const double ux = P(t[1], 0) - ax, uy = P(t[1], 1) - ay;
    const double vx = P(t[2], 0) - ax, vy = P(t[2], 1) - ay;
    const double det = ux * vy - uy * vx;
    if (std::abs(det) < 1e-9) continue;
    const double w1 = ((x - ax) * vy - (y - ay) * vx) / det;
    const double w2 = (ux * (y - ay) - uy * (x - ax)) / det;
    constexpr double kInside = 1e-3;  // on a shared edge is not inside
    const double w0 = 1 - w1 - w2;
    if (w0 > kInside && w1 > kInside && w2 > kInside &&
        w0 * z(t[0]) + w1 * z(t[1]) + w2 * z(t[2]) > d + 1e-3)
      return true;
  }
  return false;
}

void ModelTracker::Impl::find_slit_samples() {
  for (int l = 0; l < kLevels; ++l) {
    slit_clear[l].assign(samples[l].size(), 0);
    for (std::size_t j = 0; j < samples[l].size(); ++j) {
      const Sample& q = samples[l][j];
      slit_clear[l][j] =
          slit_of[static_cast<std::size_t>(q.tri)] >= 0 && !folded_under(q, neutral, depth);
    }
  }
}

void ModelTracker::Impl::hide_overlapped(int l, const Points2& P, std::vector<char>& valid) const {
  const Eigen::VectorXd z = depth + depth_fields * theta.segment(kPose, K);
  for (std::size_t j = 0; j < samples[l].size(); ++j)
    if (valid[j] && slit_clear[l][j] && folded_under(samples[l][j], P, z)) valid[j] = 0;
}

void ModelTracker::Impl::find_lip_pairs(const FaceModel& model, const Level& neutral_level) {
  auto vertex = [&](const char* name) { return single_vertex(model, name); };
  outer_top = vertex("8.1");
  outer_bottom = vertex("8.2");
  if (outer_top < 0 || outer_bottom < 0) return;
  for (auto [u, l] : {std::pair{"2.2", "2.3"}, {"2.6", "2.8"}, {"2.7", "2.9"}}) {
    const int a = vertex(u), b = vertex(l);
    if (a < 0 || b < 0) continue;
    double v = 0, dx = 0, dy = 0;
    const double x = (neutral(a, 0) + neutral(b, 0)) / 2, y = (neutral(a, 1) + neutral(b, 1)) / 2;
    // The lip's own shade: just above and below the line the two points share.
    double lip = 0;
    int k = 0;
    for (double off : {-2.0, 2.0})
      if (sample_at(neutral_level, x - neutral_level.origin.x, y + off - neutral_level.origin.y, v,
                    dx, dy))
        lip += v, ++k;
    if (k == 0) continue;
    lip_pairs.push_back({a, b});
    lip_reference.push_back(lip / k);
  }
}

void ModelTracker::Impl::measure_lips(const Level& lv, const Points2& P) {
  lip_targets.clear();
  if (lip_pairs.empty()) return;
  // Between the outer lips (8.1, 8.2: well seen, the lips' outer edges border the skin).
  const double top_y = P(outer_top, 1), bottom_y = P(outer_bottom, 1);
  for (std::size_t p = 0; p < lip_pairs.size(); ++p) {
    const auto [u, l] = lip_pairs[p];
    const int col = static_cast<int>(std::lround((P(u, 0) + P(l, 0)) / 2 - lv.origin.x));
    const int r0 = static_cast<int>(std::floor(std::min({top_y, P(u, 1), P(l, 1)}) - lv.origin.y));
    const int r1 =
        static_cast<int>(std::ceil(std::max({bottom_y, P(u, 1), P(l, 1)}) - lv.origin.y));
    if (col < 0 || col >= lv.image.cols || r0 < 1 || r1 >= lv.image.rows - 1) continue;
    const double thr = o.lip_dark * lip_reference[p];
    auto at = [&](int r) { return static_cast<double>(lv.image.at<float>(r, col)); };
    int best_start = -1, best_len = 0;
    for (int r = r0; r <= r1;) {
      if (at(r) >= thr) {
        ++r;
        continue;
      }
      int e = r;
      while (e + 1 <= r1 && at(e + 1) < thr) ++e;
      if (e - r + 1 > best_len) best_len = e - r + 1, best_start = r;
      r = e + 1;
    }
    if (best_len >= 1 && best_start > r0 && best_start + best_len - 1 < r1) {
      const int a = best_start, b = best_start + best_len - 1;
      // Sub-pixel edges: where the profile crosses the threshold.
      const double top = a - 1 + (at(a - 1) - thr) / std::max(at(a - 1) - at(a), 1e-6);
      const double bottom = b + (at(b) - thr) / std::min(at(b) - at(b + 1), -1e-6);
      lip_targets.push_back({u, top + lv.origin.y});
      lip_targets.push_back({l, bottom + lv.origin.y});
    }
    // No opening: the lips touch or press together, which the image does not measure;
    // the template's evidence alone places them.
  }
}

namespace {

// The line between the lips followed from `from` towards `to` and on to `reach` × their
// distance, a pixel a step: at each step the darkest place across the line within ±2 px,
// the line's course turning by at most half a pixel a step (so it stays with the lips and
// does not climb the cheek's fold). Returns each step's place and shade.
std::vector<std::pair<Eigen::Vector2d, double>> follow_line(const Level& lv, Eigen::Vector2d from,
                                                            Eigen::Vector2d to, double reach) {
  std::vector<std::pair<Eigen::Vector2d, double>> out;
  const double length = (to - from).norm();
  if (length < 3) return out;
  const Eigen::Vector2d d = (to - from) / length, across(-d.y(), d.x());
  Eigen::Vector2d at = from;
  for (int t = 0; t <= static_cast<int>(reach * length); ++t) {
    double best = std::numeric_limits<double>::infinity(), best_off = 0;
    for (double off = -2; off <= 2; off += 0.5) {
      const Eigen::Vector2d q = at + off * across;
      double v = 0, dx = 0, dy = 0;
      if (!sample_at(lv, q.x() - lv.origin.x, q.y() - lv.origin.y, v, dx, dy)) return out;
      if (v < best) best = v, best_off = off;
    }
    at += std::clamp(best_off, -0.5, 0.5) * across;
    out.emplace_back(at, best);
    at += d;
  }
  return out;
}

double median_shade(const std::vector<std::pair<Eigen::Vector2d, double>>& line, std::size_t a,
                    std::size_t b) {
  std::vector<double> v;
  for (std::size_t i = a; i < std::min(b, line.size()); ++i) v.push_back(line[i].second);
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The line's end: where it first reaches the skin's shade for three steps in a row, past
// half-way and within [0.75, 1.4] × the corner's distance; none elsewhere.
std::optional<Eigen::Vector2d> line_end(const std::vector<std::pair<Eigen::Vector2d, double>>& line,
                                        double threshold, double length) {
  for (std::size_t t = static_cast<std::size_t>(length / 2); t + 2 < line.size(); ++t) {
    if (line[t].second < threshold || line[t + 1].second < threshold ||
        line[t + 2].second < threshold)
      continue;
    const double reached = static_cast<double>(t) / length;
    if (reached > 0.75 && reached < 1.4 && t > 0) return 0.5 * (line[t - 1].first + line[t].first);
    return std::nullopt;
  }
  return std::nullopt;
}

constexpr double kReach = 1.6;   // the line is followed to this × the corner's distance
constexpr double kContrast = 8;  // grey levels between line and skin at neutral, at least

}  // namespace

void ModelTracker::Impl::find_corners(const FaceModel& model, const Level& neutral_level) {
  auto vertex = [&](const char* name) { return single_vertex(model, name); };
  for (auto [c, u, l] : {std::tuple{"8.3", "2.6", "2.8"}, {"8.4", "2.7", "2.9"}}) {
    const int corner = vertex(c), upper = vertex(u), lower = vertex(l);
    if (corner < 0 || upper < 0 || lower < 0) continue;
    const Eigen::Vector2d from = 0.5 * (neutral.row(upper) + neutral.row(lower)).transpose();
    const Eigen::Vector2d to = neutral.row(corner).transpose();
    const auto line = follow_line(neutral_level, from, to, kReach);
    const double length = (to - from).norm();
    const auto steps = static_cast<std::size_t>(length);
    // The line's shade before the corner, the skin's beyond it.
    const double dark = median_shade(line, steps / 2, 9 * steps / 10);
    const double skin = median_shade(line, 23 * steps / 20, 3 * steps / 2);
    if (!(skin - dark >= kContrast)) continue;
    Corner k{corner, upper, lower, 0.5 * (dark + skin), {}};
    const auto end = line_end(line, k.threshold, length);
    if (!end) continue;
    const Eigen::Vector2d d = (to - from) / length, across(-d.y(), d.x());
    k.offset = Eigen::Vector2d((to - *end).dot(d), (to - *end).dot(across)) / length;
    corners.push_back(k);
  }
}

void ModelTracker::Impl::measure_corners(const Level& lv, const Points2& P) {
  corner_targets.clear();
  // A landmark detector's corners, where it gives them, are where people mark a corner:
  // the line's end is for the frames without (pulled to both, the README path's track
  // lies further from face-api's corners: cap12_edit 0.0296 against 0.0275).
  if (!landmarks.empty() || !anchors.empty()) return;
  for (const Corner& c : corners) {
    const Eigen::Vector2d from = 0.5 * (P.row(c.upper) + P.row(c.lower)).transpose();
    const Eigen::Vector2d to = P.row(c.vertex).transpose();
    const auto line = follow_line(lv, from, to, kReach);
    const double length = (to - from).norm();
    const auto end = line_end(line, c.threshold, length);
    if (!end) continue;
    const Eigen::Vector2d d = (to - from) / length, across(-d.y(), d.x());
    corner_targets.emplace_back(c.vertex,
                                *end + length * (c.offset.x() * d + c.offset.y() * across));
  }
}

}  // namespace fapkit
