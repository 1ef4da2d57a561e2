#pragma once
// The implicit integrator's iteration matrix A = M + d C + d^2 K of a block at a
// step typical of sticking phases, d = 0.05 eta_t / E1 (shared by the benchmarks).
#include <Eigen/SparseCore>
#include <vector>

#include "groove/solver/block.hpp"

inline Eigen::SparseMatrix<double> iterationMatrix(const groove::BlockModel& b) {
  const auto& mat = b.bulk().material();
  const double d = 0.05 * mat.etaT() / mat.E1();
  const int n = b.numDofs();
  Eigen::SparseMatrix<double> M(n, n);
  for (int i = 0; i < n; ++i) M.insert(i, i) = b.mass()[i];
  return M + d * b.bulk().viscosity() + d * d * b.bulk().stiffness();
}

/// The free dofs in the integrator's order: the bulk (off the contact face) first,
/// numbered 0 .. nb - 1, then the contact nodes' free dofs, nb .. nb + nt - 1; known
/// dofs -1.
inline std::vector<int> faceLastOrder(const groove::BlockModel& b, int& nb, int& nt) {
  const int n = b.numDofs();
  std::vector<char> face(n, 0);
  for (int node : b.contact().nodes)
    for (int k = 0; k < 3; ++k) face[3 * node + k] = 1;
  std::vector<int> map(n, -1);
  nb = nt = 0;
  for (int i = 0; i < n; ++i)
    if (b.constraintMask()[i] == groove::DofConstraint::Free && !face[i]) map[i] = nb++;
  for (int i = 0; i < n; ++i)
    if (b.constraintMask()[i] == groove::DofConstraint::Free && face[i]) map[i] = nb + nt++;
  return map;
}
