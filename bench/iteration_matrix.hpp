#pragma once
// The implicit integrator's iteration matrix A = M + d C + d^2 K of a block at a
// step typical of sticking phases, d = 0.05 eta_t / E1 (shared by the benchmarks).
#include <Eigen/SparseCore>

#include "groove/solver/block.hpp"

inline Eigen::SparseMatrix<double> iterationMatrix(const groove::BlockModel& b) {
  const auto& mat = b.bulk().material();
  const double d = 0.05 * mat.etaT() / mat.E1();
  const int n = b.numDofs();
  Eigen::SparseMatrix<double> M(n, n);
  for (int i = 0; i < n; ++i) M.insert(i, i) = b.mass()[i];
  return M + d * b.bulk().viscosity() + d * d * b.bulk().stiffness();
}
