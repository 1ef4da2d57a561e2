// Benchmark: the Schur complement from the trailing block of its factor, S = L L^T,
// at the face sizes n_t of the z-graded half model (H/24 3,686, H/32 6,450, H/48
// 14,500): a rank update that ignores L's triangle (dsyrk over all n_t columns,
// then the upper triangle copied) against triangularGram (blocks, a third of the flops), on 1 and on 2 threads, in
// one process (medians of 3; digits compared between the thread counts).
//   OMP_THREAD_LIMIT=2 ./build/bench/gram_benchmark [n_t ...]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <vector>

#include "../solver/src/dense_lapack.hpp"
#include "bench_util.hpp"

extern "C" void dsyrk_(const char*, const char*, const int*, const int*, const double*, const double*, const int*,
                       const double*, double*, const int*, std::size_t, std::size_t);

namespace {
double median3(const std::function<void()>& f) {
  std::vector<double> t;
  for (int r = 0; r < 3; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[1];
}
}  // namespace

int main(int argc, char** argv) {
  const std::vector<int> sizes = divisions(argc, argv, {3686, 6450});
  std::printf("seconds, medians of 3 | %6s %10s %12s %12s %9s %9s %s\n", "n_t", "dsyrk", "tri 1 thr", "tri 2 thr",
              "syrk/tri1", "tri1/tri2", "digits 1 vs 2");
  for (int n : sizes) {
    Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = j; i < n; ++i) L(i, j) = std::sin(0.7 * i + 1.3 * j) + (i == j ? 2.0 : 0.0);
    groove::detail::singleThreadedBlas();
    Eigen::MatrixXd S0, S1, S2;
    const double one = 1.0, zero = 0.0;
    const double t_syrk = median3([&] {  // as the Schur factor made S before triangularGram
      S0 = Eigen::MatrixXd::Zero(n, n);
      dsyrk_("L", "N", &n, &n, &one, L.data(), &n, &zero, S0.data(), &n, 1, 1);
      for (int j = 0; j < n; ++j)
        for (int i = j + 1; i < n; ++i) S0(j, i) = S0(i, j);
    });
    omp_set_num_threads(1);
    const double t1 = median3([&] { S1 = groove::detail::triangularGram(L); });
    omp_set_num_threads(2);
    const double t2 = median3([&] { S2 = groove::detail::triangularGram(L); });
    const double diff = (S1 - S0).norm() / S1.norm();
    std::printf("                       | %6d %10.3f %12.3f %12.3f %9.2f %9.2f %s (against dsyrk %.1e)\n", n, t_syrk,
                t1, t2, t_syrk / t1, t1 / t2, S1 == S2 ? "same" : "DIFFERENT", diff);
  }
}
