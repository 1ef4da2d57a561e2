#include "groove/solver/schur_factor.hpp"

#include <cholmod.h>

#include <stdexcept>
#include <vector>

#include "cholmod_ordering.hpp"
#include "dense_lapack.hpp"
#include "leading_sweeps.hpp"
#include "tiled_blas.hpp"

namespace groove::detail {

struct SchurFactor::Impl {
  cholmod_common c;
  cholmod_factor* L = nullptr;
  std::vector<int> perm;  // factored row k is the original dof perm[k]
  // The leading supernodes' values in single precision (setSinglePrecision): a
  // single-precision factor keeps only these, its double values having served S.
  std::vector<float> xf;
  LeadingSweeps sweeps;  // of the numeric factor's structure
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
  {
    const TiledBlas tiled;  // its dense kernels on every thread, the same bits on any count
    cholmod_factorize(&cs, m.L, &m.c);
  }
  m.xf.clear();
  m.xf.shrink_to_fit();
  if (m.c.status != CHOLMOD_OK || m.L->minor != m.L->n) return false;
  if (!m.L->is_super) throw std::logic_error("SchurFactor: CHOLMOD gave a simplicial factor");
  m.sweeps = LeadingSweeps(m.L, nb);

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
  S_ = triangularGram(Ltt);
  if (single_) setSinglePrecision(true);
  return true;
}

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
  if (!single_) return run(supernodesOf(impl_->L, static_cast<const double*>(impl_->L->x)), x.data());
  Eigen::VectorXf xf = x.cast<float>();
  FlushDenormals ftz;
  run(supernodesOf<float>(impl_->L, impl_->xf.data()), xf.data());
  x = xf.cast<double>();
}

void SchurFactor::forwardLeading(Eigen::VectorXd& x) const {
  sweep(x, [&](const auto& sn, auto* v) { impl_->sweeps.forward(sn, v); });
}

void SchurFactor::backLeading(Eigen::VectorXd& x) const {
  sweep(x, [&](const auto& sn, auto* v) { impl_->sweeps.back(sn, v); });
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

const LeadingSweeps& SchurFactor::sweeps() const { return impl_->sweeps; }

long SchurFactor::factorNonZeros() const {
  const Impl& m = *impl_;
  if (!m.L) return 0;
  if (m.L->is_super) return long(static_cast<const int*>(m.L->px)[m.L->nsuper]);  // (also without values)
  return long(m.c.lnz);
}

}  // namespace groove::detail
