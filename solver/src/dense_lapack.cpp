#include "dense_lapack.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <limits>
#include <utility>

extern "C" {
void sgetrf_(const int* m, const int* n, float* a, const int* lda, int* ipiv, int* info);
void slaswp_(const int* n, float* a, const int* lda, const int* k1, const int* k2, const int* ipiv,
             const int* incx);
void strsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m,
            const int* n, const float* alpha, const float* a, const int* lda, float* b, const int* ldb,
            std::size_t, std::size_t, std::size_t, std::size_t);
void sgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
            const float* alpha, const float* a, const int* lda, const float* b, const int* ldb,
            const float* beta, float* c, const int* ldc, std::size_t, std::size_t);
void sgetrs_(const char* trans, const int* n, const int* nrhs, const float* a, const int* lda,
             const int* ipiv, float* b, const int* ldb, int* info, std::size_t trans_len);
void dgemv_(const char* trans, const int* m, const int* n, const double* alpha, const double* a,
            const int* lda, const double* x, const int* incx, const double* beta, double* y,
            const int* incy, std::size_t trans_len);
void dsymv_(const char* uplo, const int* n, const double* alpha, const double* a, const int* lda,
            const double* x, const int* incx, const double* beta, double* y, const int* incy,
            std::size_t uplo_len);
void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
            const double* alpha, const double* a, const int* lda, const double* b, const int* ldb,
            const double* beta, double* c, const int* ldc, std::size_t, std::size_t);
void dgeqrf_(const int* m, const int* n, double* a, const int* lda, double* tau, double* work,
             const int* lwork, int* info);
void dorgqr_(const int* m, const int* n, const int* k, double* a, const int* lda, const double* tau,
             double* work, const int* lwork, int* info);
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void sgemv_(const char* trans, const int* m, const int* n, const float* alpha, const float* a,
            const int* lda, const float* x, const int* incx, const float* beta, float* y,
            const int* incy, std::size_t trans_len);
void dgetrs_(const char* trans, const int* n, const int* nrhs, const double* a, const int* lda,
             const int* ipiv, double* b, const int* ldb, int* info, std::size_t trans_len);
void dsyrk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* beta, double* c, const int* ldc,
            std::size_t uplo_len, std::size_t trans_len);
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

void symv(const Eigen::MatrixXd& A, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  const int n = int(A.rows()), one = 1;
  y.resize(n);
  if (n == 0) return;
  singleThreadedBlas();
  const double alpha = 1.0, beta = 0.0;
  dsymv_("L", &n, &alpha, A.data(), &n, x.data(), &one, &beta, y.data(), &one, 1);
}

// S = L L^T by block columns: the columns j0 .. j0 + b - 1 of S on and below the
// diagonal are one product of L's rows from j0 on with L's rows j0 .. j0 + b - 1,
// over the columns up to j0 + b, past which those rows of a lower triangle are zero:
// a third of the flops of a rank update that does not know L is triangular. The cut
// is by size only and each block column one single-threaded BLAS call, so any
// thread count gives the same digits.
Eigen::MatrixXd triangularGram(const Eigen::MatrixXd& L) {
  constexpr int kGramBlock = 256, kParallel = 512;
  const int n = int(L.rows());
  Eigen::MatrixXd S(n, n);
  if (n == 0) return S;
  singleThreadedBlas();
  const int blocks = (n + kGramBlock - 1) / kGramBlock;
  std::vector<std::pair<double, int>> tasks;  // (flops, j0), the costliest first
  for (int j = 0; j < blocks; ++j) {
    const int j0 = j * kGramBlock;
    tasks.emplace_back(double(n - j0) * std::min(j0 + kGramBlock, n), j0);
  }
  std::stable_sort(tasks.begin(), tasks.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  const unsigned csr = callerMode();
  const double one = 1.0, zero = 0.0;
#pragma omp parallel for schedule(dynamic, 1) if (n >= kParallel)
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const CallerMode mode(csr);
    const int j0 = tasks[t].second, bj = std::min(kGramBlock, n - j0), k = j0 + bj, m = n - j0;
    double* Sj = S.data() + j0 + std::size_t(j0) * n;
    dgemm_("N", "T", &m, &bj, &k, &one, L.data() + j0, &n, L.data() + j0, &n, &zero, Sj, &n, 1, 1);
    for (int c = 0; c < bj; ++c)  // the upper triangle from the lower (strictly above the block)
      for (int r = c + 1; r < m; ++r) S(j0 + c, j0 + r) = S(j0 + r, j0 + c);
  }
  return S;
}

void DenseLU::compute(const Eigen::MatrixXd& A) {
  lu_ = A.cast<float>();
  factorize();
}

void DenseLU::factorize() {
  singleThreadedBlas();
  const int n = int(lu_.rows()), one = 1;
  constexpr int kPanel = 64;
  const float plus = 1.0f, minus = -1.0f;
  piv_.assign(n, 0);
  int info = 0;
  float* A = lu_.data();
  FlushDenormals ftz;
  for (int j = 0; j < n; j += kPanel) {
    const int jb = std::min(kPanel, n - j), m = n - j, k1 = j + 1, k2 = j + jb;
    int panel_info = 0;
    sgetrf_(&m, &jb, A + j + std::size_t(j) * n, &n, piv_.data() + j, &panel_info);
    if (panel_info > 0 && info == 0) info = panel_info + j;
    for (int i = j; i < k2; ++i) piv_[i] += j;  // global, 1-based rows
    if (j > 0) slaswp_(&j, A, &n, &k1, &k2, piv_.data(), &one);
    // Columns c .. c + w - 1 right of the panel: the panel's row swaps, U_12 = L_11^-1 A_12,
    // A_22 -= L_21 U_12.
    auto update = [&](int c, int w) {
      if (w <= 0) return;
      float* Ac = A + std::size_t(c) * n;
      slaswp_(&w, Ac, &n, &k1, &k2, piv_.data(), &one);
      strsm_("L", "L", "N", "U", &jb, &w, &plus, A + j + std::size_t(j) * n, &n, Ac + j, &n, 1, 1, 1, 1);
      const int below = m - jb;
      if (below > 0)
        sgemm_("N", "N", &below, &w, &jb, &minus, A + k2 + std::size_t(j) * n, &n, Ac + j, &n, &plus,
               Ac + k2, &n, 1, 1);
    };
    // Side by side only where each half is worth a thread's wake-up (measured: with
    // halves from 128 columns on, the default mesh's LU refreshes, a few hundred rows,
    // took 4.2 s of a run on 2 threads against 3.4 s on 1).
    const int c0 = k2, nc = n - c0;
    if (nc < 512) {
      update(c0, nc);
    } else {
      const int half = nc / 2 / 16 * 16;  // a multiple of the vector width
      sideBySide([&] { update(c0, half); }, [&] { update(c0 + half, nc - half); });
    }
  }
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

namespace groove::detail {

namespace {
void xgemm(const char* ta, const char* tb, const int* m, const int* n, const int* k, const double* alpha,
           const double* a, const int* lda, const double* b, const int* ldb, const double* beta, double* c,
           const int* ldc) {
  dgemm_(ta, tb, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc, 1, 1);
}
void xgemm(const char* ta, const char* tb, const int* m, const int* n, const int* k, const float* alpha,
           const float* a, const int* lda, const float* b, const int* ldb, const float* beta, float* c,
           const int* ldc) {
  sgemm_(ta, tb, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc, 1, 1);
}
void xgemv(const char* t, const int* m, const int* n, const double* alpha, const double* a, const int* lda,
           const double* x, const int* incx, const double* beta, double* y, const int* incy) {
  dgemv_(t, m, n, alpha, a, lda, x, incx, beta, y, incy, 1);
}
void xgemv(const char* t, const int* m, const int* n, const float* alpha, const float* a, const int* lda,
           const float* x, const int* incx, const float* beta, float* y, const int* incy) {
  sgemv_(t, m, n, alpha, a, lda, x, incx, beta, y, incy, 1);
}
void xgetrf(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info) {
  dgetrf_(m, n, a, lda, ipiv, info);
}
void xgetrf(const int* m, const int* n, float* a, const int* lda, int* ipiv, int* info) {
  sgetrf_(m, n, a, lda, ipiv, info);
}
void xgetrs(const int* n, const int* nrhs, const double* a, const int* lda, const int* ipiv, double* b,
            const int* ldb, int* info) {
  dgetrs_("N", n, nrhs, a, lda, ipiv, b, ldb, info, 1);
}
void xgetrs(const int* n, const int* nrhs, const float* a, const int* lda, const int* ipiv, float* b,
            const int* ldb, int* info) {
  sgetrs_("N", n, nrhs, a, lda, ipiv, b, ldb, info, 1);
}

template <class T, class M>
void gemmT(bool ta, bool tb, T alpha, const Eigen::Ref<const M>& A, const Eigen::Ref<const M>& B, T beta,
           Eigen::Ref<M> C) {
  const int m = int(C.rows()), n = int(C.cols()), k = int(ta ? A.rows() : A.cols());
  if (m == 0 || n == 0) return;
  if (k == 0) {
    if (beta == 0) C.setZero(); else C *= beta;
    return;
  }
  singleThreadedBlas();
  const int lda = int(A.outerStride()), ldb = int(B.outerStride()), ldc = int(C.outerStride());
  if (n == 1 && !tb) {  // a matrix-vector product: ?gemv, no level-3 work buffer (and its lock)
    const int one = 1, ar = int(A.rows()), ac = int(A.cols());
    xgemv(ta ? "T" : "N", &ar, &ac, &alpha, A.data(), &lda, B.data(), &one, &beta, C.data(), &one);
    return;
  }
  xgemm(ta ? "T" : "N", tb ? "T" : "N", &m, &n, &k, &alpha, A.data(), &lda, B.data(), &ldb, &beta, C.data(), &ldc);
}
}  // namespace

void gemm(bool ta, bool tb, double alpha, const Eigen::Ref<const Eigen::MatrixXd>& A,
          const Eigen::Ref<const Eigen::MatrixXd>& B, double beta, Eigen::Ref<Eigen::MatrixXd> C) {
  gemmT<double, Eigen::MatrixXd>(ta, tb, alpha, A, B, beta, C);
}

void gemm(bool ta, bool tb, float alpha, const Eigen::Ref<const Eigen::MatrixXf>& A,
          const Eigen::Ref<const Eigen::MatrixXf>& B, float beta, Eigen::Ref<Eigen::MatrixXf> C) {
  gemmT<float, Eigen::MatrixXf>(ta, tb, alpha, A, B, beta, C);
}

void thinQR(const Eigen::MatrixXd& Y, Eigen::MatrixXd& Q, Eigen::MatrixXd* R) {
  const int m = int(Y.rows()), n = int(Y.cols());
  Q = Y;
  if (R) R->setZero(n, n);
  if (m == 0 || n == 0) return;
  singleThreadedBlas();
  std::vector<double> tau(n);
  int info = 0, lwork = -1;
  double query = 0;
  dgeqrf_(&m, &n, Q.data(), &m, tau.data(), &query, &lwork, &info);
  lwork = std::max(int(query), n);
  std::vector<double> work(lwork);
  dgeqrf_(&m, &n, Q.data(), &m, tau.data(), work.data(), &lwork, &info);
  if (R) *R = Q.topRows(n).triangularView<Eigen::Upper>();
  lwork = -1;
  dorgqr_(&m, &n, &n, Q.data(), &m, tau.data(), &query, &lwork, &info);
  lwork = std::max(int(query), n);
  work.resize(lwork);
  dorgqr_(&m, &n, &n, Q.data(), &m, tau.data(), work.data(), &lwork, &info);
}

template <class T>
void PivotedLU<T>::compute(Matrix A) {
  lu_ = std::move(A);
  const int n = int(lu_.rows());
  piv_.resize(n);
  singular_ = false;
  if (n == 0) return;
  singleThreadedBlas();
  int info = 0;
  xgetrf(&n, &n, lu_.data(), &n, piv_.data(), &info);
  singular_ = info != 0;
}

template <class T>
void PivotedLU<T>::solveInPlace(Eigen::Ref<Matrix> B) const {
  const int n = int(lu_.rows()), nrhs = int(B.cols()), ldb = int(B.outerStride());
  if (n == 0 || nrhs == 0) return;
  if (singular_) {
    B.setConstant(std::numeric_limits<T>::quiet_NaN());
    return;
  }
  int info = 0;
  xgetrs(&n, &nrhs, lu_.data(), &n, piv_.data(), B.data(), &ldb, &info);
}

template class PivotedLU<float>;
template class PivotedLU<double>;

}  // namespace groove::detail
