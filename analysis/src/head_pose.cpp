#include "fapkit/analysis/head_pose.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "fapkit/base/error.h"

namespace fapkit {

Vertices points_on_mesh(const Points2& points, const Vertices& mesh,
                        const std::vector<Triangle>& triangles) {
  Vertices out(points.rows(), 3);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector2d p = points.row(i).transpose();
    out.row(i) << p.x(), p.y(), 0;
    bool inside = false;
    for (const Triangle& t : triangles) {
      const Eigen::Vector2d a = mesh.row(t[0]).head<2>(), b = mesh.row(t[1]).head<2>(),
                            c = mesh.row(t[2]).head<2>();
      Eigen::Matrix2d m;
      m << b - a, c - a;
      if (std::abs(m.determinant()) < 1e-12) continue;
      const Eigen::Vector2d w = m.inverse() * (p - a);  // weights of b and c
      if (w.minCoeff() < -1e-9 || w.sum() > 1 + 1e-9) continue;
      out(i, 2) = (1 - w.sum()) * mesh(t[0], 2) + w(0) * mesh(t[1], 2) + w(1) * mesh(t[2], 2);
      inside = true;
      break;
    }
    if (inside) continue;
    Eigen::Index nearest = 0;
    (mesh.leftCols<2>().rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff(&nearest);
    out(i, 2) = mesh(nearest, 2);
  }
  return out;
}

HeadPose::HeadPose(const Vertices& neutral) {
  if (neutral.rows() < 3) throw Error("a head pose needs at least 3 points");
  const Eigen::RowVector3d mean = neutral.colwise().mean();
  centred_ = neutral.rowwise() - mean;
  theta_ << mean.x(), mean.y(), 1, 0, 0, 0;
}

namespace {

// p − (t + s Π R (X − X̄)) for every point, stacked (x, y).
Eigen::VectorXd residual(const Eigen::Matrix<double, Eigen::Dynamic, 3>& X, const Points2& p,
                         const Eigen::Matrix<double, 6, 1>& th) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(th(3), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(th(4), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(th(5), Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  Eigen::VectorXd r(2 * X.rows());
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    const Eigen::Vector3d q = R * X.row(i).transpose();
    r(2 * i) = p(i, 0) - (th(0) + th(2) * q.x());
    r(2 * i + 1) = p(i, 1) - (th(1) + th(2) * q.y());
  }
  return r;
}

}  // namespace

Eigen::Vector3d HeadPose::operator()(const Points2& points) {
  if (points.rows() != centred_.rows())
    throw Error("a head pose of " + std::to_string(centred_.rows()) + " points was given " +
                std::to_string(points.rows()));
  // Gauss–Newton with central differences: six parameters over a few points, a few steps.
  constexpr double kStep = 1e-6;
  for (int iteration = 0; iteration < 20; ++iteration) {
    const Eigen::VectorXd r = residual(centred_, points, theta_);
    Eigen::Matrix<double, Eigen::Dynamic, 6> J(r.size(), 6);
    for (int k = 0; k < 6; ++k) {
      Eigen::Matrix<double, 6, 1> up = theta_, down = theta_;
      up(k) += kStep;
      down(k) -= kStep;
      J.col(k) = (residual(centred_, points, up) - residual(centred_, points, down)) / (2 * kStep);
    }
    Eigen::Matrix<double, 6, 6> H = J.transpose() * J;
    H.diagonal().array() += 1e-9 * H.trace();
    const Eigen::Matrix<double, 6, 1> step = -H.ldlt().solve(J.transpose() * r);
    if (!step.allFinite()) break;
    theta_ += step;
    if (step.tail<3>().norm() < 1e-9 && step.head<2>().norm() < 1e-6) break;
  }
  // θ rotates in the image frame (y down); MPEG-4's has y up, which mirrors pitch and roll.
  return {-theta_(5), theta_(4), -theta_(3)};
}

std::vector<Eigen::Vector3d> head_from_nodes(const std::vector<Points2>& frames,
                                             const Vertices& neutral, const FaceModel& model) {
  std::vector<std::vector<int>> points;
  for (const char* name : kHeadPosePoints)
    if (const auto it = model.fdp.find(name); it != model.fdp.end() && !it->second.empty())
      points.push_back(it->second);
  const auto n = static_cast<Eigen::Index>(points.size());
  if (n < 3) return {};
  auto mean_of = [&](const auto& rows, auto& out) {  // each point: the mean of its vertices
    for (Eigen::Index k = 0; k < n; ++k) {
      out.row(k).setZero();
      for (int v : points[static_cast<std::size_t>(k)]) out.row(k) += rows.row(v);
      out.row(k) /= static_cast<double>(points[static_cast<std::size_t>(k)].size());
    }
  };
  Vertices x(n, 3);
  mean_of(neutral, x);
  HeadPose pose(x);
  std::vector<Eigen::Vector3d> out;
  out.reserve(frames.size());
  Points2 p(n, 2);
  for (const Points2& f : frames) {
    mean_of(f, p);
    out.push_back(pose(p));
  }
  return out;
}

}  // namespace fapkit
