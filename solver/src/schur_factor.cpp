#include "groove/solver/schur_factor.hpp"

#include <cholmod.h>

#include <stdexcept>
#include <vector>

#include "cholmod_ordering.hpp"
#include "dense_kernels.hpp"
#include "dense_lapack.hpp"

namespace groove::detail {

struct SchurFactor::Impl {
  cholmod_common c;
  cholmod_factor* L = nullptr;
  std::vector<int> perm;  // factored row k is the original dof perm[k]
  // The leading supernodes' values in single precision (setSinglePrecision): a
  // single-precision factor keeps only these, its double values having served S.
  std::vector<float> xf;
  // The values the solves read: every leading supernode's, and of one that straddles
  // the boundary only its leading columns (the first nsrow x nc of its column-major
  // block; the rest is L_tt).
  long leadingValues(int nb) const {
    const int* super = static_cast<const int*>(L->super);
    const int* px = static_cast<const int*>(L->px);
    const int* pi = static_cast<const int*>(L->pi);
    std::size_t k = 0;
    while (k + 1 < L->nsuper && super[k + 1] <= nb) ++k;
    if (super[k] >= nb) return px[k];
    const long nc = std::min(super[k + 1], nb) - super[k], nsrow = pi[k + 1] - pi[k];
    return px[k] + nsrow * nc;
  }
  bool dropped = false;  // the double values freed
  void dropDoubleValues() {
    dropped = true;
    L->x = cholmod_free(L->xsize, sizeof(double), L->x, &c);
    L->xsize = 0;
    L->xtype = CHOLMOD_PATTERN;
  }
  Impl() {
    singleThreadedBlas();
    cholmod_start(&c);
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_GIVEN;
    c.postorder = 0;  // a postorder could interleave leading dofs after trailing ones
    c.supernodal = CHOLMOD_SUPERNODAL;
    c.print = 0;
  }
  ~Impl() {
    if (L) cholmod_free_factor(&L, &c);
    cholmod_finish(&c);
  }
};

namespace {
// A CHOLMOD view (no copy) of a compressed lower triangle.
cholmod_sparse view(Eigen::SparseMatrix<double>& lower) {
  cholmod_sparse cs{};
  cs.nrow = std::size_t(lower.rows());
  cs.ncol = std::size_t(lower.cols());
  cs.nzmax = std::size_t(lower.nonZeros());
  cs.p = lower.outerIndexPtr();
  cs.i = lower.innerIndexPtr();
  cs.x = lower.valuePtr();
  cs.stype = -1;  // lower triangle stored
  cs.itype = CHOLMOD_INT;
  cs.xtype = CHOLMOD_REAL;
  cs.dtype = CHOLMOD_DOUBLE;
  cs.sorted = 1;
  cs.packed = 1;
  return cs;
}
}  // namespace

SchurFactor::SchurFactor() : impl_(new Impl) {}
SchurFactor::~SchurFactor() { delete impl_; }

// The ordering and symbolic factor: the leading block ordered as CHOLMOD would
// order it alone (the better of AMD and METIS by its own fill count), the trailing
// dofs after it as given.
void SchurFactor::analyze(Eigen::SparseMatrix<double>& lower, int nb) {
  Impl& m = *impl_;
  const std::lock_guard<std::mutex> ordering(orderingMutex());
  {
    Eigen::SparseMatrix<double> Abb = lower.topLeftCorner(nb, nb);
    Abb.makeCompressed();
    cholmod_sparse cb = view(Abb);
    cholmod_common c0;
    cholmod_start(&c0);
    c0.nmethods = 2;
    c0.method[0].ordering = CHOLMOD_AMD;
    c0.method[1].ordering = CHOLMOD_METIS;
    c0.print = 0;
    cholmod_factor* L0 = cholmod_analyze(&cb, &c0);
    if (!L0) throw std::runtime_error("CHOLMOD analyze failed");
    const int* p0 = static_cast<const int*>(L0->Perm);
    m.perm.assign(p0, p0 + nb);
    for (int i = nb; i < n_; ++i) m.perm.push_back(i);
    cholmod_free_factor(&L0, &c0);
    cholmod_finish(&c0);
  }
  cholmod_sparse cs = view(lower);
  m.L = cholmod_analyze_p(&cs, m.perm.data(), nullptr, 0, &m.c);
  if (!m.L) throw std::runtime_error("CHOLMOD analyze failed");
  const int* P = static_cast<const int*>(m.L->Perm);
  for (int k = 0; k < n_; ++k)
    if ((k < nb) != (P[k] < nb)) throw std::logic_error("SchurFactor: trailing dofs not last");
  m.perm.assign(P, P + n_);
}

void SchurFactor::analyzeOnly(const Eigen::SparseMatrix<double>& A, int nb) {
  n_ = int(A.rows());
  nb_ = nb;
  Impl& m = *impl_;
  if (m.L) cholmod_free_factor(&m.L, &m.c);
  Eigen::SparseMatrix<double> lower = A.triangularView<Eigen::Lower>();
  lower.makeCompressed();
  analyze(lower, nb);  // supernodal: the sizes of every supernode, no values yet
  if (!m.L->is_super) throw std::runtime_error("CHOLMOD: no supernodal symbolic factor");
}

double SchurFactor::bytes(bool single, bool schur) const {
  const Impl& m = *impl_;
  if (!m.L || !m.L->is_super) return 0;
  const double values = single ? 4.0 * double(m.leadingValues(nb_)) : 8.0 * double(m.L->xsize);
  const double ints = double(m.L->ssize) + 3.0 * double(m.L->nsuper + 1) + 3.0 * double(m.L->n);
  const double nt = double(n_ - nb_);
  return values + 4.0 * ints + (schur ? 8.0 * nt * nt : 0.0);
}

double SchurFactor::factorizingBytes(bool single) const {
  const Impl& m = *impl_;
  if (!m.L || !m.L->is_super || !single) return 0;
  return 8.0 * double(m.L->xsize);
}

bool SchurFactor::compute(const Eigen::SparseMatrix<double>& A, int nb, const SchurFactor* like) {
  n_ = int(A.rows());
  nb_ = nb;
  const int nt = n_ - nb;
  Impl& m = *impl_;
  if (m.L) cholmod_free_factor(&m.L, &m.c);

  Eigen::SparseMatrix<double> lower = A.triangularView<Eigen::Lower>();
  lower.makeCompressed();
  cholmod_sparse cs = view(lower);
  if (like && like->impl_->L && like->n_ == n_ && like->nb_ == nb) {
    // The same pattern: the other factor's ordering and supernodes (a copy; its
    // values are overwritten by the numeric factorization).
    m.perm = like->impl_->perm;
    m.L = cholmod_copy_factor(like->impl_->L, &m.c);
    if (!m.L) throw std::runtime_error("CHOLMOD copy_factor failed");
  } else {
    analyze(lower, nb);
  }
  m.dropped = false;
  cholmod_factorize(&cs, m.L, &m.c);
  m.xf.clear();
  m.xf.shrink_to_fit();
  if (m.c.status != CHOLMOD_OK || m.L->minor != m.L->n) return false;
  if (!m.L->is_super) throw std::logic_error("SchurFactor: CHOLMOD gave a simplicial factor");

  // L_tt from the supernodes whose columns reach into the trailing block.
  Eigen::MatrixXd Ltt = Eigen::MatrixXd::Zero(nt, nt);
  const int* super = static_cast<const int*>(m.L->super);
  const int* pi = static_cast<const int*>(m.L->pi);
  const int* px = static_cast<const int*>(m.L->px);
  const int* Ls = static_cast<const int*>(m.L->s);
  const double* Lx = static_cast<const double*>(m.L->x);
  for (std::size_t s = 0; s < m.L->nsuper; ++s) {
    const int k1 = super[s], k2 = super[s + 1];
    if (k2 <= nb) continue;
    const int nsrow = pi[s + 1] - pi[s];
    for (int j = std::max(k1, nb); j < k2; ++j)
      for (int i = j - k1; i < nsrow; ++i) {
        const int row = Ls[pi[s] + i];
        Ltt(row - nb, j - nb) = Lx[px[s] + i + (j - k1) * nsrow];
      }
  }
  // Trailing rows are ordered as given, so S is in the caller's t order.
  S_ = gram(Ltt);
  if (single_) setSinglePrecision(true);
  return true;
}

namespace {
extern "C" {
void dgemv_(const char* trans, const int* m, const int* n, const double* alpha, const double* a,
            const int* lda, const double* x, const int* incx, const double* beta, double* y,
            const int* incy, std::size_t);
void sgemv_(const char* trans, const int* m, const int* n, const float* alpha, const float* a,
            const int* lda, const float* x, const int* incx, const float* beta, float* y,
            const int* incy, std::size_t);
}
// OpenBLAS's gemv takes its work buffer from the stack up to a few hundred entries
// (no lock), so it stays; its trsv always locks (dense_kernels.hpp).
void gemv(const char* trans, int m, int n, double alpha, const double* a, int lda, const double* x,
          double beta, double* y) {
  const int one = 1;
  dgemv_(trans, &m, &n, &alpha, a, &lda, x, &one, &beta, y, &one, 1);
}
void gemv(const char* trans, int m, int n, float alpha, const float* a, int lda, const float* x,
          float beta, float* y) {
  const int one = 1;
  sgemv_(trans, &m, &n, &alpha, a, &lda, x, &one, &beta, y, &one, 1);
}

// One supernode's columns in the leading block: k1 .. k1 + nc (nc < the supernode's
// width where it straddles the boundary), its nsrow x width values Ld (column-major),
// and the rows below those columns.
template <class T>
struct LeadingPanel {
  int k1, nc, nsrow, m;
  const T* Ld;
  const int* rows;
};
template <class T>
struct Supernodes {
  const int *super, *pi, *px, *s;
  const T* x;
  std::size_t n;
  Supernodes(const cholmod_factor* L, const T* values)
      : super(static_cast<const int*>(L->super)), pi(static_cast<const int*>(L->pi)),
        px(static_cast<const int*>(L->px)), s(static_cast<const int*>(L->s)), x(values),
        n(L->nsuper) {}
  bool leading(std::size_t k, int nb) const { return super[k] < nb; }
  LeadingPanel<T> panel(std::size_t k, int nb) const {
    const int k1 = super[k], nc = std::min(super[k + 1], nb) - k1, nsrow = pi[k + 1] - pi[k];
    return {k1, nc, nsrow, nsrow - nc, x + px[k], s + pi[k] + nc};
  }
};

// The triangular solves over the leading columns only, supernode by supernode (in
// the factor's order). Forward: x_b <- L_bb^-1 x_b, and the trailing entries pick
// up -L_tb x_b, which is g_t = r_t - L_tb L_bb^-1 r_b = L_tt y_t: the dense L_tt
// is never touched (with CHOLMOD's full solves it was solved with and multiplied
// back, 4 n_t^2 flops per stage, the largest dense block of the factor).
template <class T>
void forward(const Supernodes<T>& sn, int nb, T* x) {
  std::vector<T> t;
  for (std::size_t k = 0; k < sn.n && sn.leading(k, nb); ++k) {
    const LeadingPanel<T> P = sn.panel(k, nb);
    kernels::lowerSolve(P.nc, P.Ld, P.nsrow, x + P.k1);
    if (P.m == 0) continue;
    t.resize(P.m);
    gemv("N", P.m, P.nc, T(1), P.Ld + P.nc, P.nsrow, x + P.k1, T(0), t.data());
    for (int i = 0; i < P.m; ++i) x[P.rows[i]] -= t[i];
  }
}

// Back: with the trailing entries set to x_t, x_b <- L_bb^-T (x_b - L_tb^T x_t ...).
template <class T>
void back(const Supernodes<T>& sn, int nb, T* x) {
  std::vector<T> t;
  for (std::size_t k = sn.n; k-- > 0;) {
    if (!sn.leading(k, nb)) continue;
    const LeadingPanel<T> P = sn.panel(k, nb);
    if (P.m > 0) {
      t.resize(P.m);
      for (int i = 0; i < P.m; ++i) t[i] = x[P.rows[i]];
      gemv("T", P.m, P.nc, T(-1), P.Ld + P.nc, P.nsrow, t.data(), T(1), x + P.k1);
    }
    kernels::lowerTransposedSolve(P.nc, P.Ld, P.nsrow, x + P.k1);
  }
}
}  // namespace

void SchurFactor::setSinglePrecision(bool single) {
  Impl& m = *impl_;
  if (!single) {
    if (m.dropped) throw std::logic_error("SchurFactor: a single-precision factor has no double values left");
    single_ = false;
    m.xf.clear();
    return;
  }
  single_ = true;
  if (!m.L || !m.L->is_super || !m.L->x) return;  // (compute() makes the copy)
  const auto* x = static_cast<const double*>(m.L->x);
  m.xf.assign(x, x + m.leadingValues(nb_));
  m.dropDoubleValues();
}

// One sweep (forward or back) in the factor's precision.
template <class Sweep>
void SchurFactor::sweep(Eigen::VectorXd& x, Sweep&& run) const {
  if (!single_) return run(Supernodes<double>(impl_->L, static_cast<const double*>(impl_->L->x)), x.data());
  Eigen::VectorXf xf = x.cast<float>();
  FlushDenormals ftz;
  run(Supernodes<float>(impl_->L, impl_->xf.data()), xf.data());
  x = xf.cast<double>();
}

void SchurFactor::forwardLeading(Eigen::VectorXd& x) const {
  sweep(x, [&](const auto& sn, auto* v) { forward(sn, nb_, v); });
}

void SchurFactor::backLeading(Eigen::VectorXd& x) const {
  sweep(x, [&](const auto& sn, auto* v) { back(sn, nb_, v); });
}

Eigen::VectorXd SchurFactor::condense(const Eigen::VectorXd& r, Eigen::VectorXd& y) const {
  const Impl& m = *impl_;
  y.resize(n_);
  for (int k = 0; k < n_; ++k) y[k] = r[m.perm[k]];
  forwardLeading(y);
  return y.tail(n_ - nb_);
}

Eigen::VectorXd SchurFactor::expand(const Eigen::VectorXd& y, const Eigen::VectorXd& xt) const {
  const Impl& m = *impl_;
  Eigen::VectorXd z = y;
  z.tail(n_ - nb_) = xt;
  backLeading(z);
  Eigen::VectorXd out(nb_);
  for (int k = 0; k < nb_; ++k) out[m.perm[k]] = z[k];
  return out;
}

Eigen::VectorXd SchurFactor::solveLeading(const Eigen::VectorXd& r) const {
  Eigen::VectorXd full = Eigen::VectorXd::Zero(n_), y;
  full.head(nb_) = r;
  condense(full, y);
  return expand(y, Eigen::VectorXd::Zero(n_ - nb_));
}

long SchurFactor::factorNonZeros() const {
  const Impl& m = *impl_;
  if (!m.L) return 0;
  if (m.L->is_super) return long(static_cast<const int*>(m.L->px)[m.L->nsuper]);  // (also without values)
  return long(m.c.lnz);
}

}  // namespace groove::detail
