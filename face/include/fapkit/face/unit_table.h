// A linear table from a few "units" to FAP values, and its bounded inverse: the one
// solver behind FAP ↔ action units (action_units.h) and FAP ↔ ARKit blendshapes
// (converters/arkit.h).
//
// Forward, unit k at x_k gives the FAP values Σ_k x_k × column_k. Backward, a frame's
// FAPs give the units in [0, max] whose FAPs come closest:
//   min ‖D (A x − f)‖² + Σ_k ‖D a_k‖² (sparsity x_k + ridge x_k²)  over 0 ≤ x ≤ max,
// by cyclic coordinate descent. D scales each FAP row by 1 / its largest |entry| when
// `scale_rows` is set, so that FAPs in different units (1e-5 rad, MNS/1024) weigh alike;
// the sparsity term (relative to each unit's own size) picks the fewest units where several
// explain the same motion (an eye that looks in and out at once, a lip stretch that a
// smile and a frown together would also make), at the cost of lowering every unit by
// sparsity / 2; a small ridge keeps those ties solvable.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "fapkit/fap/stream.h"

namespace fapkit {

struct UnitTerm {
  int fap;
  double per_unit;  // the FAP's value when the unit is 1
};

class UnitTable {
 public:
  UnitTable(const std::vector<std::vector<UnitTerm>>& columns, double max_unit, double ridge,
            double sparsity, bool scale_rows);

  const std::vector<int>& faps() const { return faps_; }  // the FAPs the table uses, ascending
  Eigen::Index units() const { return a_.cols(); }
  // The FAP values of `x`, in faps() order.
  Eigen::VectorXd values(const Eigen::VectorXd& x) const { return a_ * x; }
  // The units for a frame's FAPs (absent FAPs count as 0). `x` is the start (the previous
  // frame's answer converges fastest) and the result.
  void solve(const FapFrame& frame, Eigen::VectorXd& x) const;

 private:
  std::vector<int> faps_;
  Eigen::MatrixXd a_;        // FAP rows × unit columns
  Eigen::VectorXd row_scale_;
  Eigen::MatrixXd normal_;   // (DA)ᵀ DA, its diagonal × (1 + ridge)
  Eigen::MatrixXd da_t_;     // (DA)ᵀ
  Eigen::VectorXd penalty_;  // the sparsity term's gradient / 2
  double max_unit_;
};

}  // namespace fapkit
