#pragma once
// GMRES with right preconditioning (private to solver/src): solves A x = b to a
// relative residual `rtol` in at most `max_iterations` (no restart: the face
// systems it serves converge in a few iterations or call for a new preconditioner).
// A and the preconditioner P ~ A^-1 are callables y = f(x). Modified Gram-Schmidt
// Arnoldi, Givens rotations for the least-squares problem.
#include <Eigen/Dense>
#include <cmath>
#include <vector>

namespace groove::detail {

struct GmresResult {
  int iterations = 0;
  double relative_residual = 0;  ///< |b - A x| / |b| as the recurrence has it
  bool converged = false;
};

template <class Apply, class Precondition>
GmresResult gmres(Apply&& A, Precondition&& P, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                  double rtol, int max_iterations) {
  GmresResult out;
  const Eigen::Index n = b.size();
  x.setZero(n);
  const double beta = b.norm();
  if (!(beta > 0)) {
    out.converged = std::isfinite(beta);
    return out;
  }
  const int m = max_iterations;
  Eigen::MatrixXd V(n, m + 1), H = Eigen::MatrixXd::Zero(m + 1, m);
  std::vector<Eigen::VectorXd> Z;  // the preconditioned directions
  Eigen::VectorXd cs = Eigen::VectorXd::Zero(m), sn = Eigen::VectorXd::Zero(m);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(m + 1);
  g[0] = beta;
  V.col(0) = b / beta;
  int k = 0;
  for (; k < m; ++k) {
    Z.push_back(P(V.col(k).eval()));
    Eigen::VectorXd w = A(Z.back());
    for (int i = 0; i <= k; ++i) {
      H(i, k) = w.dot(V.col(i));
      w -= H(i, k) * V.col(i);
    }
    const double h_next = w.norm();
    if (!std::isfinite(h_next)) return out;
    H(k + 1, k) = h_next;
    if (h_next > 0) V.col(k + 1) = w / h_next;
    for (int i = 0; i < k; ++i) {  // earlier rotations on the new column
      const double t = cs[i] * H(i, k) + sn[i] * H(i + 1, k);
      H(i + 1, k) = -sn[i] * H(i, k) + cs[i] * H(i + 1, k);
      H(i, k) = t;
    }
    const double r = std::hypot(H(k, k), H(k + 1, k));
    if (!(r > 0)) break;
    cs[k] = H(k, k) / r;
    sn[k] = H(k + 1, k) / r;
    H(k, k) = r;
    H(k + 1, k) = 0;
    g[k + 1] = -sn[k] * g[k];
    g[k] = cs[k] * g[k];
    out.relative_residual = std::abs(g[k + 1]) / beta;
    if (out.relative_residual <= rtol || h_next == 0) {  // (0: the exact solution)
      ++k;
      out.converged = true;
      break;
    }
  }
  out.iterations = k;
  if (k == 0) return out;
  const Eigen::VectorXd y =
      H.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(g.head(k));
  for (int i = 0; i < k; ++i) x += y[i] * Z[i];
  return out;
}

}  // namespace groove::detail
