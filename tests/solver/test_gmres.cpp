// GMRES (solver/src/gmres.hpp, private to the solver: the krylov face method's
// linear solver) against direct solves of nonsymmetric systems.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "../../solver/src/gmres.hpp"

using groove::detail::gmres;

namespace {
// A nonsymmetric, well-conditioned system of the face Jacobian's kind: a symmetric
// positive definite part and a nonsymmetric perturbation.
Eigen::MatrixXd faceLike(int n, unsigned seed) {
  std::srand(seed);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Random(n, n);
  return R * R.transpose() / n + Eigen::MatrixXd::Identity(n, n) + 0.1 * Eigen::MatrixXd::Random(n, n);
}
}  // namespace

TEST(Gmres, WithAnExactPreconditionerItConvergesInOneIteration) {
  const Eigen::MatrixXd A = faceLike(60, 1);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(60);
  Eigen::VectorXd x;
  const auto r = gmres([&](const Eigen::VectorXd& v) { return (A * v).eval(); },
                       [&](const Eigen::VectorXd& v) { return lu.solve(v).eval(); }, b, x, 1e-10, 20);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_LT((A * x - b).norm(), 1e-10 * b.norm());
}

// A stale preconditioner P (the LU of a matrix 5% away in norm, as the face Jacobian
// drifts between refreshes): GMRES's residual is at most that of the preconditioned
// Richardson iteration, q^k with q = |I - A P|, so it converges to 1e-8 within
// log(1e-8) / log(q) iterations; its true residual is the recurrence's; an iteration
// bound too small is reported as not converged.
TEST(Gmres, AStalePreconditionerConvergesWithinTheRichardsonBound) {
  const int n = 80;
  const Eigen::MatrixXd A = faceLike(n, 2);
  std::srand(3);
  Eigen::MatrixXd E = Eigen::MatrixXd::Random(n, n);
  E *= 0.05 * A.operatorNorm() / E.operatorNorm();
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A + E);
  const double q = (Eigen::MatrixXd::Identity(n, n) - A * lu.inverse()).operatorNorm();
  ASSERT_LT(q, 0.5);
  const int bound = int(std::ceil(std::log(1e-8) / std::log(q)));
  const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
  auto apply = [&](const Eigen::VectorXd& v) { return (A * v).eval(); };
  auto precondition = [&](const Eigen::VectorXd& v) { return lu.solve(v).eval(); };
  Eigen::VectorXd x;
  const auto r = gmres(apply, precondition, b, x, 1e-8, 30);
  ASSERT_TRUE(r.converged);
  EXPECT_LE(r.iterations, bound) << "q = " << q;
  const double true_residual = (A * x - b).norm() / b.norm();
  EXPECT_LT(true_residual, 1e-8 * 10);
  EXPECT_NEAR(true_residual, r.relative_residual, 1e-9);
  EXPECT_LT((x - A.partialPivLu().solve(b)).norm(), 1e-6 * x.norm());
  Eigen::VectorXd y;
  const auto short_run = gmres(apply, precondition, b, y, 1e-14, 2);
  EXPECT_FALSE(short_run.converged);
  EXPECT_EQ(short_run.iterations, 2);
  EXPECT_GT(short_run.relative_residual, 1e-14);
  EXPECT_LT((A * y - b).norm(), b.norm());  // the best in its subspace: better than x = 0
}

TEST(Gmres, AZeroRightHandSideGivesZero) {
  const Eigen::MatrixXd A = faceLike(10, 4);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(10);
  const auto r = gmres([&](const Eigen::VectorXd& v) { return (A * v).eval(); },
                       [&](const Eigen::VectorXd& v) { return v; }, Eigen::VectorXd::Zero(10), x, 1e-10, 5);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(x.norm(), 0.0);
}
