// The spring mesh (paper §2–§3): mesh edges are springs, some nodes are pulled towards
// targets, and every node's displacement u follows from
//
//   minimise  Σ_edges k_ij ‖u_i − u_j‖²  +  Σ_soft w_c ‖u_c − d_c‖²   subject to  u_h = d_h
//
// with k_ij = 1 / rest length (so a dense patch is not stiffer than a sparse one),
// soft pulls of weight w_c and hard pulls h that reach their targets exactly. The
// minimiser is linear in the targets d, so the matrix over the free nodes (L + W) is
// factorised once per topology and pull set (sparse Cholesky, Eigen SimplicialLDLT)
// and each new set of targets costs one back-substitution. The same engine serves
// fitting (clicked correspondences pull), tracking (well-tracked nodes pull, lost ones
// follow) and playback (FDP points moved by FAPs pull the rest).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <limits>
#include <memory>
#include <vector>

#include "fapkit/face/model.h"

namespace fapkit {

// A pulled node. weight = infinity: a hard pull.
struct Pull {
  int vertex = 0;
  double weight = std::numeric_limits<double>::infinity();
};

class SpringMesh {
 public:
  // `rest` gives the rest lengths (N × 3; 2-D meshes leave z at 0).
  SpringMesh(const Vertices& rest, const std::vector<Triangle>& triangles);

  int vertex_count() const { return n_; }
  const std::vector<std::array<int, 2>>& edges() const { return edges_; }
  const std::vector<double>& stiffness() const { return k_; }

 private:
  friend class Deformer;
  int n_;
  std::vector<std::array<int, 2>> edges_;
  std::vector<double> k_;
};

// A factorisation of the spring mesh for one pull set.
class Deformer {
 public:
  // Throws fapkit::Error on out-of-range or duplicate pull vertices.
  Deformer(const SpringMesh& mesh, const std::vector<Pull>& pulls);

  // Displacements of all nodes (N × 3) given the pulled nodes' target displacements
  // (one row per pull, in the order given to the constructor).
  Vertices solve(const Vertices& pull_displacements) const;

  const std::vector<Pull>& pulls() const { return pulls_; }

 private:
  int n_;
  std::vector<Pull> pulls_;
  std::vector<int> free_index_;               // node → row in the free system, -1 for hard pulls
  std::vector<int> free_nodes_;               // row → node
  Eigen::SparseMatrix<double> coupling_;      // free × hard: −L_fh
  std::vector<std::pair<int, double>> soft_;  // (free row, weight), per pull (row -1 if hard)
  std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> llt_;
};

}  // namespace fapkit
