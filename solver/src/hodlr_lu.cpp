#include "hodlr_lu.hpp"

#include <algorithm>
#include <numeric>

namespace groove::detail {

void HodlrLU::setUnknowns(const CompressedSchur& S, const FaceDofs& dofs) {
  tree_ = &S.tree();
  const auto& cl = tree_->clusters();
  const int nx = dofs.unknowns();
  // The unknowns in the order of S~'s positions: each cluster a contiguous run.
  order_.resize(nx);
  std::iota(order_.begin(), order_.end(), 0);
  std::sort(order_.begin(), order_.end(),
            [&](int a, int b) { return S.position(dofs.xface[a]) < S.position(dofs.xface[b]); });
  where_.resize(nx);
  spos_.resize(nx);
  zpos_.assign(nx, -1);
  for (int i = 0; i < nx; ++i) {
    const int a = order_[i];
    where_[a] = i;
    spos_[i] = S.position(dofs.xface[a]);
    if (const int node = dofs.gz_row[a]; node >= 0 && !dofs.open(node)) zpos_[i] = S.position(dofs.zface[node]);
  }
  nodes_.assign(cl.size(), Node{});
  for (std::size_t c = 0; c < cl.size(); ++c) {
    nodes_[c].begin = int(std::lower_bound(spos_.begin(), spos_.end(), S.first(int(c))) - spos_.begin());
    nodes_[c].end = int(std::lower_bound(spos_.begin(), spos_.end(), S.last(int(c))) - spos_.begin());
  }
}

void HodlrLU::factorize(const CompressedSchur& S, const FaceDofs& dofs, const FrictionLinearization& lin,
                        double d, double tau) {
  // Deepest level first, so that children are factorized before their parents; the
  // clusters of a level are independent (the same digits on any thread count).
  const auto& levels = tree_->byLevel();
  for (int l = int(levels.size()) - 1; l >= 0; --l) {
    const auto& level = levels[l];
#pragma omp parallel for schedule(dynamic)
    for (std::size_t j = 0; j < level.size(); ++j) {
      // On whichever thread runs it (the flush mode is per thread): the far blocks'
      // small entries would otherwise be denormal, slower and rounded otherwise.
      const FlushDenormals ftz;
      const int c = level[j];
      if (tree_->isLeaf(c))
        leaf(c, S, dofs, lin, d);
      else
        coupling(c, S, lin, tau);
    }
  }
}

void HodlrLU::leaf(int c, const CompressedSchur& S, const FaceDofs& dofs, const FrictionLinearization& lin,
                   double d) {
  Node& n = nodes_[c];
  const int m = n.end - n.begin, f = S.first(c);
  const Eigen::MatrixXd& D = S.leafBlock(c);
  Eigen::MatrixXf N(m, m);
  for (int i = 0; i < m; ++i) {
    const int p = n.begin + i, a = order_[p];
    for (int j = 0; j < m; ++j) {
      const int q = spos_[n.begin + j] - f;
      N(i, j) = float(D(spos_[p] - f, q) - (zpos_[p] >= 0 ? lin.w[a] * D(zpos_[p] - f, q) : 0.0));
    }
  }
  // The friction's 2x2 blocks: a node's unknowns are all in its leaf.
  for (int t = tree_->clusters()[c].begin; t < tree_->clusters()[c].end; ++t)
    dofs.forEachFrictionBlockOf(tree_->order()[t], [&](int i, int k, int l, int a, int b) {
      const int ia = where_[a] - n.begin, ib = where_[b] - n.begin;
      N(ia, ib) = float(double(N(ia, ib)) - d * lin.J[i](k, l));
    });
  n.lu.compute(std::move(N));
}

void HodlrLU::coupling(int c, const CompressedSchur& S, const FrictionLinearization& lin, double tau) {
  Node& n = nodes_[c];
  const auto& cl = tree_->clusters()[c];
  const int c0 = cl.child[0], c1 = cl.child[1];
  const Node &n0 = nodes_[c0], &n1 = nodes_[c1];
  const int r = S.rankAbove(c, tau);
  const auto U = S.U(c).leftCols(r), V = S.V(c).leftCols(r);
  const int f0 = S.first(c0), f1 = S.first(c1);
  // Rows of U (over c0) and V (over c1) for the unknowns, with the w term on the left factor.
  auto rows = [&](const auto& F, const Node& part, int f, Eigen::MatrixXf& plain, Eigen::MatrixXf& with_w) {
    const int mp = part.end - part.begin;
    plain.resize(mp, r);
    with_w.resize(mp, r);
    for (int i = 0; i < mp; ++i) {
      const int p = part.begin + i;
      plain.row(i) = F.row(spos_[p] - f).template cast<float>();
      if (zpos_[p] >= 0)
        with_w.row(i) = (F.row(spos_[p] - f) - lin.w[order_[p]] * F.row(zpos_[p] - f)).template cast<float>();
      else
        with_w.row(i) = plain.row(i);
    }
  };
  rows(U, n0, f0, n.Y, n.P);
  rows(V, n1, f1, n.Q, n.X);
  n.Z0 = n.P;
  solveIn(c0, n.Z0);
  n.Z1 = n.X;
  solveIn(c1, n.Z1);
  Eigen::MatrixXf K = Eigen::MatrixXf::Identity(2 * r, 2 * r);
  gemm(true, false, 1.0f, n.Q, n.Z1, 1.0f, K.topRightCorner(r, r));
  gemm(true, false, 1.0f, n.Y, n.Z0, 1.0f, K.bottomLeftCorner(r, r));
  n.K.compute(std::move(K));
}

void HodlrLU::solveIn(int c, Eigen::Ref<Eigen::MatrixXf> B) const {
  const Node& n = nodes_[c];
  if (B.rows() == 0) return;
  if (tree_->isLeaf(c)) {
    n.lu.solveInPlace(B);
    return;
  }
  const auto& cl = tree_->clusters()[c];
  const int m0 = nodes_[cl.child[0]].end - nodes_[cl.child[0]].begin;
  const int m1 = int(B.rows()) - m0, r = int(n.P.cols());
  // The two halves are independent, each with the capacitance rows it feeds and then
  // with its correction: side by side where large (cut by size, so the same digits on
  // any thread count), the couplings of the largest clusters included.
  Eigen::MatrixXf t(2 * r, B.cols());
  const bool large = B.rows() >= kSideBySide;
  sideBySideIf(
      large,
      [&] {
        solveIn(cl.child[0], B.topRows(m0));
        if (r > 0) gemm(true, false, 1.0f, n.Y, B.topRows(m0), 0.0f, t.bottomRows(r));
      },
      [&] {
        solveIn(cl.child[1], B.bottomRows(m1));
        if (r > 0) gemm(true, false, 1.0f, n.Q, B.bottomRows(m1), 0.0f, t.topRows(r));
      });
  if (r == 0) return;
  n.K.solveInPlace(t);
  sideBySideIf(
      large, [&] { gemm(false, false, -1.0f, n.Z0, t.topRows(r), 1.0f, B.topRows(m0)); },
      [&] { gemm(false, false, -1.0f, n.Z1, t.bottomRows(r), 1.0f, B.bottomRows(m1)); });
}

Eigen::VectorXd HodlrLU::solve(const Eigen::VectorXd& r) const {
  const int nx = int(order_.size());
  const FlushDenormals ftz;
  Eigen::MatrixXf b(nx, 1);
  for (int i = 0; i < nx; ++i) b(i, 0) = float(r[order_[i]]);
  if (nx > 0) solveIn(0, b);
  Eigen::VectorXd x(nx);
  for (int i = 0; i < nx; ++i) x[order_[i]] = double(b(i, 0));
  return x;
}

double HodlrLU::bytes() const {
  double n = 0;
  for (const Node& v : nodes_)
    n += double(v.lu.size() + v.P.size() + v.Q.size() + v.X.size() + v.Y.size() + v.Z0.size() + v.Z1.size() +
                v.K.size());
  return 4.0 * n + 12.0 * double(order_.size());
}

}  // namespace groove::detail
