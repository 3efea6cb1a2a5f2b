#include "fapkit/face/deform.h"

#include <Eigen/SparseCore>
#include <cmath>

#include "fapkit/base/error.h"

namespace fapkit {

SpringMesh::SpringMesh(const Vertices& rest, const std::vector<Triangle>& triangles)
    : n_(static_cast<int>(rest.rows())), edges_(mesh_edges(triangles)) {
  k_.reserve(edges_.size());
  double mean = 0;
  for (const auto& e : edges_) mean += (rest.row(e[0]) - rest.row(e[1])).norm();
  mean = edges_.empty() ? 1 : mean / static_cast<double>(edges_.size());
  for (const auto& e : edges_) {
    const double len = (rest.row(e[0]) - rest.row(e[1])).norm();
    // k = 1 / length, relative to the mean edge; coincident vertices (closed lips)
    // get the mean stiffness rather than an infinite one.
    k_.push_back(len > 1e-9 * mean ? mean / len : 1.0);
  }
}

Deformer::Deformer(const SpringMesh& mesh, const std::vector<Pull>& pulls)
    : n_(mesh.n_), pulls_(pulls), free_index_(mesh.n_, 0) {
  // Mark hard pulls; give free nodes their rows.
  std::vector<int> hard_index(n_, -1);
  int hard_count = 0;
  for (const Pull& p : pulls_) {
    if (p.vertex < 0 || p.vertex >= n_)
      throw Error("pull on vertex " + std::to_string(p.vertex) + ", outside 0.." +
                  std::to_string(n_ - 1));
    if (!(p.weight > 0)) throw Error("pull weight must be > 0");
    if (free_index_[p.vertex] == -2 || hard_index[p.vertex] >= 0)
      throw Error("vertex " + std::to_string(p.vertex) + " is pulled twice");
    if (std::isinf(p.weight)) {
      hard_index[p.vertex] = hard_count++;
    } else {
      free_index_[p.vertex] = -2;  // soft: still free, marked for the duplicate check
    }
  }
  for (int v = 0; v < n_; ++v) {
    if (hard_index[v] >= 0) {
      free_index_[v] = -1;
    } else {
      free_index_[v] = static_cast<int>(free_nodes_.size());
      free_nodes_.push_back(v);
    }
  }
  const int nf = static_cast<int>(free_nodes_.size());
  double mean_k = 0;
  for (double k : mesh.k_) mean_k += k;
  mean_k = mesh.k_.empty() ? 1 : mean_k / static_cast<double>(mesh.k_.size());

  std::vector<Eigen::Triplet<double>> a, c;
  for (std::size_t e = 0; e < mesh.edges_.size(); ++e) {
    const int i = mesh.edges_[e][0], j = mesh.edges_[e][1];
    const double k = mesh.k_[e];
    const int fi = free_index_[i], fj = free_index_[j];
    if (fi >= 0) a.emplace_back(fi, fi, k);
    if (fj >= 0) a.emplace_back(fj, fj, k);
    if (fi >= 0 && fj >= 0) {
      a.emplace_back(fi, fj, -k);
      a.emplace_back(fj, fi, -k);
    } else if (fi >= 0) {
      c.emplace_back(fi, hard_index[j], k);  // −L_fh = +k
    } else if (fj >= 0) {
      c.emplace_back(fj, hard_index[i], k);
    }
  }
  for (const Pull& p : pulls_) {
    const int f = free_index_[p.vertex];
    soft_.push_back({f, std::isinf(p.weight) ? 0.0 : p.weight * mean_k});
    if (f >= 0) a.emplace_back(f, f, p.weight * mean_k);
  }
  // A tiny diagonal keeps nodes that no pull reaches (unused vertices, detached parts)
  // at zero displacement instead of making the system singular.
  for (int f = 0; f < nf; ++f) a.emplace_back(f, f, 1e-9 * mean_k);
  Eigen::SparseMatrix<double> A(nf, nf);
  A.setFromTriplets(a.begin(), a.end());
  coupling_.resize(nf, hard_count);
  coupling_.setFromTriplets(c.begin(), c.end());
  llt_ = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>(A);
  if (llt_->info() != Eigen::Success) throw Error("spring mesh factorisation failed");
  // Hard pull k → its column in coupling_: the order they were counted in.
}

Vertices Deformer::solve(const Vertices& d) const {
  if (d.rows() != static_cast<Eigen::Index>(pulls_.size()))
    throw Error("deformation needs " + std::to_string(pulls_.size()) + " target rows, got " +
                std::to_string(d.rows()));
  const int nf = static_cast<int>(free_nodes_.size());
  Eigen::MatrixXd hard(coupling_.cols(), 3);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(nf, 3);
  int h = 0;
  for (std::size_t p = 0; p < pulls_.size(); ++p) {
    const auto [f, w] = soft_[p];
    if (f < 0) {
      hard.row(h++) = d.row(static_cast<Eigen::Index>(p));
    } else {
      b.row(f) += w * d.row(static_cast<Eigen::Index>(p));
    }
  }
  if (coupling_.cols() > 0) b += coupling_ * hard;
  const Eigen::MatrixXd u_free = nf > 0 ? Eigen::MatrixXd(llt_->solve(b)) : Eigen::MatrixXd(0, 3);
  Vertices u(n_, 3);
  for (int f = 0; f < nf; ++f) u.row(free_nodes_[f]) = u_free.row(f);
  h = 0;
  for (std::size_t p = 0; p < pulls_.size(); ++p)
    if (soft_[p].first < 0) u.row(pulls_[p].vertex) = hard.row(h++);
  return u;
}

}  // namespace fapkit
