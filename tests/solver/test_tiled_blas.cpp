// TiledBlas: CHOLMOD's dense kernels in tiles fixed by size. Checked against the
// BLAS's own kernels (the same operation, another order of sums) and between 1 and 2
// threads (the same bits), on operands of several tiles with ragged edges.
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Dense>
#include <functional>

#include "../../solver/src/tiled_blas.hpp"

extern "C" {
void dgemm_(const char*, const char*, const int*, const int*, const int*, const double*, const double*,
            const int*, const double*, const int*, const double*, double*, const int*);
void dsyrk_(const char*, const char*, const int*, const int*, const double*, const double*, const int*,
            const double*, double*, const int*);
void dtrsm_(const char*, const char*, const char*, const char*, const int*, const int*, const double*,
            const double*, const int*, double*, const int*);
void dpotrf_(const char*, const int*, double*, const int*, int*);
}

namespace {

using groove::detail::TiledBlas;
using Eigen::MatrixXd;

// op on the BLAS's own kernels, tiled on 1 thread and tiled on 2: the tiled results
// the same bits, and within `tol` (relative, max norm) of the BLAS's.
void expectTiledAgrees(const std::function<MatrixXd()>& op, double tol) {
  const MatrixXd plain = op();
  const int threads = omp_get_max_threads();
  MatrixXd tiled[2];
  const long calls = TiledBlas::tiledCalls();
  for (int t : {1, 2}) {
    omp_set_num_threads(t);
    const TiledBlas on;
    tiled[t - 1] = op();
  }
  omp_set_num_threads(threads);
  EXPECT_GT(TiledBlas::tiledCalls(), calls) << "the kernels were not tiled";
  EXPECT_TRUE((tiled[0].array() == tiled[1].array()).all()) << "1 and 2 threads differ";
  EXPECT_LE((tiled[0] - plain).lpNorm<Eigen::Infinity>(), tol * plain.lpNorm<Eigen::Infinity>());
}

MatrixXd spd(int n) {
  const MatrixXd R = MatrixXd::Random(n, n);
  return R * R.transpose() + n * MatrixXd::Identity(n, n);
}

TEST(TiledBlas, GemmOfEveryTransposeIsTheBlassProductToRoundOff) {
  const int m = 600, n = 530, k = 300;
  for (const char* ta : {"N", "T"})
    for (const char* tb : {"N", "C"}) {
      const bool tra = *ta != 'N', trb = *tb != 'N';
      const MatrixXd A = tra ? MatrixXd::Random(k, m) : MatrixXd::Random(m, k);
      const MatrixXd B = trb ? MatrixXd::Random(n, k) : MatrixXd::Random(k, n);
      const MatrixXd C0 = MatrixXd::Random(m, n);
      const double alpha = -0.7, beta = 0.3;
      const int lda = int(A.rows()), ldb = int(B.rows());
      expectTiledAgrees(
          [&] {
            MatrixXd C = C0;
            dgemm_(ta, tb, &m, &n, &k, &alpha, A.data(), &lda, B.data(), &ldb, &beta, C.data(), &m);
            return C;
          },
          1e-14);
    }
}

TEST(TiledBlas, SyrkFillsTheLowerTriangleAndLeavesTheUpper) {
  const int n = 700, k = 260;
  for (const char* trans : {"N", "T"}) {
    const MatrixXd A = *trans == 'N' ? MatrixXd::Random(n, k) : MatrixXd::Random(k, n);
    const MatrixXd C0 = MatrixXd::Random(n, n);
    const double alpha = -1.0, beta = 1.0;
    const int lda = int(A.rows());
    expectTiledAgrees(
        [&] {
          MatrixXd C = C0;
          dsyrk_("L", trans, &n, &k, &alpha, A.data(), &lda, &beta, C.data(), &n);
          return C;
        },
        1e-14);
    MatrixXd C = C0;
    {
      const TiledBlas on;
      dsyrk_("L", trans, &n, &k, &alpha, A.data(), &lda, &beta, C.data(), &n);
    }
    const MatrixXd AAt = *trans == 'N' ? MatrixXd(A * A.transpose()) : MatrixXd(A.transpose() * A);
    const MatrixXd want = C0 - AAt;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if (i >= j)
          ASSERT_NEAR(C(i, j), want(i, j), 1e-12 * k) << i << "," << j;
        else
          ASSERT_EQ(C(i, j), C0(i, j)) << "the upper triangle changed at " << i << "," << j;
  }
}

TEST(TiledBlas, TrsmSolvesOnBothSides) {
  const int nt = 400, other = 650;
  const MatrixXd L = spd(nt).llt().matrixL();
  const double alpha = 2.0;
  for (const char* side : {"R", "L"}) {
    const bool right = *side == 'R';
    const int m = right ? other : nt, n = right ? nt : other;
    const MatrixXd B0 = MatrixXd::Random(m, n);
    expectTiledAgrees(
        [&] {
          MatrixXd B = B0;
          dtrsm_(side, "L", "T", "N", &m, &n, &alpha, L.data(), &nt, B.data(), &m);
          return B;
        },
        1e-13);
    MatrixXd X = B0;
    {
      const TiledBlas on;
      dtrsm_(side, "L", "T", "N", &m, &n, &alpha, L.data(), &nt, X.data(), &m);
    }
    const MatrixXd back = right ? MatrixXd(X * L.transpose()) : MatrixXd(L.transpose() * X);
    EXPECT_LE((back - alpha * B0).lpNorm<Eigen::Infinity>(), 1e-12 * B0.lpNorm<Eigen::Infinity>() * nt);
  }
}

TEST(TiledBlas, PotrfFactorsAndReportsTheFailingColumnAsTheBlasDoes) {
  const int n = 777;  // 4 tile columns, the last ragged
  const MatrixXd A = spd(n);
  expectTiledAgrees(
      [&] {
        MatrixXd F = A;
        int info = -1;
        dpotrf_("L", &n, F.data(), &n, &info);
        EXPECT_EQ(info, 0);
        return MatrixXd(F.triangularView<Eigen::Lower>());
      },
      1e-13);
  MatrixXd F = A;
  int info = -1;
  {
    const TiledBlas on;
    dpotrf_("L", &n, F.data(), &n, &info);
  }
  ASSERT_EQ(info, 0);
  const MatrixXd Lf = F.triangularView<Eigen::Lower>();
  EXPECT_LE((Lf * Lf.transpose() - A).lpNorm<Eigen::Infinity>(), 1e-13 * A.lpNorm<Eigen::Infinity>());

  // Not positive definite in the third tile column: the same column as the BLAS's.
  MatrixXd Bad = A;
  Bad(600, 600) = -1e6;
  int want = 0, got = 0;
  MatrixXd W = Bad;
  dpotrf_("L", &n, W.data(), &n, &want);
  {
    const TiledBlas on;
    dpotrf_("L", &n, Bad.data(), &n, &got);
  }
  EXPECT_EQ(want, 601);
  EXPECT_EQ(got, want);
}

}  // namespace
