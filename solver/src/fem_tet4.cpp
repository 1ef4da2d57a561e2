#include "groove/solver/fem/tet4.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace groove::fem {

namespace {
Eigen::Matrix3d edges(const Tet4Coords& x) {
  Eigen::Matrix3d J;  // columns x1-x0, x2-x0, x3-x0
  for (int k = 0; k < 3; ++k) J.col(k) = (x.row(k + 1) - x.row(0)).transpose();
  return J;
}
}  // namespace

double tet4Volume(const Tet4Coords& x) { return edges(x).determinant() / 6.0; }

Tet4Grad tet4Gradients(const Tet4Coords& x) {
  const Eigen::Matrix3d J = edges(x);
  const double det = J.determinant();
  const double h = J.colwise().norm().maxCoeff();
  if (!(det > 1e-14 * h * h * h)) throw std::invalid_argument("tet4Gradients: degenerate or inverted tetrahedron");
  // N_k = (J^-1 (x - x0))_k for k = 1..3 and N_0 = 1 - sum: rows of J^-1 are grad N_1..3.
  const Eigen::Matrix3d Jinv = J.inverse();
  Tet4Grad g;
  g.bottomRows<3>() = Jinv;
  g.row(0) = -Jinv.colwise().sum();
  return g;
}

Tet4Matrix tet4Matrix(const Tet4Grad& g, double volume, const Isotropic& law) {
  const double mu = 0.5 * law.two_mu;
  const Eigen::Matrix4d gg = g * g.transpose();  // g_a . g_b
  Tet4Matrix A;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) {
      // 3x3 block: mu (g_a.g_b I + g_b g_a^T) + lambda g_a g_b^T
      Eigen::Matrix3d blk = mu * g.row(b).transpose() * g.row(a) + law.lambda * g.row(a).transpose() * g.row(b);
      blk.diagonal().array() += mu * gg(a, b);
      A.block<3, 3>(3 * a, 3 * b) = volume * blk;
    }
  return A;
}

Tet4Matrix tet4Stiffness(const Tet4Coords& x, const Material& m) {
  return tet4Matrix(tet4Gradients(x), tet4Volume(x), Isotropic::elastic(m));
}

Tet4Matrix tet4Viscosity(const Tet4Coords& x, const Material& m) {
  return tet4Matrix(tet4Gradients(x), tet4Volume(x), Isotropic::viscous(m));
}

Eigen::Matrix3d tet4Strain(const Tet4Grad& g, const Tet4Vector& u) {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();  // H_ij = du_i/dx_j
  for (int a = 0; a < 4; ++a) H += u.segment<3>(3 * a) * g.row(a);
  return 0.5 * (H + H.transpose());
}

}  // namespace groove::fem
