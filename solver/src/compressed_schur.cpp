#include "compressed_schur.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "dense_lapack.hpp"

namespace groove::detail {

namespace {
Eigen::MatrixXd gaussian(std::mt19937_64& rng, Eigen::Index rows, Eigen::Index cols) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd G(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) G(i, j) = g(rng);
  return G;
}

}  // namespace

void lowRank(const Eigen::MatrixXd& B, double tau, unsigned seed, Eigen::MatrixXd& U, Eigen::MatrixXd& V) {
  const Eigen::Index m = B.rows(), n = B.cols(), kmax = std::min(m, n);
  std::mt19937_64 rng(seed);
  // Ten probes: |B - Q Q^T B|_2 <= 10 sqrt(2/pi) max_i |(B - Q Q^T B) w_i| with
  // probability 1 - 1e-10 (Halko et al. 2011, eq. 4.3).
  Eigen::MatrixXd BW(m, 10);
  gemm(false, false, 1.0, B, gaussian(rng, n, 10), 0.0, BW);
  const double bound = 10.0 * std::sqrt(2.0 / M_PI);
  Eigen::MatrixXd Q(m, 0);
  for (Eigen::Index k = std::min<Eigen::Index>(16, kmax);; k = std::min(2 * k, kmax)) {
    // The basis so far and the new samples in one Householder QR: orthonormal to
    // rounding even where the samples lie almost in the basis' span.
    Eigen::MatrixXd Y(m, k);
    Y.leftCols(Q.cols()) = Q;
    gemm(false, false, 1.0, B, gaussian(rng, n, k - Q.cols()), 0.0, Y.rightCols(k - Q.cols()));
    thinQR(Y, Q);
    Eigen::MatrixXd QtBW(Q.cols(), 10), E = BW;
    gemm(true, false, 1.0, Q, BW, 0.0, QtBW);
    gemm(false, false, -1.0, Q, QtBW, 1.0, E);
    const double err = E.rows() > 0 ? bound * E.colwise().norm().maxCoeff() : 0.0;
    if (err <= 0.5 * tau || Q.cols() >= kmax) break;
  }
  // B ~ Q R with R = Q^T B = R2^T Q2^T (R^T = Q2 R2); the SVD of the small R2^T
  // keeps the singular values above tau / 2.
  const Eigen::Index k = Q.cols();
  Eigen::MatrixXd Rt(n, k), Q2, R2;
  gemm(true, false, 1.0, B, Q, 0.0, Rt);
  thinQR(Rt, Q2, &R2);
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(R2.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd& s = svd.singularValues();
  Eigen::Index r = 0;
  while (r < s.size() && s[r] > 0.5 * tau) ++r;
  U.resize(m, r);
  V.resize(n, r);
  gemm(false, false, 1.0, Q, svd.matrixU().leftCols(r) * s.head(r).asDiagonal(), 0.0, U);
  gemm(false, false, 1.0, Q2, svd.matrixV().leftCols(r), 0.0, V);
}

CompressedSchur::CompressedSchur(const Eigen::MatrixXd& S, const FaceDofs& dofs, double rtol, int leaf)
    : tree_(dofs.node_xy, leaf) {
  // Positions: the face nodes in tree order, each node's tangential dofs, then its u_z.
  const int nf = int(S.rows());
  const auto& cl = tree_.clusters();
  for (int node : tree_.order()) {
    for (int k = 0; k < 2; ++k)
      if (const int j = dofs.tslot_face[2 * node + k]; j >= 0) perm_.push_back(j);
    perm_.push_back(dofs.zface[node]);
  }
  pos_.assign(nf, -1);
  for (int p = 0; p < nf; ++p) pos_[perm_[p]] = p;
  // A cluster's positions: from its first node's first dof to past its last node's.
  std::vector<int> node_pos(tree_.order().size() + 1, 0);
  for (std::size_t t = 0; t < tree_.order().size(); ++t) {
    const int node = tree_.order()[t];
    int count = 1;
    for (int k = 0; k < 2; ++k) count += dofs.tslot_face[2 * node + k] >= 0;
    node_pos[t + 1] = node_pos[t] + count;
  }
  const int nc = int(cl.size());
  first_.resize(nc);
  last_.resize(nc);
  for (int c = 0; c < nc; ++c) {
    first_[c] = node_pos[cl[c].begin];
    last_[c] = node_pos[cl[c].end];
  }
  tau_ = rtol * (nf > 0 ? S.diagonal().cwiseAbs().maxCoeff() : 0.0);
  D_.resize(nc);
  U_.resize(nc);
  V_.resize(nc);
  auto block = [&](int r0, int r1, int c0, int c1) {
    Eigen::MatrixXd B(r1 - r0, c1 - c0);
    for (int q = c0; q < c1; ++q)
      for (int p = r0; p < r1; ++p) B(p - r0, q - c0) = S(perm_[p], perm_[q]);
    return B;
  };
  // Each cluster's blocks depend on that cluster only (its seed too): the same
  // digits on any thread count.
#pragma omp parallel for schedule(dynamic)
  for (int c = 0; c < nc; ++c) {
    if (tree_.isLeaf(c)) {
      D_[c] = block(first_[c], last_[c], first_[c], last_[c]);
    } else {
      const int a = cl[c].child[0], b = cl[c].child[1];
      lowRank(block(first_[a], last_[a], first_[b], last_[b]), tau_, 7919u * unsigned(c) + 1u, U_[c], V_[c]);
    }
  }
}

// A cluster's product: each child's, then the coupling's rows of that child (U V^T
// x_b into y_a, V U^T x_a into y_b): the two halves write apart, so they run side by
// side whole where the cluster is large (the cut is by size, never by the thread
// count), the coupling of the largest clusters included, and each y entry takes its
// terms in the same order either way.
void CompressedSchur::applyIn(int c, const Eigen::VectorXd& xp, Eigen::VectorXd& yp) const {
  const int f = first_[c], m = last_[c] - f;
  if (tree_.isLeaf(c)) {
    gemm(false, false, 1.0, D_[c], xp.segment(f, m), 1.0, yp.segment(f, m));
    return;
  }
  const auto& cl = tree_.clusters()[c];
  const int a = cl.child[0], b = cl.child[1], r = int(U_[c].cols());
  const int fa = first_[a], ma = last_[a] - fa, fb = first_[b], mb = last_[b] - fb;
  // child's product, then y_s += W Z^T x_o over the other half o and this half s
  auto half = [&](int child, const Eigen::MatrixXd& W, const Eigen::MatrixXd& Z, int fo, int mo, int fs,
                  int ms) {
    applyIn(child, xp, yp);
    if (r == 0) return;
    Eigen::VectorXd t(r);
    gemm(true, false, 1.0, Z, xp.segment(fo, mo), 0.0, t);
    gemm(false, false, 1.0, W, t, 1.0, yp.segment(fs, ms));
  };
  auto upper = [&] { half(a, U_[c], V_[c], fb, mb, fa, ma); };
  auto lower = [&] { half(b, V_[c], U_[c], fa, ma, fb, mb); };
  sideBySideIf(m >= kSideBySide, upper, lower);
}

void CompressedSchur::apply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
  const int nf = int(perm_.size());
  Eigen::VectorXd xp(nf), yp = Eigen::VectorXd::Zero(nf);
  for (int p = 0; p < nf; ++p) xp[p] = x[perm_[p]];
  if (nf > 0) applyIn(0, xp, yp);
  y.resize(nf);
  for (int p = 0; p < nf; ++p) y[perm_[p]] = yp[p];
}

int CompressedSchur::rankAbove(int c, double tau_coarse) const {
  int r = 0;
  while (r < U_[c].cols() && U_[c].col(r).norm() > 0.5 * tau_coarse) ++r;
  return r;
}

int CompressedSchur::maxRank() const {
  Eigen::Index k = 0;
  for (const auto& u : U_) k = std::max(k, u.cols());
  return int(k);
}

double CompressedSchur::bytes() const {
  double n = 0;
  for (std::size_t c = 0; c < D_.size(); ++c) n += double(D_[c].size() + U_[c].size() + V_[c].size());
  return 8.0 * n + 8.0 * double(perm_.size());
}


}  // namespace groove::detail
