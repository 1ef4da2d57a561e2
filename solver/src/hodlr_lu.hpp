#pragma once
// HodlrLU (private to solver/src): the face Newton matrix
//   N = S(X, X) - diag(w) S(Z, X) - d blockdiag(dF/dv)
// (face_system.hpp; X the face unknowns, Z the u_z row of each unknown's node)
// factorized in the hierarchical form of its CompressedSchur S~: a leaf's block is
// dense (an LU), and a cluster with children c0, c1 is
//   N_c = diag(N_c0, N_c1) + [P 0; 0 X] [0 Y; Q 0]^T,
// its off-diagonal blocks P Q^T and X Y^T the rows of S~'s U V^T with the w term
// (w couples a node's own dofs only, so it never leaves a cluster) and the
// friction inside the leaves. N_c^-1 then follows from the children's by the
// Woodbury identity, with a capacitance matrix of twice the block's rank:
// cost O(n k^2 log^2 n) per factorization and O(n k log n) per solve. The LU only
// maps residuals (evaluated with S~) to chord corrections, so its blocks are cut
// to the coarser tolerance `tau`: fewer ranks, a cheaper refresh, the same answer.
// For the same reason it is held and solved in single precision, as the dense
// method's LU is: half the memory traffic of the solves, which are memory-bound.
#include <Eigen/Dense>
#include <vector>

#include "compressed_schur.hpp"
#include "dense_lapack.hpp"
#include "face_system.hpp"

namespace groove::detail {

class HodlrLU {
 public:
  /// Where the unknowns of the contact state of `dofs` sit in S~'s clusters (once
  /// per contact state; every factorize() until the next uses it).
  void setUnknowns(const CompressedSchur& S, const FaceDofs& dofs);
  void factorize(const CompressedSchur& S, const FaceDofs& dofs, const FrictionLinearization& lin, double d,
                 double tau);
  /// N^-1 r over the face unknowns (NaN or inf where N is singular).
  Eigen::VectorXd solve(const Eigen::VectorXd& r) const;
  double bytes() const;

 private:
  // Solves of at least this many unknowns run their halves side by side.
  static constexpr int kSideBySide = 1024;
  struct Node {
    int begin = 0, end = 0;  // unknown positions
    PivotedLU<float> lu;                      // a leaf's block
    Eigen::MatrixXf P, Q, X, Y;               // top right P Q^T, bottom left X Y^T
    Eigen::MatrixXf Z0, Z1;                   // N_c0^-1 P, N_c1^-1 X
    PivotedLU<float> K;                       // I + [0, Q^T Z1; Y^T Z0, 0]
  };
  void leaf(int c, const CompressedSchur& S, const FaceDofs& dofs, const FrictionLinearization& lin, double d);
  void coupling(int c, const CompressedSchur& S, const FrictionLinearization& lin, double tau);
  void solveIn(int c, Eigen::Ref<Eigen::MatrixXf> B) const;  // B := N_c^-1 B

  const ClusterTree* tree_ = nullptr;
  std::vector<Node> nodes_;
  std::vector<int> order_;  // unknown position -> face unknown
  std::vector<int> where_;  // face unknown -> unknown position
  std::vector<int> zpos_;   // unknown position -> position of its node's u_z row in S~, or -1
  std::vector<int> spos_;   // unknown position -> its own position in S~
};

}  // namespace groove::detail
