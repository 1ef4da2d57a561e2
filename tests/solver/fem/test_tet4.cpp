// Element kernels of fem/tet4.hpp on single tetrahedra.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <stdexcept>

#include "groove/solver/fem/tet4.hpp"

using namespace groove;
using namespace groove::fem;

namespace {
Tet4Coords skewTet() {
  Tet4Coords x;
  x << 0.1, -0.2, 0.05, 1.3, 0.1, -0.1, 0.2, 0.9, 0.3, -0.1, 0.3, 1.1;
  return x;
}
Material material() { return Material{2.5, 0.3, 1.2, 0.7, 0.4}; }
}  // namespace

TEST(FemTet4, ReferenceVolumeAndGradients) {
  Tet4Coords x = Tet4Coords::Zero();
  x(1, 0) = x(2, 1) = x(3, 2) = 1.0;
  EXPECT_DOUBLE_EQ(tet4Volume(x), 1.0 / 6.0);
  Tet4Grad expected;
  expected << -1, -1, -1, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  EXPECT_LT((tet4Gradients(x) - expected).norm(), 1e-15);
}

TEST(FemTet4, GradientsReproduceLinearFields) {
  const Tet4Coords x = skewTet();
  const Tet4Grad g = tet4Gradients(x);
  // sum_a g_a = 0 (constants) and sum_a x_a g_a^T = I (linear fields).
  EXPECT_LT(g.colwise().sum().norm(), 1e-14);
  EXPECT_LT((x.transpose() * g - Eigen::Matrix3d::Identity()).norm(), 1e-14);
}

TEST(FemTet4, DegenerateAndInvertedElementsThrow) {
  Tet4Coords x = skewTet();
  Tet4Coords flat = x;
  flat.row(3) = (x.row(1) + x.row(2)) / 2.0;  // four coplanar nodes
  EXPECT_THROW(tet4Gradients(flat), std::invalid_argument);
  Tet4Coords inverted = x;
  inverted.row(2).swap(inverted.row(3));
  EXPECT_LT(tet4Volume(inverted), 0.0);
  EXPECT_THROW(tet4Gradients(inverted), std::invalid_argument);
}

TEST(FemTet4, ElementMatrixIsStressTimesGradient) {
  // K_e u = V sigma(eps(u)) g_a for any u: an independent check of the index algebra.
  const Tet4Coords x = skewTet();
  const Material m = material();
  const Tet4Grad g = tet4Gradients(x);
  const Tet4Vector u = Tet4Vector::LinSpaced(12, -1.0, 2.0).array().sin();
  const Eigen::Matrix3d eps = tet4Strain(g, u);
  const Eigen::Matrix3d sigma = 2.0 * m.lameMu() * eps + m.lameLambda() * eps.trace() * Eigen::Matrix3d::Identity();
  Tet4Vector f;
  for (int a = 0; a < 4; ++a) f.segment<3>(3 * a) = tet4Volume(x) * sigma * g.row(a).transpose();
  EXPECT_LT((tet4Stiffness(x, m) * u - f).norm(), 1e-13 * f.norm());
  // The viscous matrix is the same form with 2 mu -> eta1, lambda -> eta2.
  const Eigen::Matrix3d sv = m.eta1 * eps + m.eta2 * eps.trace() * Eigen::Matrix3d::Identity();
  for (int a = 0; a < 4; ++a) f.segment<3>(3 * a) = tet4Volume(x) * sv * g.row(a).transpose();
  EXPECT_LT((tet4Viscosity(x, m) * u - f).norm(), 1e-13 * f.norm());
}

TEST(FemTet4, ElementStiffnessHasSixRigidModes) {
  const Tet4Matrix K = tet4Stiffness(skewTet(), material());
  EXPECT_LT((K - K.transpose()).norm(), 1e-14 * K.norm());
  Eigen::SelfAdjointEigenSolver<Tet4Matrix> es(K);
  const auto& l = es.eigenvalues();  // ascending
  for (int k = 0; k < 6; ++k) EXPECT_LT(std::abs(l(k)), 1e-12 * l(11)) << k;
  EXPECT_GT(l(6), 1e-3 * l(11));
}
