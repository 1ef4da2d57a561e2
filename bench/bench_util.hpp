#pragma once
// Shared by the benchmarks: the median wall time of repeated calls, a block of a
// sparse matrix by index maps, the mesh divisions asked for.
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <functional>
#include <vector>

/// Median wall seconds of `reps` calls of f.
inline double seconds(const std::function<void()>& f, int reps = 3) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

/// The block of A with rows and columns mapped by rmap and cmap (-1: left out).
inline Eigen::SparseMatrix<double> sub(const Eigen::SparseMatrix<double>& A, const std::vector<int>& rmap, int nr,
                                       const std::vector<int>& cmap, int nc) {
  std::vector<Eigen::Triplet<double>> t;
  for (int c = 0; c < A.outerSize(); ++c) {
    if (cmap[c] < 0) continue;
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it)
      if (rmap[it.row()] >= 0) t.emplace_back(rmap[it.row()], cmap[c], it.value());
  }
  Eigen::SparseMatrix<double> B(nr, nc);
  B.setFromTriplets(t.begin(), t.end());
  return B;
}

/// The mesh divisions H/dx named on the command line, or `fallback`.
inline std::vector<int> divisions(int argc, char** argv, std::vector<int> fallback) {
  std::vector<int> divs;
  for (int i = 1; i < argc; ++i) divs.push_back(std::atoi(argv[i]));
  return divs.empty() ? fallback : divs;
}
