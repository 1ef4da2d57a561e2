// SchurFactor against dense linear algebra on an SPD matrix with the structure
// of an FEM iteration matrix (a 3D grid Laplacian plus a mass shift).
#include <gtest/gtest.h>
#include <omp.h>
#include <cmath>
#include <thread>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "groove/solver/schur_factor.hpp"
#include "../../solver/src/dense_kernels.hpp"  // private to the solver: the sweeps' solves
#include "../../solver/src/dense_lapack.hpp"  // the chord LU
#include "../../solver/src/leading_sweeps.hpp"  // the sweeps' cut among threads
#include "../../solver/src/sparse_util.hpp"   // and its sparse products

using groove::detail::SchurFactor;

namespace {
Eigen::SparseMatrix<double> gridMatrix(int n1, int n2, int n3) {
  const int n = n1 * n2 * n3;
  auto id = [&](int i, int j, int k) { return (k * n2 + j) * n1 + i; };
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < n3; ++k)
    for (int j = 0; j < n2; ++j)
      for (int i = 0; i < n1; ++i) {
        const int a = id(i, j, k);
        t.emplace_back(a, a, 6.1 + 0.01 * (a % 7));
        if (i + 1 < n1) { t.emplace_back(a, id(i + 1, j, k), -1); t.emplace_back(id(i + 1, j, k), a, -1); }
        if (j + 1 < n2) { t.emplace_back(a, id(i, j + 1, k), -1); t.emplace_back(id(i, j + 1, k), a, -1); }
        if (k + 1 < n3) { t.emplace_back(a, id(i, j, k + 1), -1); t.emplace_back(id(i, j, k + 1), a, -1); }
      }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}
// An n1 x n2 x n3 grid (default 9 x 7 x 6) whose bottom layer k = 0 is the trailing
// block, as the contact face is: grid index a -> (a + nt) mod n puts that layer last.
Eigen::SparseMatrix<double> faceLastGrid(int n1 = 9, int n2 = 7, int n3 = 6) {
  const int n = n1 * n2 * n3, nb = n - n1 * n2;
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> P(n);
  for (int a = 0; a < n; ++a) P.indices()[a] = (a + nb) % n;
  Eigen::SparseMatrix<double> A;
  A = gridMatrix(n1, n2, n3).twistedBy(P);
  return A;
}
}  // namespace

TEST(SchurFactor, MatchesDenseSchurComplementAndSolves) {
  const int nt = 9 * 7, n = 9 * 7 * 6, nb = n - nt;
  const Eigen::SparseMatrix<double> A = faceLastGrid();
  const Eigen::MatrixXd D(A);
  const Eigen::MatrixXd Abb = D.topLeftCorner(nb, nb), Abt = D.topRightCorner(nb, nt);
  const Eigen::MatrixXd S_ref = D.bottomRightCorner(nt, nt) - Abt.transpose() * Abb.llt().solve(Abt);

  SchurFactor sf;
  ASSERT_TRUE(sf.compute(A, nb));
  EXPECT_LT((sf.schur() - S_ref).norm(), 1e-12 * S_ref.norm());

  const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0).array().sin();
  const Eigen::VectorXd rb = r.head(nb), rt = r.tail(nt);
  Eigen::VectorXd y;
  const Eigen::VectorXd g = sf.condense(r, y);
  const Eigen::VectorXd g_ref = rt - Abt.transpose() * Abb.llt().solve(rb);
  EXPECT_LT((g - g_ref).norm(), 1e-12 * g_ref.norm());

  const Eigen::VectorXd xt = Eigen::VectorXd::LinSpaced(nt, 0.5, -0.3);
  const Eigen::VectorXd xb = sf.expand(y, xt);
  const Eigen::VectorXd xb_ref = Abb.llt().solve(rb - Abt * xt);
  EXPECT_LT((xb - xb_ref).norm(), 1e-12 * xb_ref.norm());

  const Eigen::VectorXd s = sf.solveLeading(rb), s_ref = Abb.llt().solve(rb);
  EXPECT_LT((s - s_ref).norm(), 1e-12 * s_ref.norm());
  // The full system solved through the Schur complement equals the dense solve.
  const Eigen::VectorXd x_t = sf.schur().llt().solve(g);
  Eigen::VectorXd x(n);
  x << sf.expand(y, x_t), x_t;
  EXPECT_LT((D * x - r).norm(), 1e-11 * r.norm());
}

// Single-precision solves (what the implicit stages use): on their own float
// accurate, and in the correction form x = x_g + A^-1 (r - A x_g) their error is
// float-sized relative to the correction x - x_g, not to x: the stages' right-hand
// sides are residuals at a guess, so the solves cost half and lose nothing.
TEST(SchurFactor, SinglePrecisionSolvesAreAccurateForCorrections) {
  const int nt = 9 * 7, n = 9 * 7 * 6, nb = n - nt;
  const Eigen::SparseMatrix<double> A = faceLastGrid();
  SchurFactor sd, sf;
  sf.setSinglePrecision(true);
  ASSERT_TRUE(sd.compute(A, nb));
  ASSERT_TRUE(sf.compute(A, nb));
  EXPECT_EQ((sf.schur() - sd.schur()).norm(), 0.0);  // the Schur complement stays double
  auto solve = [&](const SchurFactor& f, const Eigen::VectorXd& r) {
    Eigen::VectorXd y, x(n);
    const Eigen::VectorXd xt = f.schur().llt().solve(f.condense(r, y));
    x << f.expand(y, xt), xt;
    return x;
  };
  const Eigen::VectorXd x_true = Eigen::VectorXd::LinSpaced(n, 0.3, 2.0).array().sin() + 1.5;
  const Eigen::VectorXd r = A * x_true;
  const double e_double = (solve(sd, r) - x_true).norm() / x_true.norm();
  const double e_single = (solve(sf, r) - x_true).norm() / x_true.norm();
  EXPECT_LT(e_double, 1e-14);
  EXPECT_LT(e_single, 1e-6);
  EXPECT_GT(e_single, 1e-12);  // it is float
  // A guess off by 1e-3: the corrected solution is float-accurate relative to 1e-3.
  const Eigen::VectorXd dx = 1e-3 * Eigen::VectorXd::LinSpaced(n, -1.0, 1.0).array().cos();
  const Eigen::VectorXd x_g = x_true + dx;
  const Eigen::VectorXd x = x_g + solve(sf, r - A * x_g);
  EXPECT_LT((x - x_true).norm(), 1e-6 * dx.norm());
  EXPECT_LT((x - x_true).norm(), 1e-3 * e_single * x_true.norm());
}

// A single-precision factor keeps only the float values of its leading columns (the
// double ones have served S): a third of the memory or less, the same solves as a double
// factor made single afterwards, and no way back to double.
TEST(SchurFactor, SinglePrecisionFactorKeepsOnlyTheFloatValuesItSolvesWith) {
  const int nt = 9 * 7, n = 9 * 7 * 6, nb = n - nt;
  const Eigen::SparseMatrix<double> A = faceLastGrid();
  SchurFactor sd, sf, later;
  sf.setSinglePrecision(true);
  ASSERT_TRUE(sd.compute(A, nb));
  ASSERT_TRUE(sf.compute(A, nb));
  ASSERT_TRUE(later.compute(A, nb));
  // The plan (from the symbolic analysis): 4 bytes a leading value held, 8 for every
  // value while factorizing.
  SchurFactor plan;
  plan.analyzeOnly(A, nb);
  const double ints = plan.bytes(false, false) - plan.factorizingBytes(true);
  EXPECT_GT(ints, 0.0);
  EXPECT_LT(plan.bytes(true, false) - ints, 0.5 * plan.factorizingBytes(true));
  EXPECT_EQ(plan.factorizingBytes(false), 0.0);
  later.setSinglePrecision(true);
  const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0).array().sin();
  const Eigen::VectorXd xt = Eigen::VectorXd::LinSpaced(nt, 0.5, 1.0);
  Eigen::VectorXd y1, y2;
  const Eigen::VectorXd g1 = sf.condense(r, y1), g2 = later.condense(r, y2);
  EXPECT_EQ((g1 - g2).norm(), 0.0);
  EXPECT_EQ((sf.expand(y1, xt) - later.expand(y2, xt)).norm(), 0.0);
  Eigen::VectorXd yd;
  EXPECT_GT((sd.condense(r, yd) - g1).norm(), 0.0);  // (the double factor is another)
  EXPECT_THROW(sf.setSinglePrecision(false), std::logic_error);
}

// Factorizations in several threads at once give the factor of one at a time, bit for
// bit: CHOLMOD's orderings call METIS, whose random-number generator is process-wide
// state, so concurrent runs (side by side in one process) must not interleave them.
TEST(SchurFactor, ConcurrentFactorizationsGiveTheSameDigits) {
  const int n1 = 16, n2 = 12, n3 = 10, nt = n1 * n2, n = n1 * n2 * n3, nb = n - nt;
  const Eigen::SparseMatrix<double> A = faceLastGrid(n1, n2, n3);
  const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  auto solve = [&] {
    SchurFactor f;
    EXPECT_TRUE(f.compute(A, nb));
    Eigen::VectorXd y;
    return Eigen::VectorXd(f.solveLeading(r.head(nb)));
  };
  const Eigen::VectorXd ref = solve();
  for (int round = 0; round < 6; ++round) {
    std::vector<Eigen::VectorXd> got(4);
    std::vector<std::thread> team;
    for (int t = 0; t < 4; ++t) team.emplace_back([&, t] { got[t] = solve(); });
    for (auto& t : team) t.join();
    for (const auto& g : got) ASSERT_TRUE(g == ref) << "round " << round << ": max diff " << (g - ref).cwiseAbs().maxCoeff();
  }
}

// The sweeps shared among threads: on a grid large enough to be shared, whose cut has many
// subtree tasks and top panels of several row blocks, condense and expand give the
// same bits on 1, 2 and 3 threads, in double and single precision, and the double
// ones match an independent sparse solve of A_bb.
TEST(SchurFactor, SweepsGiveTheSameDigitsOnAnyThreadCount) {
  const int n1 = 48, n2 = 40, n3 = 20, nt = n1 * n2, n = n1 * n2 * n3, nb = n - nt;
  const Eigen::SparseMatrix<double> A = faceLastGrid(n1, n2, n3);
  const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0).array().sin();
  const Eigen::VectorXd xt = Eigen::VectorXd::LinSpaced(nt, 0.5, -0.3).array().cos();
  const int threads0 = omp_get_max_threads();
  for (bool single : {false, true}) {
    SchurFactor sf;
    sf.setSinglePrecision(single);
    ASSERT_TRUE(sf.compute(A, nb));
    ASSERT_TRUE(sf.sweeps().parallel());  // (large enough to be shared)
    EXPECT_GE(sf.sweeps().tasks(), 8);
    EXPECT_LT(sf.sweeps().topShare(), 0.9);
    std::vector<Eigen::VectorXd> g(3), x(3);
    for (int t = 1; t <= 3; ++t) {
      omp_set_num_threads(t);
      Eigen::VectorXd y;
      g[t - 1] = sf.condense(r, y);
      x[t - 1] = sf.expand(y, xt);
    }
    omp_set_num_threads(threads0);
    for (int t = 2; t <= 3; ++t) {
      EXPECT_TRUE(g[t - 1] == g[0]) << "single " << single << ", " << t << " threads";
      EXPECT_TRUE(x[t - 1] == x[0]) << "single " << single << ", " << t << " threads";
    }
    if (single) continue;
    const Eigen::SparseMatrix<double> Abb = A.topLeftCorner(nb, nb), Abt = A.topRightCorner(nb, nt);
    Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt(Abb);
    const Eigen::VectorXd xb_ref = llt.solve(r.head(nb) - Abt * xt);
    const Eigen::VectorXd g_ref = r.tail(nt) - Abt.transpose() * llt.solve(r.head(nb));
    EXPECT_LT((x[0] - xb_ref).norm(), 1e-12 * xb_ref.norm());
    EXPECT_LT((g[0] - g_ref).norm(), 1e-12 * g_ref.norm());
  }
}

TEST(SchurFactor, RefusesAnIndefiniteMatrix) {
  Eigen::SparseMatrix<double> A = gridMatrix(4, 4, 3);
  A.coeffRef(5, 5) = -10;
  SchurFactor sf;
  EXPECT_FALSE(sf.compute(A, 32));
}

// The face Newton's chord LU (single precision, private to solver/src): the
// corrections it returns are float-accurate, entries below float's normal range
// (the far entries of a Schur complement) act as zeros instead of making NaNs, and
// chord steps with it converge to the double solution, because the residual is
// evaluated in double.
TEST(DenseLU, FloatLUConvergesChordStepsToTheDoubleSolution) {
  const int n = 60;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) J(i, j) = std::pow(0.5, 4.0 * std::abs(i - j)) * (i == j ? 4.0 : -1.0);
  J(0, n - 1) = J(n - 1, 0) = 1e-42;  // far below float's normal range (1.2e-38)
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0).array().cos();
  groove::detail::DenseLU lu;
  lu.compute(J);
  const Eigen::VectorXd x_ref = J.partialPivLu().solve(b);
  Eigen::VectorXd x = lu.solve(b);
  ASSERT_TRUE(x.allFinite());
  EXPECT_LT((x - x_ref).norm(), 1e-5 * x_ref.norm());
  EXPECT_GT((x - x_ref).norm(), 1e-12 * x_ref.norm());  // it is float
  for (int it = 0; it < 4; ++it) x -= lu.solve(J * x - b);
  EXPECT_LT((x - x_ref).norm(), 1e-14 * x_ref.norm());
}

// The blocked LU (panels of 64, the updates right of a panel cut in two halves
// where 512 columns or more remain) against Eigen's double LU, and the digits of the
// LU and of the fused products (rows shared out among the threads) the same on 1, 2
// and 3 threads: the cuts are fixed by the sizes, never by the thread count.
TEST(DenseLU, BlockedLUIsAccurateAndTheSameOnAnyThreadCount) {
  const int n = 700;  // 11 panels, the first two cut in two (636 and 572 columns right of them)
  Eigen::MatrixXd J(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) J(i, j) = std::cos(0.37 * i * j + 0.1 * j) + (i == j ? 3.0 : 0.0);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0).array().sin();
  const Eigen::VectorXd x_ref = J.partialPivLu().solve(b);
  const int saved = omp_get_max_threads();
  std::vector<Eigen::VectorXd> x, Kx;
  const Eigen::SparseMatrix<double> A = gridMatrix(20, 16, 16);  // 5,120 rows: the parallel loop
  const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(A.rows(), -2.0, 1.0).array().sin();
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    groove::detail::DenseLU lu;
    lu.compute(J);
    x.push_back(lu.solve(b));
    Eigen::VectorXd Av, Bv;
    groove::detail::symmetricProducts(A, A, v, Av, Bv);
    Kx.push_back(Av);
  }
  omp_set_num_threads(saved);
  // In float (cond(J) = 3.4e4), as accurate as Eigen's float LU of the same matrix
  // (measured: 3.8e-4 against 1.0e-3; OpenBLAS's sgetrf of the whole matrix 9.5e-4).
  const Eigen::VectorXf xf = J.cast<float>().partialPivLu().solve(b.cast<float>());
  EXPECT_LT((x[0] - x_ref).norm(), (xf.cast<double>() - x_ref).norm());
  for (int t = 1; t < 3; ++t) {
    EXPECT_TRUE(x[t] == x[0]) << t + 1 << " threads";
    EXPECT_TRUE(Kx[t] == Kx[0]) << t + 1 << " threads";
  }
  EXPECT_LT((Kx[0] - A * v).norm(), 1e-13 * (A * v).norm());
}

// S = L L^T from the Schur factor's trailing block: block columns of 256, the last
// one partial (700 = 2 x 256 + 188), shared among threads (n >= 512), against
// Eigen's product, exactly symmetric, and the same to the bit on 1, 2 and 3 threads.
TEST(DenseKernels, TriangularGramMatchesEigenAndIsTheSameOnAnyThreadCount) {
  const int n = 700;
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = j; i < n; ++i) L(i, j) = std::sin(0.7 * i + 1.3 * j) + (i == j ? 2.0 : 0.0);
  const Eigen::MatrixXd S_ref = L * L.transpose();
  const int saved = omp_get_max_threads();
  std::vector<Eigen::MatrixXd> S;
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    S.push_back(groove::detail::triangularGram(L));
  }
  omp_set_num_threads(saved);
  EXPECT_LT((S[0] - S_ref).norm(), 1e-14 * S_ref.norm());
  EXPECT_TRUE(S[0] == S[0].transpose());
  for (int t = 1; t < 3; ++t) EXPECT_TRUE(S[t] == S[0]) << t + 1 << " threads";
  EXPECT_EQ(groove::detail::triangularGram(Eigen::MatrixXd(0, 0)).size(), 0);
}

// The integrator's fused products with K and C (one pass over their shared pattern)
// against Eigen's own products, and the pattern check that guards them.
// The sweeps' own triangular solves against Eigen's, in both precisions, on a
// lower triangle stored inside a taller panel (leading dimension > n), as in a
// supernode: the result to the precision's rounding of a well-conditioned solve.
template <class T>
void expectTriangularSolvesMatchEigen(double tol) {
  using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  using Vec = Eigen::Matrix<T, Eigen::Dynamic, 1>;
  for (int n : {1, 3, 17, 64, 131}) {
    const int lda = n + 7;
    Mat panel = Mat::Random(lda, n);
    for (int j = 0; j < n; ++j) panel(j, j) = T(4) + std::abs(panel(j, j));  // well conditioned
    const Mat L = panel.topRows(n).template triangularView<Eigen::Lower>();
    const Vec b = Vec::Random(n);
    Vec x = b, y = b;
    groove::detail::kernels::lowerSolve(n, panel.data(), lda, x.data());
    groove::detail::kernels::lowerTransposedSolve(n, panel.data(), lda, y.data());
    const Vec xe = L.template triangularView<Eigen::Lower>().solve(b);
    const Vec ye = L.transpose().template triangularView<Eigen::Upper>().solve(b);
    EXPECT_LE((x - xe).norm(), tol * xe.norm()) << "n " << n;
    EXPECT_LE((y - ye).norm(), tol * ye.norm()) << "n " << n;
  }
}

TEST(DenseKernels, TriangularSolvesMatchEigen) {
  expectTriangularSolvesMatchEigen<double>(1e-13);
  expectTriangularSolvesMatchEigen<float>(1e-5);
}

TEST(SparseUtil, FusedSymmetricProductsMatchEigen) {
  const Eigen::SparseMatrix<double> A = faceLastGrid();
  Eigen::SparseMatrix<double> B = A;
  for (int k = 0; k < B.nonZeros(); ++k) B.valuePtr()[k] *= 0.3 + 0.01 * (k % 5 == 0);
  B = Eigen::SparseMatrix<double>(B.selfadjointView<Eigen::Lower>());  // symmetric again
  B.makeCompressed();
  ASSERT_TRUE(groove::detail::samePattern(A, B));
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(A.rows(), -2.0, 1.0).array().sin();
  Eigen::VectorXd Ax, Bx;
  groove::detail::symmetricProducts(A, B, x, Ax, Bx);
  EXPECT_LT((Ax - A * x).norm(), 1e-14 * (A * x).norm());
  EXPECT_LT((Bx - B * x).norm(), 1e-14 * (B * x).norm());
  EXPECT_LT((groove::detail::symmetricProduct(A, x) - A * x).norm(), 1e-14 * (A * x).norm());
  const Eigen::SparseMatrix<double> G = gridMatrix(4, 4, 3);
  EXPECT_FALSE(groove::detail::samePattern(A, G));
}
