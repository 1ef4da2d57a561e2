#include "dense_lapack.hpp"

#include <dlfcn.h>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include <limits>

extern "C" {
void sgetrf_(const int* m, const int* n, float* a, const int* lda, int* ipiv, int* info);
void sgetrs_(const char* trans, const int* n, const int* nrhs, const float* a, const int* lda,
             const int* ipiv, float* b, const int* ldb, int* info, std::size_t trans_len);
void dgemv_(const char* trans, const int* m, const int* n, const double* alpha, const double* a,
            const int* lda, const double* x, const int* incx, const double* beta, double* y,
            const int* incy, std::size_t trans_len);
}

namespace groove::detail {

void singleThreadedBlas() {
  static const bool once = [] {
    using SetThreads = void (*)(int);
    if (auto f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(1);
    return true;
  }();
  (void)once;
}

void gemv(const Eigen::MatrixXd& A, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  const int m = int(A.rows()), n = int(A.cols()), one = 1;
  y.resize(m);
  if (m == 0) return;
  if (n == 0) { y.setZero(); return; }
  singleThreadedBlas();
  const double alpha = 1.0, beta = 0.0;
  dgemv_("N", &m, &n, &alpha, A.data(), &m, x.data(), &one, &beta, y.data(), &one, 1);
}

namespace {
// Flush-to-zero and denormals-are-zero while a float kernel runs: the face
// Jacobian's far entries (the Schur complement's decay) fall below float's normal
// range, and denormal arithmetic is slower by orders of magnitude (measured: the
// float LU slower than the double one until this was set). Values that small are
// zeros for a chord Jacobian.
#if defined(__SSE__)
struct FlushDenormals {
  unsigned saved = _mm_getcsr();
  FlushDenormals() { _mm_setcsr(saved | 0x8040); }  // FTZ | DAZ
  ~FlushDenormals() { _mm_setcsr(saved); }
};
#else
struct FlushDenormals {};  // elsewhere only slower, not different in what it converges to
#endif
}  // namespace

void DenseLU::compute(const Eigen::MatrixXd& A) {
  singleThreadedBlas();
  lu_ = A.cast<float>();
  const int n = int(A.rows());
  piv_.assign(n, 0);
  int info = 0;
  FlushDenormals ftz;
  if (n > 0) sgetrf_(&n, &n, lu_.data(), &n, piv_.data(), &info);
  singular_ = info != 0 || !lu_.allFinite();
}

Eigen::VectorXd DenseLU::solve(const Eigen::VectorXd& b) const {
  const int n = int(lu_.rows()), one = 1;
  if (singular_) return Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
  Eigen::VectorXf x = b.cast<float>();
  int info = 0;
  FlushDenormals ftz;
  if (n > 0) sgetrs_("N", &n, &one, lu_.data(), &n, piv_.data(), x.data(), &n, &info, 1);
  return x.cast<double>();
}

}  // namespace groove::detail
