#pragma once
// Sparse helpers (internal): restricting a matrix to a subset of its rows and
// columns, and products with symmetric matrices.
#include <Eigen/SparseCore>
#include <algorithm>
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

/// A x for a symmetric A as A^T x: a gather along each stored column with one store
/// per row, where the column-major A x scatters a store per entry.
inline Eigen::VectorXd symmetricProduct(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& x) {
  return A.transpose() * x;
}

/// Whether two compressed matrices store the same pattern.
inline bool samePattern(const Eigen::SparseMatrix<double>& A, const Eigen::SparseMatrix<double>& B) {
  return A.isCompressed() && B.isCompressed() && A.outerSize() == B.outerSize() &&
         A.nonZeros() == B.nonZeros() &&
         std::equal(A.outerIndexPtr(), A.outerIndexPtr() + A.outerSize() + 1, B.outerIndexPtr()) &&
         std::equal(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros(), B.innerIndexPtr());
}

/// A x and B x for symmetric A, B of the same compressed pattern, in one pass over it
/// (column j is row j), with two partial sums per row: one chain of dependent
/// additions was what the product cost. Rows are shared out among the OpenMP
/// threads (from 4,096 rows; H/8's 4,133: 0.122 -> 0.055 ms on 2); each is summed by
/// one of them in the same order for any thread count.
inline void symmetricProducts(const Eigen::SparseMatrix<double>& A, const Eigen::SparseMatrix<double>& B,
                              const Eigen::VectorXd& x, Eigen::VectorXd& Ax, Eigen::VectorXd& Bx) {
  const int n = int(A.outerSize());
  const int *outer = A.outerIndexPtr(), *inner = A.innerIndexPtr();
  const double *av = A.valuePtr(), *bv = B.valuePtr();
  Ax.resize(n);
  Bx.resize(n);
#pragma omp parallel for schedule(static) if (n > 4096)
  for (int j = 0; j < n; ++j) {
    double a0 = 0, a1 = 0, b0 = 0, b1 = 0;
    int p = outer[j];
    for (; p + 1 < outer[j + 1]; p += 2) {
      const double x0 = x[inner[p]], x1 = x[inner[p + 1]];
      a0 += av[p] * x0;
      b0 += bv[p] * x0;
      a1 += av[p + 1] * x1;
      b1 += bv[p + 1] * x1;
    }
    if (p < outer[j + 1]) {
      const double x0 = x[inner[p]];
      a0 += av[p] * x0;
      b0 += bv[p] * x0;
    }
    Ax[j] = a0 + a1;
    Bx[j] = b0 + b1;
  }
}

}  // namespace groove::detail
