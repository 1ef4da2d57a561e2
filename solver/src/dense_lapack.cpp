#include "dense_lapack.hpp"

#include <dlfcn.h>

#include <limits>

extern "C" {
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dgetrs_(const char* trans, const int* n, const int* nrhs, const double* a, const int* lda,
             const int* ipiv, double* b, const int* ldb, int* info, std::size_t trans_len);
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

void DenseLU::compute(const Eigen::MatrixXd& A) {
  singleThreadedBlas();
  lu_ = A;
  const int n = int(A.rows());
  piv_.assign(n, 0);
  int info = 0;
  if (n > 0) dgetrf_(&n, &n, lu_.data(), &n, piv_.data(), &info);
  singular_ = info != 0;
}

Eigen::VectorXd DenseLU::solve(const Eigen::VectorXd& b) const {
  const int n = int(lu_.rows()), one = 1;
  if (singular_) return Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
  Eigen::VectorXd x = b;
  int info = 0;
  if (n > 0) dgetrs_("N", &n, &one, lu_.data(), &n, piv_.data(), x.data(), &n, &info, 1);
  return x;
}

}  // namespace groove::detail
