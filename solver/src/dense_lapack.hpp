#pragma once
// Dense kernels of the implicit integrator's contact-face Newton through LAPACK /
// BLAS (OpenBLAS on Debian, install-deps): its kernels are chosen at run time for
// the CPU (AVX-512 where there is one), while Eigen's are compiled for baseline
// x86-64 (SSE2). Private to solver/src.
#include <Eigen/Dense>
#include <vector>

namespace groove::detail {

// Pins OpenBLAS to one thread (once per process): its dense kernels split their
// work by the thread count, which changes the rounding; one thread makes every run
// reproducible for any OMP_NUM_THREADS.
void singleThreadedBlas();

// y = A x (dgemv).
void gemv(const Eigen::MatrixXd& A, const Eigen::VectorXd& x, Eigen::VectorXd& y);

// LU with partial pivoting in single precision (sgetrf / sgetrs), for the face
// Newton's chord iteration: the LU only maps residuals to corrections, the residual
// is evaluated in double, so the iterates converge to the same tolerance; a float
// LU is twice as fast (measured, n = 300: 0.51 against 0.99 ms), and the chord
// LU is mostly stale anyway. An exactly singular matrix is kept: its solves return
// NaN, which the Newton treats as a failed stage.
class DenseLU {
 public:
  void compute(const Eigen::MatrixXd& A);
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;

 private:
  Eigen::MatrixXf lu_;
  std::vector<int> piv_;
  bool singular_ = false;
};

}  // namespace groove::detail
