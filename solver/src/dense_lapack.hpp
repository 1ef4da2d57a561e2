#pragma once
// Dense kernels of the implicit integrator's contact-face Newton through LAPACK /
// BLAS (OpenBLAS on Debian, install-deps): its kernels are chosen at run time for
// the CPU (AVX-512 where there is one), while Eigen's are compiled for baseline
// x86-64 (SSE2). Private to solver/src.
#include <Eigen/Dense>
#include <vector>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

namespace groove::detail {

// Pins OpenBLAS to one thread (once per process): its dense kernels split their
// work by the thread count, which changes the rounding; one thread makes every run
// reproducible for any OMP_NUM_THREADS.
void singleThreadedBlas();

// y = A x (dgemv).
void gemv(const Eigen::MatrixXd& A, const Eigen::VectorXd& x, Eigen::VectorXd& y);

// y = A x for a symmetric A from its lower triangle (dsymv): half the memory traffic
// of gemv, which is what a matrix-vector product of this size costs.
void symv(const Eigen::MatrixXd& A, const Eigen::VectorXd& x, Eigen::VectorXd& y);

// L L^T, both triangles (dsyrk): the Schur complement from its factor, where
// Eigen's rank update (SSE2) was a fifth of a large mesh's start-up.
Eigen::MatrixXd gram(const Eigen::MatrixXd& L);

// Flush-to-zero and denormals-are-zero while a float kernel runs: the face
// Jacobian's far entries (the Schur complement's decay) and the far fill of the
// sparse factor fall below float's normal range, and denormal arithmetic is slower
// by orders of magnitude (measured: the float LU slower than the double one until
// this was set). Values that small are zeros at float precision anyway.
#if defined(__SSE__)
struct FlushDenormals {
  unsigned saved = _mm_getcsr();
  FlushDenormals() { _mm_setcsr(saved | 0x8040); }  // FTZ | DAZ
  ~FlushDenormals() { _mm_setcsr(saved); }
};
#else
struct FlushDenormals {};  // elsewhere only slower, not different in what it converges to
#endif

// LU with partial pivoting in single precision (sgetrf / sgetrs), for the face
// Newton's chord iteration: the LU only maps residuals to corrections, the residual
// is evaluated in double, so the iterates converge to the same tolerance; a float
// LU is twice as fast (measured, n = 300: 0.51 against 0.99 ms), and the chord
// LU is mostly stale anyway. An exactly singular matrix is kept: its solves return
// NaN, which the Newton treats as a failed stage.
class DenseLU {
 public:
  void compute(const Eigen::MatrixXd& A);
  /// Or: assemble the matrix into this storage (float), then factorize().
  Eigen::MatrixXf& matrix() { return lu_; }
  void factorize();
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;

 private:
  Eigen::MatrixXf lu_;
  std::vector<int> piv_;
  bool singular_ = false;
};

}  // namespace groove::detail
