// Statistical analysis of dynamic facial expression models (paper §4).
//
// Normalisation (§4.1). Each model is resampled to 5 frames (uniform in time, linear
// between frames), turned about z so its neutral eye line (3.6 → 3.5) is horizontal,
// moved so the neutral pupils' midpoint is the origin, flipped to +y up, and scaled
// anisotropically: x divided by ES0 and y by ENS0 + MNS0 (eye line to mouth), both
// measured on the neutral frame. One isotropic scale cannot make all five FAPU agree;
// these two make the horizontal (ES0, MW0) and vertical (ENS0, MNS0) proportions
// agree, which is what displacement vectors in x and y are compared by.
//
// Distances (§4.2), eqs. (2)–(5): τ_m(k) = M_{m+1}(k) − M_m(k); d_v = ‖τ^i − τ^j‖;
// d_f = mean over nodes of d_v; d = mean over the N−1 displacement sets of d_f.
// Trimming (§4.3), eq. (6): per displacement set m, drop the α share of models with
// the largest mean d_f to the others. Generalized median (§4.4), eq. (7): the
// objective Σ_i d(M, M^i) separates per (m, node) into a geometric median of 2-D
// vectors — Weiszfeld's iteration solves each exactly; the paper's greedy search
// restricted to the data is offered for comparison. Dispersion, eq. (8): the median of
// d(M^i, M_med).
#pragma once

#include <string>
#include <vector>

#include "fapkit/analysis/dynamic_model.h"
#include "fapkit/face/model.h"

namespace fapkit {

constexpr int kNormalizedFrames = 5;

// A normalised dynamic model: 5 frames × N nodes, +y up, unit-free.
struct NormalizedModel {
  std::string id, person, expression;
  std::vector<Points2> frames;
  // (ENS0 + MNS0) / ES0 of the neutral face: the ratio of the x and y scales the
  // normalisation applied, which FAPs moving along one axis in units measured along the
  // other (stretch_nose: x, in ENS) need back. A representative carries its class's median.
  double aspect = 1;
};

// How a face's neutral maps to the normalised frame: p_norm = S R (p_up − origin).
struct Normalization {
  Eigen::Matrix2d rotation = Eigen::Matrix2d::Identity();
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  Eigen::Vector2d scale = Eigen::Vector2d::Ones();  // 1/ES0, 1/(ENS0 + MNS0)
  Eigen::Vector2d apply(const Eigen::Vector2d& p_up) const {
    return scale.cwiseProduct(rotation * (p_up - origin));
  }
  // A displacement (no origin), normalised.
  Eigen::Vector2d apply_vector(const Eigen::Vector2d& d_up) const {
    return scale.cwiseProduct(rotation * d_up);
  }
  Eigen::Vector2d invert_vector(const Eigen::Vector2d& d_norm) const {
    return rotation.transpose() * d_norm.cwiseQuotient(scale);
  }
};

// The normalisation of a neutral shape (N × 2, +y up) with the model's FDP map.
Normalization neutral_normalization(const Points2& neutral_up, const FaceModel& topology);

// Image pixels (y down) → +y up.
Points2 flip_y(const Points2& p);

NormalizedModel normalize(const DynamicModel& m, const FaceModel& topology);

// Eq. (2): the displacement sets τ_m, m = 0..3 (each N × 2).
std::vector<Points2> displacements(const NormalizedModel& m);
// Eq. (4): d_f between the m-th displacement sets of two models.
double frame_distance(const NormalizedModel& a, const NormalizedModel& b, int m);
// Eq. (5).
double model_distance(const NormalizedModel& a, const NormalizedModel& b);

struct AnalysisOptions {
  double alpha = 0.10;  // trimmed share per displacement set, eq. (6)
  int weiszfeld_iterations = 200;
  double weiszfeld_tolerance = 1e-10;
};

// The representative of one class (one expression).
struct ClassAnalysis {
  std::string expression;
  int models = 0;
  // kept[m][i]: whether model i survived trimming in displacement set m.
  std::vector<std::vector<bool>> kept;
  std::vector<int> trimmed_models;   // indices trimmed in at least one set
  NormalizedModel median;            // exact (Weiszfeld), after trimming
  NormalizedModel median_untrimmed;  // exact, without trimming
  double objective_exact = 0;        // Σ over kept of eq. (5)-distance terms, exact median
  double objective_greedy = 0;       // the same objective, greedy median
  double objective_set_median = 0;   // the best single input model
  double mad = 0;                    // eq. (8), after trimming (models kept in every set);
                                     // NaN when no model is kept in every set (see note)
  double mad_untrimmed = 0;          // eq. (8), all models, untrimmed median
  std::string note;                  // why a figure is missing (the trimmed MAD), else empty
};

ClassAnalysis analyze_class(const std::vector<NormalizedModel>& models,
                            const AnalysisOptions& options = {});

// Eq. (7) objective for a candidate (per displacement set, only kept models count).
double median_objective(const NormalizedModel& candidate,
                        const std::vector<NormalizedModel>& models,
                        const std::vector<std::vector<bool>>& kept);

// The median (the mean of the two middle values for an even count; 0 when empty).
double median_of(std::vector<double> values);

// Geometric median of 2-D points (Weiszfeld, with the Vardi–Zhang fix at data points).
Eigen::Vector2d geometric_median(const std::vector<Eigen::Vector2d>& points, int iterations = 200,
                                 double tolerance = 1e-10);

}  // namespace fapkit
