// The hierarchical (HODLR) face method against the dense one on the same factor:
// the compressed S against the dense S (within its stated bound), the hierarchical
// LU of the face Newton matrix against a dense LU of the same matrix, and the two
// face systems' products and solves.
#include <gtest/gtest.h>

#include <omp.h>

#include <Eigen/Dense>
#include <random>

#include "groove/geometry/generator.hpp"
#include "groove/solver/implicit_integrator.hpp"
#include "../../solver/src/compressed_schur.hpp"
#include "../../solver/src/face_dofs.hpp"
#include "../../solver/src/factor_cache.hpp"
#include "../../solver/src/hodlr_lu.hpp"

using namespace groove;
using namespace groove::detail;

namespace {
BlockModel makeBlock(double dx) {
  GrooveDesign g;
  g.L = 2.0;
  g.phi = 0.5;
  g.depth = 0.5;
  g.nx = 1;
  MeshOptions mo;
  mo.dx = dx;
  mo.half = true;
  return BlockModel(generateMesh(g, mo), g, Material{}, Friction{}, Loading{});
}

// The flat block's face at dx with the bulk graded in z only (the z-graded family).
BlockModel makeFlatBlock(double dx) {
  GrooveDesign g;
  g.L = 2.0;
  g.phi = 0.0;
  MeshOptions mo;
  mo.dx = dx;
  mo.grading = 1.3;
  mo.dx_max = 0.25;
  mo.uniform_y = true;
  mo.half = true;
  return BlockModel(generateMesh(g, mo), g, Material{}, Friction{}, Loading{});
}

// One factorization of A(d) and its dense face system, with some nodes open.
struct Face {
  BlockModel block;
  fem::SparseMatrix K = block.bulk().stiffness(), C = block.bulk().viscosity();
  Eigen::VectorXd M = block.mass();
  FaceDofs dofs{block};
  ImplicitOptions opt;
  ImplicitStats stats;
  std::unique_ptr<FactorCache> cache;
  explicit Face(double d, double dx = 0.125) : Face(d, makeBlock(dx)) {}
  Face(double d, BlockModel b) : block(std::move(b)) {
    std::vector<Gap> gap(dofs.nodes(), Gap::Closed);
    for (int i = 0; i < dofs.nodes(); i += 7) gap[i] = Gap::Open;
    dofs.classify(gap);
    opt.face_solver = "dense";
    cache = std::make_unique<FactorCache>(K, C, M, dofs, opt, stats);
    cache->at(0, d);
  }
  const Eigen::MatrixXd& S() { return cache->entries().begin()->second->schur.schur(); }
  FaceSystem& dense() { return *cache->entries().begin()->second->face; }
};

// A friction linearization with the shapes the law gives: sticking nodes stiff, w of order mu.
FrictionLinearization someLinearization(const FaceDofs& dofs, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  FrictionLinearization lin;
  lin.J.resize(dofs.nodes());
  lin.w = Eigen::VectorXd::Zero(dofs.unknowns());
  for (int i = 0; i < dofs.nodes(); ++i) {
    const double stiff = u(rng) < 0.5 ? -1e3 : -1.0;
    lin.J[i] << stiff * (1 + u(rng)), 0.1 * u(rng), 0.1 * u(rng), stiff * (1 + u(rng));
  }
  for (int a = 0; a < dofs.unknowns(); ++a)
    if (dofs.gz_row[a] >= 0 && !dofs.open(dofs.gz_row[a])) lin.w[a] = 0.38 * (2 * u(rng) - 1);
  return lin;
}

Eigen::MatrixXd denseOf(const CompressedSchur& c, int n) {
  Eigen::MatrixXd A(n, n);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n), y;
  for (int j = 0; j < n; ++j) {
    e[j] = 1;
    c.apply(e, y);
    A.col(j) = y;
    e[j] = 0;
  }
  return A;
}
}  // namespace

// |S - S~|_2 <= (levels - 1) tau for each tolerance, and the off-diagonal blocks are
// compressed (the largest rank well below the block size) at a loose tolerance.
TEST(CompressedSchur, ErrorIsWithinItsStatedBound) {
  for (double d : {1e-3, 1.0}) {
    Face f(d, 0.0625);
    const Eigen::MatrixXd& S = f.S();
    const int n = int(S.rows());
    for (double rtol : {1e-4, 1e-8}) {
      const CompressedSchur c(S, f.dofs, rtol, 8);
      ASSERT_GE(c.tree().levels(), 4);
      const Eigen::MatrixXd E = denseOf(c, n) - S;
      const double err = Eigen::BDCSVD<Eigen::MatrixXd>(E).singularValues()[0];
      EXPECT_LE(err, (c.tree().levels() - 1) * c.tau()) << "d " << d << " rtol " << rtol;
      EXPECT_GT(err, 0.0);
      if (rtol == 1e-4) {
        EXPECT_LT(c.maxRank(), n / 8) << "d " << d;  // the largest block is n/2 square
      }
      EXPECT_LT(c.bytes(), 8.0 * n * n);
    }
  }
}

// The hierarchical LU solves the Newton matrix S~(X, X) - diag(w) S~(Z, X) - d J
// as a dense LU of that same matrix does: the Woodbury recursion is exact algebra,
// so they agree to the single precision it is held in (its LU's rounding, ~1e-7
// times the condition number: 1e-7 measured here).
TEST(HodlrLU, SolvesTheNewtonMatrixAsADenseLU) {
  Face f(0.3);
  const FaceDofs& dofs = f.dofs;
  const CompressedSchur c(f.S(), dofs, 1e-6, 8);
  const int nf = int(f.S().rows()), nx = dofs.unknowns();
  const Eigen::MatrixXd St = denseOf(c, nf);  // the compressed S, as a matrix
  for (unsigned seed : {1u, 2u}) {
    const FrictionLinearization lin = someLinearization(dofs, seed);
    const double d = 0.3;
    Eigen::MatrixXd N(nx, nx);
    for (int a = 0; a < nx; ++a)
      for (int b = 0; b < nx; ++b) {
        N(a, b) = St(dofs.xface[a], dofs.xface[b]);
        const int node = dofs.gz_row[a];
        if (node >= 0 && !dofs.open(node)) N(a, b) -= lin.w[a] * St(dofs.zface[node], dofs.xface[b]);
      }
    dofs.forEachFrictionBlock([&](int i, int k, int l, int a, int b) { N(a, b) -= d * lin.J[i](k, l); });
    HodlrLU lu;
    lu.setUnknowns(c, dofs);
    lu.factorize(c, dofs, lin, d, c.tau());
    const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(nx, -1.0, 2.0);
    const Eigen::VectorXd x = lu.solve(r), xd = N.partialPivLu().solve(r);
    EXPECT_LT((x - xd).norm(), 1e-6 * xd.norm()) << "seed " << seed;
    EXPECT_LT((N * x - r).norm(), 1e-6 * r.norm());
  }
}

// A face large enough that the product and the LU solve run their top halves side
// by side: the same bits on 1 and 2 threads (the compression and the LU's
// factorization share their clusters among threads the same way).
TEST(HodlrLU, ProductsAndSolvesGiveTheSameDigitsOnAnyThreadCount) {
  Face f(0.3, makeFlatBlock(1.0 / 24));
  const FaceDofs& dofs = f.dofs;
  const int nf = int(f.S().rows()), nx = dofs.unknowns();
  ASSERT_GE(nx, 1024);  // (halves side by side)
  const FrictionLinearization lin = someLinearization(dofs, 3u);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(nf, -1.0, 2.0).array().sin();
  const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(nx, 2.0, -1.0).array().cos();
  const int threads0 = omp_get_max_threads();
  std::vector<Eigen::VectorXd> Sx(2), sol(2);
  for (int t = 1; t <= 2; ++t) {
    omp_set_num_threads(t);
    const CompressedSchur c(f.S(), dofs, 1e-8, 32);
    c.apply(x, Sx[t - 1]);
    HodlrLU lu;
    lu.setUnknowns(c, dofs);
    lu.factorize(c, dofs, lin, 0.3, 1e-5 * c.tau() / 1e-8);
    sol[t - 1] = lu.solve(r);
  }
  omp_set_num_threads(threads0);
  EXPECT_TRUE(Sx[1] == Sx[0]);
  EXPECT_TRUE(sol[1] == sol[0]);
  EXPECT_TRUE(sol[0].allFinite());
}

// The hodlr face system against the dense one on the same factor: S x and G_z x
// within the compression bound, and the Newton solves within the bound's effect.
TEST(HodlrFaceSystem, AgreesWithTheDenseFaceSystem) {
  Face f(0.3);
  const FaceDofs& dofs = f.dofs;
  auto& entry = *f.cache->entries().begin()->second;
  const double rtol = 1e-9;
  auto h = makeFaceSystem("hodlr", entry.schur, dofs, rtol);
  h->setContact(dofs);
  FaceSystem& dn = f.dense();
  const int nx = dofs.unknowns();
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(nx, 0.5, -1.5);
  Eigen::VectorXd Sx_h, Sx_d, Gx_h, Gx_d;
  h->applyS(x, Sx_h);
  dn.applyS(x, Sx_d);
  h->applyGz(x, Gx_h);
  dn.applyGz(x, Gx_d);
  const double tau = rtol * f.S().diagonal().maxCoeff(), levels = 8;
  EXPECT_LT((Sx_h - Sx_d).norm(), levels * tau * x.norm());
  EXPECT_LT((Gx_h - Gx_d).norm(), levels * tau * x.norm());
  EXPECT_GT((Sx_h - Sx_d).norm(), 0.0);  // a different code path, not the same numbers
  const FrictionLinearization lin = someLinearization(dofs, 3);
  h->linearize(dofs, lin, 0.3);
  dn.linearize(dofs, lin, 0.3);
  const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(nx, -1.0, 2.0);
  const Eigen::VectorXd xh = h->solve(r), xd = dn.solve(r);
  // The dense LU is in single precision: agreement to its rounding.
  EXPECT_LT((xh - xd).norm(), 1e-4 * xd.norm());
  EXPECT_GT(h->refreshCost(nx), 1.0);
}
