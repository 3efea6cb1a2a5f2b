#include "fapkit/analysis/statistics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "fapkit/fap/error.h"

namespace fapkit {
namespace {

Eigen::Vector2d fdp2(const Points2& p, const FaceModel& m, const char* name) {
  auto it = m.fdp.find(name);
  if (it == m.fdp.end()) throw Error(std::string("normalisation needs FDP point ") + name);
  Eigen::Vector2d s = Eigen::Vector2d::Zero();
  for (int v : it->second) s += p.row(v).transpose();
  return s / static_cast<double>(it->second.size());
}

}  // namespace

double median_of(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Points2 flip_y(const Points2& p) {
  Points2 q = p;
  q.col(1) = -p.col(1);
  return q;
}

Normalization neutral_normalization(const Points2& up, const FaceModel& topology) {
  if (up.rows() != topology.vertex_count())
    throw Error("dynamic model has " + std::to_string(up.rows()) + " nodes, model '" +
                topology.name + "' has " + std::to_string(topology.vertex_count()));
  const Eigen::Vector2d left = fdp2(up, topology, "3.5"), right = fdp2(up, topology, "3.6");
  const Eigen::Vector2d eye = left - right;  // towards the face's left: +x when upright
  const double angle = std::atan2(eye.y(), eye.x());
  Normalization n;
  n.rotation = Eigen::Rotation2Dd(-angle).toRotationMatrix();
  n.origin = (left + right) / 2;
  const double es0 = eye.norm();
  const double to_mouth =
      (n.rotation * (fdp2(up, topology, "2.2") - n.origin)).y();  // < 0: below the eyes
  if (!(es0 > 0) || !(std::abs(to_mouth) > 0))
    throw Error("degenerate neutral face (pupils or mouth coincide)");
  n.scale = {1 / es0, 1 / std::abs(to_mouth)};
  return n;
}

NormalizedModel normalize(const DynamicModel& m, const FaceModel& topology) {
  if (m.frames.empty()) throw Error("dynamic model '" + m.sequence + "' has no frames");
  NormalizedModel out;
  out.id = m.sequence;
  out.person = m.person;
  out.expression = m.expression;
  const Normalization n = neutral_normalization(flip_y(m.frames[0]), topology);
  out.aspect = n.scale.x() / n.scale.y();
  const auto last = static_cast<double>(m.frames.size() - 1);
  for (int k = 0; k < kNormalizedFrames; ++k) {
    // Uniform resampling: key k at t = k (F − 1) / 4, linear between frames.
    const double t = last * k / (kNormalizedFrames - 1);
    const auto a = static_cast<std::size_t>(std::floor(t));
    const std::size_t b = std::min(a + 1, m.frames.size() - 1);
    const double w = t - static_cast<double>(a);
    const Points2 p = flip_y((1 - w) * m.frames[a] + w * m.frames[b]);
    Points2 q(p.rows(), 2);
    for (Eigen::Index v = 0; v < p.rows(); ++v)
      q.row(v) = n.apply(p.row(v).transpose()).transpose();
    out.frames.push_back(q);
  }
  return out;
}

std::vector<Points2> displacements(const NormalizedModel& m) {
  std::vector<Points2> t;
  for (std::size_t f = 0; f + 1 < m.frames.size(); ++f)
    t.push_back(m.frames[f + 1] - m.frames[f]);  // eq. (2)
  return t;
}

double frame_distance(const NormalizedModel& a, const NormalizedModel& b, int m) {
  if (a.frames.size() != b.frames.size() || a.frames[0].rows() != b.frames[0].rows())
    throw Error("models '" + a.id + "' and '" + b.id + "' differ in frames or nodes");
  const Points2 ta = a.frames[m + 1] - a.frames[m], tb = b.frames[m + 1] - b.frames[m];
  return (ta - tb).rowwise().norm().mean();  // eqs. (3), (4)
}

double model_distance(const NormalizedModel& a, const NormalizedModel& b) {
  const int sets = static_cast<int>(a.frames.size()) - 1;
  double d = 0;
  for (int m = 0; m < sets; ++m) d += frame_distance(a, b, m);
  return d / sets;  // eq. (5)
}

Eigen::Vector2d geometric_median(const std::vector<Eigen::Vector2d>& pts, int iterations,
                                 double tolerance) {
  if (pts.empty()) return Eigen::Vector2d::Zero();
  Eigen::Vector2d y = Eigen::Vector2d::Zero();
  for (const auto& p : pts) y += p;
  y /= static_cast<double>(pts.size());
  for (int it = 0; it < iterations; ++it) {
    Eigen::Vector2d num = Eigen::Vector2d::Zero();
    double den = 0;
    int at_point = 0;
    Eigen::Vector2d r = Eigen::Vector2d::Zero();
    for (const auto& p : pts) {
      const double d = (p - y).norm();
      if (d < 1e-15) {
        ++at_point;
        continue;
      }
      num += p / d;
      den += 1 / d;
      r += (p - y) / d;
    }
    if (den == 0) return y;
    Eigen::Vector2d next = num / den;
    if (at_point) {
      // Vardi–Zhang: at a data point, move only if the pull of the others exceeds its weight.
      const double rn = r.norm();
      const double gamma = std::min(1.0, at_point / std::max(rn, 1e-300));
      next = (1 - gamma) * next + gamma * y;
    }
    const double step = (next - y).norm();
    y = next;
    if (step < tolerance) break;
  }
  return y;
}

double median_objective(const NormalizedModel& c, const std::vector<NormalizedModel>& models,
                        const std::vector<std::vector<bool>>& kept) {
  // Σ_i d(M, M^i) with eq. (5), each set m counting only its kept models.
  const int sets = kNormalizedFrames - 1;
  double total = 0;
  for (int m = 0; m < sets; ++m)
    for (std::size_t i = 0; i < models.size(); ++i)
      if (kept[m][i]) total += frame_distance(c, models[i], m) / sets;
  return total;
}

ClassAnalysis analyze_class(const std::vector<NormalizedModel>& models, const AnalysisOptions& o) {
  if (models.empty()) throw Error("no models to analyse");
  const int n = static_cast<int>(models.size());
  const int sets = kNormalizedFrames - 1;
  const Eigen::Index nodes = models[0].frames[0].rows();
  ClassAnalysis out;
  out.expression = models[0].expression;
  out.models = n;

  // Eq. (6) per displacement set; trim round(α n) models (at least one kept).
  const int trim = std::min(n - 1, static_cast<int>(std::lround(o.alpha * n)));
  std::vector<bool> ever_trimmed(n, false);
  out.kept.assign(sets, std::vector<bool>(n, true));
  for (int m = 0; m < sets && n > 1; ++m) {
    std::vector<std::pair<double, int>> dt;
    for (int i = 0; i < n; ++i) {
      double s = 0;
      for (int j = 0; j < n; ++j)
        if (j != i) s += frame_distance(models[i], models[j], m);
      dt.emplace_back(s / (n - 1), i);
    }
    std::sort(dt.begin(), dt.end(), std::greater<>());
    for (int k = 0; k < trim; ++k) {
      out.kept[m][dt[k].second] = false;
      ever_trimmed[dt[k].second] = true;
    }
  }
  for (int i = 0; i < n; ++i)
    if (ever_trimmed[i]) out.trimmed_models.push_back(i);

  // The neutral of a representative: the geometric median of the normalised neutrals.
  Points2 neutral(nodes, 2);
  for (Eigen::Index k = 0; k < nodes; ++k) {
    std::vector<Eigen::Vector2d> pts;
    for (const auto& mdl : models) pts.push_back(mdl.frames[0].row(k).transpose());
    neutral.row(k) =
        geometric_median(pts, o.weiszfeld_iterations, o.weiszfeld_tolerance).transpose();
  }
  std::vector<double> aspects;
  for (const auto& mdl : models) aspects.push_back(mdl.aspect);
  const double aspect = median_of(aspects);
  auto build = [&](const std::vector<Points2>& tau, const char* suffix) {
    NormalizedModel r;
    r.id = out.expression + suffix;
    r.expression = out.expression;
    r.aspect = aspect;
    r.frames.push_back(neutral);
    for (int m = 0; m < sets; ++m) r.frames.push_back(r.frames.back() + tau[m]);
    return r;
  };
  // Exact median per (set, node): Weiszfeld on the kept models' displacement vectors.
  auto exact = [&](const std::vector<std::vector<bool>>& kept) {
    std::vector<Points2> tau(sets, Points2(nodes, 2));
    for (int m = 0; m < sets; ++m)
      for (Eigen::Index k = 0; k < nodes; ++k) {
        std::vector<Eigen::Vector2d> v;
        for (int i = 0; i < n; ++i)
          if (kept[m][i])
            v.push_back((models[i].frames[m + 1].row(k) - models[i].frames[m].row(k)).transpose());
        tau[m].row(k) =
            geometric_median(v, o.weiszfeld_iterations, o.weiszfeld_tolerance).transpose();
      }
    return tau;
  };
  out.median = build(exact(out.kept), "_median");
  const std::vector<std::vector<bool>> all(sets, std::vector<bool>(n, true));
  out.median_untrimmed = build(exact(all), "_median_untrimmed");

  // Greedy search (the paper's [11]): start from the set median, then per (set, node)
  // take the data vector that lowers the objective most — the search never leaves the data.
  int best = 0;
  double best_obj = std::numeric_limits<double>::infinity();
  for (int c = 0; c < n; ++c) {
    const double obj = median_objective(models[c], models, out.kept);
    if (obj < best_obj) best_obj = obj, best = c;
  }
  out.objective_set_median = best_obj;
  std::vector<Points2> greedy = displacements(models[best]);
  for (int m = 0; m < sets; ++m)
    for (Eigen::Index k = 0; k < nodes; ++k) {
      auto cost = [&](const Eigen::Vector2d& t) {
        double s = 0;
        for (int i = 0; i < n; ++i)
          if (out.kept[m][i])
            s += (t - (models[i].frames[m + 1].row(k) - models[i].frames[m].row(k)).transpose())
                     .norm();
        return s;
      };
      Eigen::Vector2d pick = greedy[m].row(k).transpose();
      double pick_cost = cost(pick);
      for (int i = 0; i < n; ++i) {
        if (!out.kept[m][i]) continue;
        const Eigen::Vector2d t =
            (models[i].frames[m + 1].row(k) - models[i].frames[m].row(k)).transpose();
        const double c = cost(t);
        if (c < pick_cost) pick = t, pick_cost = c;
      }
      greedy[m].row(k) = pick.transpose();
    }
  out.objective_greedy = median_objective(build(greedy, "_greedy"), models, out.kept);
  out.objective_exact = median_objective(out.median, models, out.kept);

  // Eq. (8).
  std::vector<double> d_all, d_kept;
  for (int i = 0; i < n; ++i) {
    d_all.push_back(model_distance(models[i], out.median_untrimmed));
    if (!ever_trimmed[i]) d_kept.push_back(model_distance(models[i], out.median));
  }
  out.mad_untrimmed = median_of(d_all);
  if (d_kept.empty()) {
    out.mad = std::numeric_limits<double>::quiet_NaN();
    out.note = "every model was trimmed in some displacement set (n = " + std::to_string(n) + ", " +
               std::to_string(trim) +
               " trimmed per set), so no model is left to measure the trimmed MAD on; "
               "lower alpha or add models";
  } else {
    out.mad = median_of(d_kept);
  }
  return out;
}

}  // namespace fapkit
