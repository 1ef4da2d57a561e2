#pragma once
// SchurFactor (internal): one sparse Cholesky factorization of a symmetric
// positive definite matrix A = [A_bb A_bt; A_tb A_tt] whose trailing dofs t
// (the contact face) are ordered last, which gives at once
//   * the Schur complement S = A_tt - A_tb A_bb^-1 A_bt = L_tt L_tt^T, read off
//     the trailing block of the factor (no solves with many right-hand sides), and
//   * the condensed right-hand side g_t = r_t - A_tb A_bb^-1 r_b = r_t - L_tb y_b
//     from the forward solve over the leading columns, L_bb y_b = r_b, and
//   * the leading unknowns for given trailing ones, x_b = A_bb^-1 (r_b - A_bt x_t),
//     from the back solve L_bb^T x_b = y_b - L_tb^T x_t.
// A stage of the implicit integrator (condense, a small dense Newton, expand)
// then costs one forward and one back solve, neither of which touches L_tt; the
// threads share them with the same digits on any count (leading_sweeps.hpp).
// The leading block is ordered by AMD or METIS (whichever CHOLMOD finds sparser);
// CHOLMOD (supernodal, BLAS) factorizes.
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace groove::detail {

class LeadingSweeps;

class SchurFactor {
 public:
  SchurFactor();
  ~SchurFactor();
  SchurFactor(const SchurFactor&) = delete;
  SchurFactor& operator=(const SchurFactor&) = delete;

  /// A (full or lower storage, symmetric) over the dofs [b..., t...]: the first
  /// nb are the leading block. Returns false when A is not positive definite.
  /// With `like` (a factor of a matrix of the same pattern and nb), its ordering
  /// and symbolic analysis are reused: only the numeric factorization runs.
  bool compute(const Eigen::SparseMatrix<double>& A, int nb, const SchurFactor* like = nullptr);
  /// The ordering and symbolic analysis only (no values): a `like` for compute(),
  /// and the sizes a factorization will have (bytes()).
  void analyzeOnly(const Eigen::SparseMatrix<double>& A, int nb);
  /// Bytes a numeric factorization of this pattern holds: the supernodal values (in
  /// single precision only those of the leading columns, which the solves read), its
  /// integer structure, the dense S. `schur`: with the dense S (false for a factor
  /// whose S is released).
  double bytes(bool single, bool schur = true) const;
  /// Bytes a factorization holds besides while it runs: in single precision the
  /// double values, freed once S and the float copy are made.
  double factorizingBytes(bool single) const;

  const Eigen::MatrixXd& schur() const { return S_; }    ///< nt x nt
  /// Frees the dense S (for a face method that keeps it in another form).
  void releaseSchur() { S_ = Eigen::MatrixXd(); }

  /// r over [b, t] -> g_t = r_t - A_tb A_bb^-1 r_b; y keeps the forward solve for expand().
  Eigen::VectorXd condense(const Eigen::VectorXd& r, Eigen::VectorXd& y) const;
  /// x_b = A_bb^-1 (r_b - A_bt x_t), with y from condense() of the same r.
  Eigen::VectorXd expand(const Eigen::VectorXd& y, const Eigen::VectorXd& xt) const;
  Eigen::VectorXd solveLeading(const Eigen::VectorXd& r) const;  ///< A_bb^-1 r
  /// Condense and expand with a single-precision copy of the factor (the Schur
  /// complement stays the double one). For right-hand sides that are residuals:
  /// the solves' relative error is then that of a correction, ~1e-7 cond(A_bb).
  /// The double values are freed (a third of the memory): a factor made single
  /// cannot go back to double.
  void setSinglePrecision(bool single);
  long factorNonZeros() const;
  /// How condense and expand share their sweeps among threads (leading_sweeps.hpp).
  const LeadingSweeps& sweeps() const;
  int leading() const { return nb_; }

 private:
  struct Impl;
  void analyze(Eigen::SparseMatrix<double>& lower, int nb);
  void forwardLeading(Eigen::VectorXd& x) const;  // in the factor's order
  void backLeading(Eigen::VectorXd& x) const;
  template <class Sweep>
  void sweep(Eigen::VectorXd& x, Sweep&& run) const;
  Impl* impl_;
  int nb_ = 0, n_ = 0;
  bool single_ = false;
  Eigen::MatrixXd S_;
};

}  // namespace groove::detail
