#include "fapkit/analysis/statistics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "fapkit/base/error.h"
#include "fapkit/base/parallel.h"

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

namespace {

// Every model's displacement sets τ_m (eq. 2), contiguous: [model][set][node][x, y].
struct DisplacementTable {
  int n = 0, sets = 0, nodes = 0;
  std::vector<double> data;
  explicit DisplacementTable(const std::vector<NormalizedModel>& models)
      : n(static_cast<int>(models.size())),
        sets(kNormalizedFrames - 1),
        nodes(static_cast<int>(models[0].frames[0].rows())),
        data(static_cast<std::size_t>(n) * sets * nodes * 2) {
    for (int i = 0; i < n; ++i) {
      if (models[i].frames.size() != models[0].frames.size() || models[i].frames[0].rows() != nodes)
        throw Error("models '" + models[0].id + "' and '" + models[i].id +
                    "' differ in frames or nodes");
      for (int m = 0; m < sets; ++m) {
        double* t = at(i, m);
        for (int k = 0; k < nodes; ++k) {
          t[2 * k] = models[i].frames[m + 1](k, 0) - models[i].frames[m](k, 0);
          t[2 * k + 1] = models[i].frames[m + 1](k, 1) - models[i].frames[m](k, 1);
        }
      }
    }
  }
  double* at(int i, int m) {
    return data.data() + (static_cast<std::size_t>(i) * sets + m) * nodes * 2;
  }
  const double* at(int i, int m) const {
    return data.data() + (static_cast<std::size_t>(i) * sets + m) * nodes * 2;
  }
  Eigen::Vector2d vec(int i, int m, int k) const {
    const double* t = at(i, m) + 2 * k;
    return {t[0], t[1]};
  }
  // Eq. (4) between models i and j in set m.
  double distance(int i, int j, int m) const {
    const double *a = at(i, m), *b = at(j, m);
    double s = 0;
    for (int k = 0; k < nodes; ++k) {
      const double dx = a[2 * k] - b[2 * k], dy = a[2 * k + 1] - b[2 * k + 1];
      s += std::sqrt(dx * dx + dy * dy);
    }
    return s / nodes;
  }
  // out[m][i] = Σ_{j ≠ i} d_f(i, j, m): each unordered pair computed once, on every core.
  std::vector<std::vector<double>> row_sums() const {
    const int threads = worker_count();
    std::vector<std::vector<double>> partial(static_cast<std::size_t>(threads) * sets,
                                             std::vector<double>(n, 0.0));
    parallel_for(
        n,
        [&](int b, int e, int worker) {
          for (int i = b; i < e; ++i)
            for (int j = i + 1; j < n; ++j)
              for (int m = 0; m < sets; ++m) {
                const double d = distance(i, j, m);
                partial[static_cast<std::size_t>(worker) * sets + m][i] += d;
                partial[static_cast<std::size_t>(worker) * sets + m][j] += d;
              }
        },
        8);
    std::vector<std::vector<double>> out(sets, std::vector<double>(n, 0.0));
    for (int t = 0; t < threads; ++t)
      for (int m = 0; m < sets; ++m)
        for (int i = 0; i < n; ++i) out[m][i] += partial[static_cast<std::size_t>(t) * sets + m][i];
    return out;
  }
};

// Eq. (6) per displacement set: the round(α n) models furthest from the others trimmed
// (at least one kept); `trimmed_in[m]` lists them per set.
int trim_models(const std::vector<std::vector<double>>& sums, double alpha, int n, ClassAnalysis& out,
                std::vector<std::vector<int>>& trimmed_in, std::vector<bool>& ever_trimmed) {
  const int sets = kNormalizedFrames - 1;
  const int trim = std::min(n - 1, static_cast<int>(std::lround(alpha * n)));
  ever_trimmed.assign(n, false);
  out.kept.assign(sets, std::vector<bool>(n, true));
  trimmed_in.assign(sets, {});
  if (n > 1) {
    for (int m = 0; m < sets; ++m) {
      std::vector<std::pair<double, int>> dt;
      for (int i = 0; i < n; ++i) dt.emplace_back(sums[m][i] / (n - 1), i);
      std::sort(dt.begin(), dt.end(), std::greater<>());
      for (int k = 0; k < trim; ++k) {
        out.kept[m][dt[k].second] = false;
        ever_trimmed[dt[k].second] = true;
        trimmed_in[m].push_back(dt[k].second);
      }
    }
  }
  for (int i = 0; i < n; ++i)
    if (ever_trimmed[i]) out.trimmed_models.push_back(i);
  return trim;
}

// The neutral of a representative: the geometric median of the normalised neutrals.
Points2 median_neutral(const std::vector<NormalizedModel>& models, const AnalysisOptions& o) {
  const Eigen::Index nodes = models[0].frames[0].rows();
  Points2 neutral(nodes, 2);
  parallel_for(
      static_cast<int>(nodes),
      [&](int b, int e, int) {
        for (int k = b; k < e; ++k) {
          std::vector<Eigen::Vector2d> pts;
          for (const auto& mdl : models) pts.push_back(mdl.frames[0].row(k).transpose());
          neutral.row(k) =
              geometric_median(pts, o.weiszfeld_iterations, o.weiszfeld_tolerance).transpose();
        }
      },
      1);
  return neutral;
}

// The exact median per (set, node): Weiszfeld on the kept models' displacement vectors.
std::vector<Points2> exact_medians(const DisplacementTable& table, const std::vector<std::vector<bool>>& kept,
                                   const AnalysisOptions& o) {
  const int sets = table.sets, nodes = table.nodes, n = table.n;
  std::vector<Points2> tau(sets, Points2(nodes, 2));
  parallel_for(
      sets * nodes,
      [&](int b, int e, int) {
        std::vector<Eigen::Vector2d> v;
        for (int c = b; c < e; ++c) {
          const int m = c / nodes, k = c % nodes;
          v.clear();
          for (int i = 0; i < n; ++i)
            if (kept[m][i]) v.push_back(table.vec(i, m, k));
          tau[m].row(k) =
              geometric_median(v, o.weiszfeld_iterations, o.weiszfeld_tolerance).transpose();
        }
      },
      1);
  return tau;
}

// The set median: the model with the least objective, Σ_m Σ_kept d_f / sets — the row sums
// less the distances to the models trimmed in each set. Returns its index.
int set_median(const DisplacementTable& table, const std::vector<std::vector<double>>& sums,
               const std::vector<std::vector<int>>& trimmed_in, double& best_objective) {
  const int sets = table.sets, n = table.n;
  std::vector<double> objective(n, 0.0);
  parallel_for(
      n,
      [&](int b, int e, int) {
        for (int c = b; c < e; ++c)
          for (int m = 0; m < sets; ++m) {
            double kept_sum = sums[m][c];
            for (int i : trimmed_in[m]) kept_sum -= table.distance(c, i, m);
            objective[c] += kept_sum / sets;
          }
      },
      8);
  int best = 0;
  best_objective = std::numeric_limits<double>::infinity();
  for (int c = 0; c < n; ++c)
    if (objective[c] < best_objective) best_objective = objective[c], best = c;
  return best;
}

// The greedy search (the paper's [11]), from the set median's displacements `greedy`: per
// (set, node) the kept vector with the least Σ‖t − t_i‖ (a medoid), if it beats the set
// median's — the search never leaves the data. Exact, and fast: candidates in order of
// distance to the exact median g, stopped by the triangle inequality (cost(t) ≥
// n‖t − g‖ − cost(g)), each sum abandoned once it exceeds the best.
void greedy_medians(const DisplacementTable& table, const std::vector<std::vector<bool>>& kept,
                    const std::vector<Points2>& tau_exact, std::vector<Points2>& greedy) {
  const int sets = table.sets, nodes = table.nodes, n = table.n;
  parallel_for(
      sets * nodes,
      [&](int b, int e, int) {
        std::vector<Eigen::Vector2d> kept_t;
        std::vector<std::pair<double, int>> order;
        for (int c = b; c < e; ++c) {
          const int m = c / nodes, k = c % nodes;
          kept_t.clear();
          for (int i = 0; i < n; ++i)
            if (kept[m][i]) kept_t.push_back(table.vec(i, m, k));
          const Eigen::Vector2d g = tau_exact[m].row(k).transpose();
          auto cost = [&](const Eigen::Vector2d& t, double stop) {
            double s = 0;
            for (const Eigen::Vector2d& ti : kept_t) {
              s += (t - ti).norm();
              if (s >= stop) break;
            }
            return s;
          };
          Eigen::Vector2d pick = greedy[m].row(k).transpose();
          double pick_cost = cost(pick, std::numeric_limits<double>::infinity());
          const double cost_g = cost(g, std::numeric_limits<double>::infinity());
          order.clear();
          for (std::size_t i = 0; i < kept_t.size(); ++i)
            order.emplace_back((kept_t[i] - g).norm(), static_cast<int>(i));
          std::sort(order.begin(), order.end());
          for (const auto& [r, i] : order) {
            if (static_cast<double>(kept_t.size()) * r - cost_g >= pick_cost) break;
            const double ci = cost(kept_t[i], pick_cost);
            if (ci < pick_cost) pick = kept_t[i], pick_cost = ci;
          }
          greedy[m].row(k) = pick.transpose();
        }
      },
      1);
}

// Eq. (8): the MAD of the models' distances to the median, with and without trimming.
void dispersion(const std::vector<NormalizedModel>& models, const std::vector<bool>& ever_trimmed,
                int trim, ClassAnalysis& out) {
  const int n = static_cast<int>(models.size());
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
}

}  // namespace

ClassAnalysis analyze_class(const std::vector<NormalizedModel>& models, const AnalysisOptions& o) {
  if (models.empty()) throw Error("no models to analyse");
  const int n = static_cast<int>(models.size());
  const int sets = kNormalizedFrames - 1;
  const DisplacementTable table(models);
  ClassAnalysis out;
  out.expression = models[0].expression;
  out.models = n;
  // Σ_j d_f(i, j, m), the one pass over all pairs (the set median below reuses it).
  const auto sums = table.row_sums();
  std::vector<std::vector<int>> trimmed_in;
  std::vector<bool> ever_trimmed;
  const int trim = trim_models(sums, o.alpha, n, out, trimmed_in, ever_trimmed);

  const Points2 neutral = median_neutral(models, o);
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
  const std::vector<Points2> tau_exact = exact_medians(table, out.kept, o);
  out.median = build(tau_exact, "_median");
  const std::vector<std::vector<bool>> all(sets, std::vector<bool>(n, true));
  out.median_untrimmed = build(exact_medians(table, all, o), "_median_untrimmed");

  const int best = set_median(table, sums, trimmed_in, out.objective_set_median);
  std::vector<Points2> greedy = displacements(models[best]);
  greedy_medians(table, out.kept, tau_exact, greedy);
  out.objective_greedy = median_objective(build(greedy, "_greedy"), models, out.kept);
  out.objective_exact = median_objective(out.median, models, out.kept);
  dispersion(models, ever_trimmed, trim, out);
  return out;
}

}  // namespace fapkit
