#pragma once
// CompressedSchur (private to solver/src): the Schur complement S of one step size
// on the whole contact face in hierarchical off-diagonal low-rank form (HODLR):
// over a ClusterTree of the face nodes (each node's dofs kept together), a dense
// block per leaf and, for every cluster with children c0 and c1, S(c0, c1) ~ U V^T
// (S is symmetric, so S(c1, c0) ~ V U^T). S is a smooth non-local operator on the
// face (the block's response at one node to a force at another), so these blocks
// have low numerical rank. Each is built by a randomized range finder (Halko,
// Martinsson & Tropp 2011) with its a-posteriori error bound, then truncated by an
// SVD: its 2-norm error is at most tau = rtol max_i S_ii (the bound holds with
// probability 1 - 1e-10), so |S - S~|_2 <= (levels - 1) tau.
// Storage and a product are O(n k log n) for ranks k, against n^2 dense.
#include <Eigen/Core>
#include <vector>

#include "cluster_tree.hpp"
#include "face_dofs.hpp"

namespace groove::detail {

class CompressedSchur {
 public:
  /// `S` over the face dofs in FaceDofs::face order. A leaf holds at most `leaf` nodes.
  CompressedSchur(const Eigen::MatrixXd& S, const FaceDofs& dofs, double rtol, int leaf = 32);

  /// y = S~ x over the face dofs (FaceDofs::face order).
  void apply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const;

  const ClusterTree& tree() const { return tree_; }
  int size() const { return int(perm_.size()); }  ///< face dofs
  /// Face dof -> position: every cluster's dofs are the positions [first(c), first(c+1 past)).
  int position(int face_dof) const { return pos_[face_dof]; }
  int first(int c) const { return first_[c]; }
  int last(int c) const { return last_[c]; }  ///< one past
  /// A leaf's block S(c, c) over its positions.
  const Eigen::MatrixXd& leafBlock(int c) const { return D_[c]; }
  /// For a cluster with children: S(c0, c1) ~ U V^T, rows by position within c0, c1.
  const Eigen::MatrixXd& U(int c) const { return U_[c]; }
  const Eigen::MatrixXd& V(int c) const { return V_[c]; }
  /// How many of U(c)'s leading columns (their norms are the block's singular
  /// values, descending) a coarser bound of tau' keeps: the U V^T cut to them is
  /// within tau / 2 + tau' / 2 of S's block.
  int rankAbove(int c, double tau_coarse) const;

  double tau() const { return tau_; }
  int maxRank() const;
  double bytes() const;

 private:
  // Clusters of at least this many positions run their children's products side by side.
  static constexpr int kSideBySide = 1024;
  void applyIn(int c, const Eigen::VectorXd& xp, Eigen::VectorXd& yp) const;
  ClusterTree tree_;
  std::vector<int> perm_;  // position -> face dof
  std::vector<int> pos_;   // face dof -> position
  std::vector<int> first_, last_;
  std::vector<Eigen::MatrixXd> D_, U_, V_;  // per cluster (empty where not used)
  double tau_ = 0;
};

/// B ~ U V^T with |B - U V^T|_2 <= tau (with probability 1 - 1e-10): a randomized
/// range finder whose sample grows until its a-posteriori estimate is below tau / 2,
/// truncated by an SVD at tau / 2. `seed` makes it reproducible.
void lowRank(const Eigen::MatrixXd& B, double tau, unsigned seed, Eigen::MatrixXd& U, Eigen::MatrixXd& V);

}  // namespace groove::detail
