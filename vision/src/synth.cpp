#include "fapkit/vision/synth.h"

#include <cmath>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <tuple>

#include "fapkit/base/error.h"
#include "fapkit/face/deform.h"

namespace fapkit {

const std::vector<std::string>& basic_expressions() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const ExpressionProfile& p : expression_profiles()) out.push_back(p.name);
    return out;
  }();
  return names;
}

std::string Sequence::id() const {
  char buf[64];
  std::snprintf(buf, sizeof buf, "p%02d_%s", person, expression.c_str());
  return buf;
}

std::vector<Person> make_persons(const SynthOptions& o) {
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Person> out;
  for (int i = 0; i < o.persons; ++i) {
    Person p;
    p.id = i;
    p.face_width = 0.06 * g(rng);
    p.eye_spacing = 0.03 * g(rng);
    p.mouth_width = 0.05 * g(rng);
    p.nose_length = 0.05 * g(rng);
    p.chin_length = 0.06 * g(rng);
    p.brow_height = 0.03 * g(rng);
    const double tone = u(rng);
    p.skin = {0.45 + 0.2 * tone, 0.55 + 0.17 * tone, 0.62 + 0.28 * tone};
    p.texture_seed = static_cast<unsigned>(rng());
    out.push_back(p);
  }
  return out;
}

std::vector<Sequence> plan_sequences(const std::vector<Person>& persons, const SynthOptions& o) {
  std::mt19937 rng(o.seed * 7919u + 17u);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Sequence> out;
  for (const std::string& e : o.expressions) find_expression_profile(e, o.profiles);
  for (const Person& p : persons)
    for (const std::string& e : o.expressions) {
      Sequence s;
      s.person = p.id;
      s.expression = e;
      s.frames = o.min_frames + static_cast<int>(u(rng) * (o.max_frames - o.min_frames + 1));
      s.frames = std::min(s.frames, o.max_frames);
      s.intensity = 0.8 + 0.4 * u(rng);
      s.asymmetry = 0.24 * (u(rng) - 0.5);
      s.apex_at = 0.7 + 0.3 * u(rng);
      out.push_back(s);
    }
  // Outliers: for each expression, the same share of its sequences, so every class has some.
  if (o.outlier_share > 0)
    for (const std::string& e : o.expressions) {
      std::vector<std::size_t> of;
      for (std::size_t i = 0; i < out.size(); ++i)
        if (out[i].expression == e) of.push_back(i);
      const auto k = static_cast<std::size_t>(
          std::floor(o.outlier_share * static_cast<double>(of.size()) + 0.5));
      std::shuffle(of.begin(), of.end(), rng);
      for (std::size_t j = 0; j < k && j < of.size(); ++j) out[of[j]].outlier = true;
    }
  return out;
}

FaceModel person_model(const FaceModel& base, const Person& p) {
  // FDP point → offset (x towards the face's left, y up), eye-distance units.
  const double es = base.fapu().es0;
  std::vector<std::pair<std::string, Eigen::Vector2d>> moves;
  auto side = [&](const char* l, const char* r, double dx, double dy) {
    moves.emplace_back(l, Eigen::Vector2d(dx, dy));
    moves.emplace_back(r, Eigen::Vector2d(-dx, dy));
  };
  for (auto [l, r] : {std::pair{"3.5", "3.6"},
                      {"3.1", "3.2"},
                      {"3.3", "3.4"},
                      {"3.7", "3.12"},
                      {"3.11", "3.8"},
                      {"3.13", "3.14"},
                      {"3.9", "3.10"}})
    side(l, r, p.eye_spacing / 2, 0);
  for (auto [l, r] : {std::pair{"4.1", "4.2"}, {"4.3", "4.4"}, {"4.5", "4.6"}})
    side(l, r, p.eye_spacing / 2, p.brow_height);
  for (auto [l, r] : {std::pair{"8.3", "8.4"}, {"2.4", "2.5"}})
    side(l, r, p.mouth_width / 2, -p.nose_length - p.chin_length * 0.3);
  for (auto [l, r] : {std::pair{"2.13", "2.14"}, {"5.1", "5.2"}, {"5.3", "5.4"}})
    side(l, r, p.face_width / 2, 0);
  side("2.11", "2.12", p.face_width / 4, -p.chin_length);
  for (const char* c : {"8.1", "8.2", "2.2", "2.3", "9.15"})
    moves.emplace_back(
        c, Eigen::Vector2d(0, -p.nose_length - (c[0] == '9' ? 0 : p.chin_length * 0.3)));
  moves.emplace_back("9.3", Eigen::Vector2d(0, -0.6 * p.nose_length));
  moves.emplace_back("2.1", Eigen::Vector2d(0, -p.nose_length - p.chin_length));
  moves.emplace_back("2.10", Eigen::Vector2d(0, -p.nose_length - 0.8 * p.chin_length));
  // Lip points not listed follow the mouth; the rest of the face follows the springs.
  std::vector<Pull> pulls;
  std::vector<Eigen::Vector2d> targets;
  std::vector<bool> pulled(base.vertex_count(), false);
  for (const auto& [name, d] : moves) {
    auto it = base.fdp.find(name);
    if (it == base.fdp.end()) continue;
    for (int v : it->second) {
      if (pulled[v]) continue;
      pulled[v] = true;
      pulls.push_back({v});
      targets.push_back(d * es);
    }
  }
  for (int v : base.anchors)
    if (!pulled[v]) {
      pulled[v] = true;
      pulls.push_back({v});
      targets.emplace_back(0, 0);
    }
  Vertices t(static_cast<Eigen::Index>(pulls.size()), 3);
  for (std::size_t i = 0; i < pulls.size(); ++i)
    t.row(static_cast<Eigen::Index>(i)) << targets[i].x(), targets[i].y(), 0;
  // Face width: the outline and cheeks also widen with the anchors' x.
  FaceModel m = base;
  const Vertices u = Deformer(SpringMesh(base.vertices, base.triangles), pulls).solve(t);
  m.vertices += u;
  m.vertices.col(0) *= 1 + 0.5 * p.face_width;
  m.name = base.name + "-person" + std::to_string(p.id);
  return m;
}

namespace {

// Multi-scale value noise: blotches to pores, so that every patch has texture for KLT.
void add_value_noise(cv::Mat& tex, int size, cv::RNG& noise_rng) {
  for (int cell : {64, 24, 8, 3}) {
    const int n = size / cell + 2;
    cv::Mat noise(n, n, CV_32F);
    noise_rng.fill(noise, cv::RNG::NORMAL, 0, 1);
    cv::Mat up;
    cv::resize(noise, up, {size, size}, 0, 0, cv::INTER_CUBIC);
    const float amp = cell >= 24 ? 0.05f : cell >= 8 ? 0.06f : 0.05f;
    std::vector<cv::Mat> ch;
    cv::split(tex, ch);
    for (auto& c : ch) c += amp * up;
    cv::merge(ch, tex);
  }
}

using TexturePoint = std::function<cv::Point2d(const char*)>;  // an FDP point in the texture

// Lips: a filled outline, fine vertical furrows and a darker seam where they meet. Without
// them a lip that presses or pouts (FAPs 4, 5) moves nothing a camera sees.
void paint_lips(cv::Mat& tex, const TexturePoint& px, int size, double scale, cv::RNG& noise_rng) {
  std::vector<cv::Point> lips;
  for (const char* n : {"8.3", "8.5", "8.10", "8.1", "8.9", "8.6", "8.4", "8.8", "8.2", "8.7"})
    lips.push_back(px(n));
  cv::fillPoly(tex, std::vector<std::vector<cv::Point>>{lips}, cv::Scalar(0.35, 0.35, 0.68),
               cv::LINE_AA);
  cv::Mat lip_mask = cv::Mat::zeros(size, size, CV_8U);
  cv::fillPoly(lip_mask, std::vector<std::vector<cv::Point>>{lips}, 255, cv::LINE_AA);
  for (auto [cell_x, cell_y, amp] : {std::tuple{3, 3, 0.05f}, std::tuple{2, 10, 0.07f}}) {
    cv::Mat noise(size / cell_y + 2, size / cell_x + 2, CV_32F);
    noise_rng.fill(noise, cv::RNG::NORMAL, 0, 1);
    cv::Mat up;
    cv::resize(noise, up, {size, size}, 0, 0, cv::INTER_CUBIC);
    cv::Mat shade;
    cv::merge(std::vector<cv::Mat>{up * amp, up * amp, up * amp}, shade);
    cv::add(tex, shade, tex, lip_mask);
  }
  for (auto seam : {std::vector<const char*>{"2.4", "2.6", "2.2", "2.7", "2.5"},
                    std::vector<const char*>{"2.4", "2.8", "2.3", "2.9", "2.5"}}) {
    std::vector<cv::Point> line;
    for (const char* n : seam) line.push_back(px(n));
    cv::polylines(tex, line, false, cv::Scalar(0.2, 0.18, 0.42),
                  std::max(1, static_cast<int>(0.02 * scale)), cv::LINE_AA);
  }
}

// One eye's opening: an almond from corner to corner through the upper and the lower lid's
// points, each lid a sine arch peaking at its point (so the painted lids are the model's).
std::vector<cv::Point> eye_opening(const TexturePoint& px, const char* outer, const char* inner,
                                   const char* upper, const char* lower) {
  const cv::Point2d a = px(outer), b = px(inner);
  const cv::Point2d chord = b - a;
  const double length = std::hypot(chord.x, chord.y);
  const cv::Point2d along = chord / length, normal(along.y, -along.x);
  std::vector<cv::Point> out;
  for (const bool top : {true, false}) {  // the upper lid outer → inner, the lower back
    const cv::Point2d q = px(top ? upper : lower) - a;
    const double at = std::clamp(q.dot(along) / length, 0.1, 0.9), height = q.dot(normal);
    const double power = std::log(0.5) / std::log(at);  // at^power = ½: the arch's peak
    constexpr int kSteps = 24;
    for (int i = 0; i <= kSteps; ++i) {
      const double t = top ? static_cast<double>(i) / kSteps : 1 - static_cast<double>(i) / kSteps;
      const cv::Point2d p =
          a + t * chord + height * std::sin(std::acos(-1.0) * std::pow(t, power)) * normal;
      out.emplace_back(cvRound(p.x), cvRound(p.y));
    }
  }
  return out;
}

// Eyes (white, iris, pupil: the iris within the opening) and nostrils.
void paint_eyes_and_nostrils(cv::Mat& tex, const TexturePoint& px, double scale) {
  for (auto [pupil, outer, inner, upper, lower] :
       {std::tuple{"3.5", "3.7", "3.11", "3.1", "3.3"}, {"3.6", "3.12", "3.8", "3.2", "3.4"}}) {
    const cv::Point2d c = px(pupil);
    const std::vector<std::vector<cv::Point>> opening{eye_opening(px, outer, inner, upper, lower)};
    cv::fillPoly(tex, opening, cv::Scalar(0.85, 0.88, 0.9), cv::LINE_AA);
    cv::Mat eye = tex.clone();
    cv::circle(eye, c, static_cast<int>(0.065 * scale), cv::Scalar(0.2, 0.35, 0.45), cv::FILLED,
               cv::LINE_AA);
    cv::circle(eye, c, static_cast<int>(0.03 * scale), cv::Scalar(0.03, 0.03, 0.03), cv::FILLED,
               cv::LINE_AA);
    cv::Mat inside = cv::Mat::zeros(tex.size(), CV_8U);
    cv::fillPoly(inside, opening, 255);
    eye.copyTo(tex, inside);
  }
  for (const char* n : {"9.1", "9.2"})
    cv::circle(tex, (px(n) + px("9.15")) / 2, static_cast<int>(0.03 * scale),
               cv::Scalar(0.2, 0.25, 0.35), cv::FILLED, cv::LINE_AA);
}

}  // namespace

cv::Mat skin_texture(const FaceModel& m, const Person& p, int size) {
  std::mt19937 rng(p.texture_seed);
  cv::RNG noise_rng(p.texture_seed);  // its own generator: OpenCV's global one is shared
  cv::Mat tex(size, size, CV_32FC3, cv::Scalar(p.skin[0], p.skin[1], p.skin[2]));
  add_value_noise(tex, size, noise_rng);
  // Freckle-like spots.
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < size * 3; ++i) {
    const cv::Point c(static_cast<int>(u(rng) * size), static_cast<int>(u(rng) * size));
    cv::circle(tex, c, 1 + static_cast<int>(u(rng) * 2),
               cv::Scalar(p.skin[0] * 0.75, p.skin[1] * 0.7, p.skin[2] * 0.72), cv::FILLED,
               cv::LINE_AA);
  }
  // The texture's points as a shape, so that an FDP point on several vertices (Candide-3's
  // pupil: its iris's four corners) is their mean, as everywhere (FaceModel::fdp_position).
  Vertices texture_xy = Vertices::Zero(m.vertex_count(), 3);
  for (int v = 0; v < m.vertex_count(); ++v)
    texture_xy.row(v) << m.uvs[v].x() * size, (1 - m.uvs[v].y()) * size, 0;
  const TexturePoint px = [&](const char* fdp) {
    const Eigen::Vector3d p = *m.fdp_position(fdp, texture_xy);
    return cv::Point2d(p.x(), p.y());
  };
  const double scale = size / 3.0;  // about one eye distance in texture pixels
  // Brows: dark strokes through the brow points.
  for (auto brow : {std::vector<const char*>{"4.1", "4.3", "4.5"},
                    std::vector<const char*>{"4.2", "4.4", "4.6"}}) {
    for (std::size_t i = 0; i + 1 < brow.size(); ++i)
      cv::line(tex, px(brow[i]), px(brow[i + 1]), cv::Scalar(0.16, 0.2, 0.25),
               static_cast<int>(0.05 * scale), cv::LINE_AA);
  }
  paint_lips(tex, px, size, scale, noise_rng);
  paint_eyes_and_nostrils(tex, px, scale);
  cv::Mat out;
  tex.convertTo(out, CV_8UC3, 255);
  return out;
}

FapStream sequence_stream(const Sequence& s, double fps,
                          const std::vector<ExpressionProfile>& profiles) {
  FapStream out;
  out.name = s.id();
  out.fps = fps;
  const ExpressionProfile& profile = find_expression_profile(s.expression, profiles);
  auto proto = profile.faps;
  double strength = s.intensity;
  if (s.outlier) {
    // A wrong performance: another expression mixed in, and twice as strong.
    const auto at = static_cast<std::size_t>(&profile - profiles.data());
    for (auto [fap, v] : profiles[(at + 3) % profiles.size()].faps) proto.emplace_back(fap, v);
    strength *= 2.0;
  }
  for (int k = 0; k < s.frames; ++k) {
    const double t =
        std::min(1.0, static_cast<double>(k) / std::max(1.0, (s.frames - 1) * s.apex_at));
    const double w = t * t * (3 - 2 * t);  // smoothstep: neutral → apex
    FapFrame f;
    f.number = k;
    for (auto [fap, v] : proto) {
      const char side = fap_info(fap).fdp.empty() ? 'C' : find_fdp(fap_info(fap).fdp)->side;
      const double asym = side == 'L' ? 1 + s.asymmetry : side == 'R' ? 1 - s.asymmetry : 1;
      f.set(fap, f.get(fap) + static_cast<float>(strength * asym * w * v));
    }
    out.frames.push_back(f);
  }
  return out;
}

void add_camera_noise(cv::Mat& image, double sigma, std::mt19937& rng) {
  cv::Mat noise(image.size(), CV_16SC3);
  cv::RNG noise_rng(rng());
  noise_rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
  cv::Mat tmp;
  image.convertTo(tmp, CV_16SC3);
  tmp += noise;
  tmp.convertTo(image, CV_8UC3);
}

}  // namespace fapkit
