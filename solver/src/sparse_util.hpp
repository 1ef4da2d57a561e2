#pragma once
// Restricting a sparse matrix to a subset of its rows and columns (internal).
#include <Eigen/SparseCore>
#include <vector>

namespace groove::detail {

/// A(rows, cols) where row_map / col_map give each dof's index in the block or -1.
inline Eigen::SparseMatrix<double> submatrix(const Eigen::SparseMatrix<double>& A,
                                             const std::vector<int>& row_map, int nrows,
                                             const std::vector<int>& col_map, int ncols) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(A.nonZeros());
  for (int c = 0; c < A.outerSize(); ++c) {
    if (col_map[c] < 0) continue;
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it)
      if (row_map[it.row()] >= 0) t.emplace_back(row_map[it.row()], col_map[c], it.value());
  }
  Eigen::SparseMatrix<double> B(nrows, ncols);
  B.setFromTriplets(t.begin(), t.end());
  return B;
}

}  // namespace groove::detail
