#include "fapkit/face/landmark_track.h"

#include <algorithm>

namespace fapkit {

const std::vector<LandmarkFdp>& landmark_fdp_map() {
  static const std::vector<LandmarkFdp> map = {
      {"3.12", {36}},
      {"3.8", {39}},
      {"3.11", {42}},
      {"3.7", {45}},
      {"3.2", {37, 38}},
      {"3.4", {40, 41}},
      {"3.1", {43, 44}},
      {"3.3", {46, 47}},
      {"3.6", {36, 37, 38, 39, 40, 41}, true},
      {"3.5", {42, 43, 44, 45, 46, 47}, true},
      {"4.6", {17}},
      {"4.4", {19}},
      {"4.2", {21}},
      {"4.1", {22}},
      {"4.3", {24}},
      {"4.5", {26}},
      {"9.3", {30}},
      {"9.2", {31}},
      {"9.15", {33}},
      {"9.1", {35}},
      {"8.4", {48}},
      {"8.9", {50}},
      {"8.1", {51}},
      {"8.10", {52}},
      {"8.3", {54}},
      {"8.7", {56}},
      {"8.2", {57}},
      {"8.8", {58}},
      {"2.5", {60}},
      {"2.7", {61}},
      {"2.2", {62}},
      {"2.6", {63}},
      {"2.4", {64}},
      {"2.8", {65}},
      {"2.3", {66}},
      {"2.9", {67}},
      {"2.1", {8}},
      {"2.12", {6}},
      {"2.11", {10}},
  };
  return map;
}

Eigen::Vector2d landmark_fdp_position(const Landmarks68& points, const LandmarkFdp& entry) {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  for (int i : entry.landmarks) p += points[static_cast<std::size_t>(i)];
  return p / static_cast<double>(entry.landmarks.size());
}

double interocular(const Landmarks68& points) { return (points[36] - points[45]).norm(); }

namespace {

constexpr std::array<std::array<int, 2>, 3> kFacingLips = {{{61, 67}, {62, 66}, {63, 65}}};

// The face's down direction in the image: the eye line turned a quarter (y down).
Eigen::Vector2d face_down(const Landmarks68& p) {
  const Eigen::Vector2d e = (p[45] - p[36]).normalized();
  return {-e.y(), e.x()};
}

}  // namespace

LipRest lip_rest(const Landmarks68& neutral) {
  LipRest rest;
  const double iod = interocular(neutral);
  if (!(iod > 0)) return rest;
  const Eigen::Vector2d down = face_down(neutral);
  for (std::size_t k = 0; k < kFacingLips.size(); ++k) {
    const auto [upper, lower] = kFacingLips[k];
    rest.gap[k] = (neutral[lower] - neutral[upper]).dot(down) / iod;
    if (rest.gap[k] > kShutLipsGap) return LipRest{};  // an open mouth
  }
  return rest;
}

Landmarks68 lips_at_rest(const Landmarks68& points, const LipRest& rest) {
  Landmarks68 out = points;
  const double iod = interocular(points);
  if (!(iod > 0)) return out;
  const Eigen::Vector2d down = face_down(points);
  for (std::size_t k = 0; k < kFacingLips.size(); ++k) {
    const auto [upper, lower] = kFacingLips[k];
    const double r = std::max(0.0, rest.gap[k]);
    const double gap = (points[lower] - points[upper]).dot(down) / iod;
    const double read = gap >= r ? gap - r : std::min(gap, 0.0);
    const Eigen::Vector2d shift = (gap - read) / 2 * iod * down;
    out[upper] += shift;
    out[lower] -= shift;
  }
  return out;
}

}  // namespace fapkit
