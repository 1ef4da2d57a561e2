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

// L L^T, both triangles, for a lower-triangular L: the Schur complement from its
// factor. Through BLAS (Eigen's rank update, SSE2, was a fifth of a large mesh's
// start-up), a third of a rank update's flops, shared among threads with the same
// digits on any thread count.
Eigen::MatrixXd triangularGram(const Eigen::MatrixXd& L);

// C = alpha op(A) op(B) + beta C (dgemm, sgemm; dgemv, sgemv for one column),
// op = transpose where `ta` / `tb`.
void gemm(bool ta, bool tb, double alpha, const Eigen::Ref<const Eigen::MatrixXd>& A,
          const Eigen::Ref<const Eigen::MatrixXd>& B, double beta, Eigen::Ref<Eigen::MatrixXd> C);
void gemm(bool ta, bool tb, float alpha, const Eigen::Ref<const Eigen::MatrixXf>& A,
          const Eigen::Ref<const Eigen::MatrixXf>& B, float beta, Eigen::Ref<Eigen::MatrixXf> C);

// Y = Q R for a tall Y (rows >= cols): Q with orthonormal columns, R upper
// triangular (dgeqrf, dorgqr).
void thinQR(const Eigen::MatrixXd& Y, Eigen::MatrixXd& Q, Eigen::MatrixXd* R = nullptr);

// LU with partial pivoting (?getrf / ?getrs, T = float or double) for many
// right-hand sides at once; an exactly singular matrix gives NaN solves.
template <class T>
class PivotedLU {
 public:
  using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  void compute(Matrix A);
  /// B := A^-1 B
  void solveInPlace(Eigen::Ref<Matrix> B) const;
  Eigen::Index size() const { return lu_.size(); }

 private:
  Matrix lu_;
  std::vector<int> piv_;
  bool singular_ = false;
};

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

// A worker thread in its caller's floating-point mode for its lifetime: MXCSR,
// FTZ/DAZ included, is per thread, and a worker without the caller's flush mode
// would round otherwise. `csr` is the caller's callerMode().
#if defined(__SSE__)
inline unsigned callerMode() { return _mm_getcsr(); }
struct CallerMode {
  unsigned saved = _mm_getcsr();
  explicit CallerMode(unsigned csr) { _mm_setcsr(csr); }
  ~CallerMode() { _mm_setcsr(saved); }
};
#else
inline unsigned callerMode() { return 0; }
struct CallerMode {
  explicit CallerMode(unsigned) {}
};
#endif

// Runs a() and b() side by side (OpenMP sections; one after the other on one
// thread), each in the caller's floating-point mode. The work is cut in two by the
// caller, never by the thread count, so any thread count gives the same digits.
template <class A, class B>
void sideBySide(A&& a, B&& b) {
  const unsigned csr = callerMode();
  auto in = [csr](auto&& f) {
    const CallerMode mode(csr);
    f();
  };
#pragma omp parallel sections
  {
#pragma omp section
    in(a);
#pragma omp section
    in(b);
  }
}

// sideBySide where the work is large enough to pay a thread's wake-up, else a() then
// b() on this thread (the same order as sideBySide on one thread: the same digits).
template <class A, class B>
void sideBySideIf(bool large, A&& a, B&& b) {
  if (large) {
    sideBySide(a, b);
  } else {
    a();
    b();
  }
}

// LU with partial pivoting in single precision (sgetrf / sgetrs), for the face
// Newton's chord iteration: the LU only maps residuals to corrections, the residual
// is evaluated in double, so the iterates converge to the same tolerance; a float
// LU is twice as fast (measured, n = 300: 0.51 against 0.99 ms), and the chord
// LU is mostly stale anyway. Blocked by panels of 64 columns (LAPACK's right-looking
// algorithm) so that each panel's update of the columns to its right, where 512 or
// more, is cut in two halves, run side by side. An exactly singular matrix is kept:
// its solves return NaN, which the Newton treats as a failed stage.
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
