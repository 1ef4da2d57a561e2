#include "groove/solver/schur_factor.hpp"

#include <cholmod.h>

#include <stdexcept>
#include <vector>

#include "dense_lapack.hpp"

namespace groove::detail {


struct SchurFactor::Impl {
  cholmod_common c;
  cholmod_factor* L = nullptr;
  std::vector<int> perm;  // factored row k is the original dof perm[k]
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

bool SchurFactor::compute(const Eigen::SparseMatrix<double>& A, int nb) {
  n_ = int(A.rows());
  nb_ = nb;
  const int nt = n_ - nb;
  Impl& m = *impl_;
  if (m.L) cholmod_free_factor(&m.L, &m.c);

  // The leading block ordered as CHOLMOD would order it alone (the better of AMD
  // and METIS by its own fill count), the trailing dofs after it as given.
  Eigen::SparseMatrix<double> lower = A.triangularView<Eigen::Lower>();
  lower.makeCompressed();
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
  cholmod_factorize(&cs, m.L, &m.c);
  if (m.c.status != CHOLMOD_OK || m.L->minor != m.L->n) return false;

  // L_tt from the supernodes whose columns reach into the trailing block.
  Eigen::MatrixXd& Ltt = Ltt_;
  Ltt.setZero(nt, nt);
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
  S_.setZero(nt, nt);
  S_.selfadjointView<Eigen::Lower>().rankUpdate(Ltt);
  S_ = S_.selfadjointView<Eigen::Lower>();
  return true;
}

namespace {
// x = L^-1 b (sys = CHOLMOD_L) or L^-T b (CHOLMOD_Lt), in the factor's order.
Eigen::VectorXd triangular(int sys, cholmod_factor* L, cholmod_common* c, Eigen::VectorXd b) {
  cholmod_dense B{};
  B.nrow = B.nzmax = B.d = std::size_t(b.size());
  B.ncol = 1;
  B.x = b.data();
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* X = cholmod_solve(sys, L, &B, c);
  if (!X) throw std::runtime_error("CHOLMOD solve failed");
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(X->x), b.size());
  cholmod_free_dense(&X, c);
  return x;
}
}  // namespace

Eigen::VectorXd SchurFactor::condense(const Eigen::VectorXd& r, Eigen::VectorXd& y) const {
  Impl& m = *impl_;
  Eigen::VectorXd p(n_);
  for (int k = 0; k < n_; ++k) p[k] = r[m.perm[k]];
  y = triangular(CHOLMOD_L, m.L, &m.c, std::move(p));
  return Ltt_.triangularView<Eigen::Lower>() * y.tail(n_ - nb_);
}

Eigen::VectorXd SchurFactor::expand(const Eigen::VectorXd& y, const Eigen::VectorXd& xt) const {
  Impl& m = *impl_;
  Eigen::VectorXd z = y;
  z.tail(n_ - nb_) = Ltt_.transpose().triangularView<Eigen::Upper>() * xt;
  const Eigen::VectorXd x = triangular(CHOLMOD_Lt, m.L, &m.c, std::move(z));
  Eigen::VectorXd out(nb_);
  for (int k = 0; k < nb_; ++k) out[m.perm[k]] = x[k];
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
  if (m.L->is_super) return long(static_cast<const int*>(m.L->px)[m.L->nsuper]);
  return long(m.c.lnz);
}

}  // namespace groove::detail
