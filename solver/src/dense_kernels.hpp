#pragma once
// The triangular solves of the supernodal sweeps (schur_factor.cpp), in the caller's
// thread with no shared state. OpenBLAS's trsv takes a work buffer from one
// process-wide pool under a mutex on every call, and a sweep makes one call per
// supernode, thousands per step: two runs side by side in one process handed that
// mutex back and forth (seen with gdb and perf: a uniform H/8 pair took 34.4 s side
// by side against 42.4 s one after the other; with these kernels 31.6 s against
// 42.9 s, and as two processes 29.9 s). Written
// out, with `omp simd` for the vector units and one clone per instruction set (the
// loader picks the one the CPU has); as fast as OpenBLAS's on one thread. Summation
// orders depend on the vector width, never on the thread count.
#include <cstddef>

namespace groove::detail::kernels {

namespace impl {
template <class T>
[[gnu::always_inline]] inline void lowerSolve(int n, const T* a, int lda, T* x) {
  for (int j = 0; j < n; ++j) {
    const T* col = a + std::size_t(j) * lda;
    const T xj = x[j] /= col[j];
#pragma omp simd
    for (int i = j + 1; i < n; ++i) x[i] -= col[i] * xj;
  }
}
template <class T>
[[gnu::always_inline]] inline void lowerTransposedSolve(int n, const T* a, int lda, T* x) {
  for (int j = n - 1; j >= 0; --j) {
    const T* col = a + std::size_t(j) * lda;
    T s = 0;
#pragma omp simd reduction(+ : s)
    for (int i = j + 1; i < n; ++i) s += col[i] * x[i];
    x[j] = (x[j] - s) / col[j];
  }
}
}  // namespace impl

#define GROOVE_KERNEL [[gnu::target_clones("arch=haswell", "default")]] inline

/// x <- L^-1 x for the n x n lower triangle of a (column-major, leading dimension lda).
GROOVE_KERNEL void lowerSolve(int n, const float* a, int lda, float* x) { impl::lowerSolve(n, a, lda, x); }
GROOVE_KERNEL void lowerSolve(int n, const double* a, int lda, double* x) { impl::lowerSolve(n, a, lda, x); }
/// x <- L^-T x.
GROOVE_KERNEL void lowerTransposedSolve(int n, const float* a, int lda, float* x) {
  impl::lowerTransposedSolve(n, a, lda, x);
}
GROOVE_KERNEL void lowerTransposedSolve(int n, const double* a, int lda, double* x) {
  impl::lowerTransposedSolve(n, a, lda, x);
}

#undef GROOVE_KERNEL

}  // namespace groove::detail::kernels
