// A linear table from a few "units" to FAP values, and its bounded inverse: the one
// solver behind FAP ↔ action units (action_units.h) and FAP ↔ ARKit blendshapes
// (converters/arkit.h).
//
// Forward, unit k at x_k gives the FAP values Σ_k x_k × column_k. Backward, a frame's
// FAPs give the units in [0, max] whose FAPs come closest:
//   min ‖D (A x − f)‖² + ridge Σ_k ‖D a_k‖² x_k²  over 0 ≤ x ≤ max,
// by cyclic coordinate descent. D scales each FAP row by 1 / its largest |entry| when
// `scale_rows` is set, so that FAPs in different units (1e-5 rad, MNS/1024) weigh alike;
// the ridge (relative to each unit's own size) picks the smallest weights where several
// units explain the same motion (an eye that looks in and out at once, a shape and its
// mirror image), at the cost of shrinking every answer by 1 / (1 + ridge). (A sparsity
// term instead, which picks the fewest units, was tried: on a real capture, where every
// shape is a little on, it dropped the small ones and the round trip got worse.)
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
            bool scale_rows);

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
  double max_unit_;
};

}  // namespace fapkit
