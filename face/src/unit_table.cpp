#include "fapkit/face/unit_table.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>

namespace fapkit {

UnitTable::UnitTable(const std::vector<std::vector<UnitTerm>>& columns, double max_unit,
                     double ridge, bool scale_rows)
    : max_unit_(max_unit) {
  std::map<int, Eigen::Index> row;
  for (const auto& c : columns)
    for (const UnitTerm& t : c) row.emplace(t.fap, 0);
  for (auto& [fap, r] : row) {
    r = static_cast<Eigen::Index>(faps_.size());
    faps_.push_back(fap);
  }
  a_ = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(faps_.size()),
                             static_cast<Eigen::Index>(columns.size()));
  for (std::size_t c = 0; c < columns.size(); ++c)
    for (const UnitTerm& t : columns[c]) a_(row[t.fap], static_cast<Eigen::Index>(c)) += t.per_unit;
  row_scale_ = Eigen::VectorXd::Ones(a_.rows());
  if (scale_rows)
    for (Eigen::Index r = 0; r < a_.rows(); ++r) {
      const double m = a_.row(r).cwiseAbs().maxCoeff();
      if (m > 0) row_scale_(r) = 1 / m;
    }
  const Eigen::MatrixXd da = row_scale_.asDiagonal() * a_;
  da_t_ = da.transpose();
  normal_ = da_t_ * da;
  normal_.diagonal() *= 1 + ridge;  // relative to each unit's own size
}

void UnitTable::solve(const FapFrame& frame, Eigen::VectorXd& x) const {
  const Eigen::Index n = a_.cols();
  if (x.size() != n) x = Eigen::VectorXd::Zero(n);
  x = x.cwiseMax(0.0).cwiseMin(max_unit_);
  Eigen::VectorXd f(a_.rows());
  for (std::size_t r = 0; r < faps_.size(); ++r)
    f(static_cast<Eigen::Index>(r)) = frame.has(faps_[r]) ? frame.get(faps_[r]) : 0;
  const Eigen::VectorXd atb = da_t_ * row_scale_.cwiseProduct(f);
  // A primal active-set method for the box-constrained quadratic: the units at a bound
  // stay there while the others take the unconstrained optimum given them; a step that
  // would leave the box stops at the first bound; a bound unit whose gradient points into
  // the box is let go. Finite; a few rounds from the previous frame's answer.
  std::vector<char> held(static_cast<std::size_t>(n));
  auto at_bound = [&](Eigen::Index k) { return x(k) <= 0 || x(k) >= max_unit_; };
  for (Eigen::Index k = 0; k < n; ++k)
    held[static_cast<std::size_t>(k)] = normal_(k, k) <= 0 || at_bound(k);
  for (int round = 0; round < 4 * n + 8; ++round) {
    std::vector<Eigen::Index> free;
    for (Eigen::Index k = 0; k < n; ++k)
      if (!held[static_cast<std::size_t>(k)]) free.push_back(k);
    bool moved_fully = true;
    if (!free.empty()) {
      const auto m = static_cast<Eigen::Index>(free.size());
      Eigen::MatrixXd h(m, m);
      Eigen::VectorXd rhs(m);
      for (Eigen::Index i = 0; i < m; ++i) {
        rhs(i) = atb(free[static_cast<std::size_t>(i)]);
        for (Eigen::Index k = 0; k < n; ++k)
          if (held[static_cast<std::size_t>(k)]) rhs(i) -= normal_(free[static_cast<std::size_t>(i)], k) * x(k);
        for (Eigen::Index j = 0; j < m; ++j)
          h(i, j) = normal_(free[static_cast<std::size_t>(i)], free[static_cast<std::size_t>(j)]);
      }
      const Eigen::VectorXd y = h.ldlt().solve(rhs);
      double step = 1;  // along y − x, as far as the box allows
      Eigen::Index stop = -1;
      for (Eigen::Index i = 0; i < m; ++i) {
        const Eigen::Index k = free[static_cast<std::size_t>(i)];
        const double d = y(i) - x(k);
        if (y(i) < 0 && d < 0 && -x(k) / d < step) step = -x(k) / d, stop = k;
        if (y(i) > max_unit_ && d > 0 && (max_unit_ - x(k)) / d < step)
          step = (max_unit_ - x(k)) / d, stop = k;
      }
      for (Eigen::Index i = 0; i < m; ++i) {
        const Eigen::Index k = free[static_cast<std::size_t>(i)];
        x(k) = std::clamp(x(k) + step * (y(i) - x(k)), 0.0, max_unit_);
      }
      if (stop >= 0) {
        x(stop) = x(stop) < max_unit_ / 2 ? 0.0 : max_unit_;
        held[static_cast<std::size_t>(stop)] = 1;
        moved_fully = false;
      }
    }
    if (!moved_fully) continue;
    // At the optimum for this active set: let go the bound units that would move inwards.
    const Eigen::VectorXd grad = normal_ * x - atb;
    Eigen::Index release = -1;
    double most = 1e-12;
    for (Eigen::Index k = 0; k < n; ++k) {
      if (!held[static_cast<std::size_t>(k)] || normal_(k, k) <= 0) continue;
      const double inward = x(k) <= 0 ? -grad(k) : grad(k);  // at 0: moving up helps if grad < 0
      if (inward > most) most = inward, release = k;
    }
    if (release < 0) return;
    held[static_cast<std::size_t>(release)] = 0;
  }
}

}  // namespace fapkit
