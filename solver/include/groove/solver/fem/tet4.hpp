#pragma once
// Linear tetrahedron (Tet4) kernels: shape-function gradients, volume and the element
// matrices of an isotropic rate or strain law (DESIGN.md section 1).
//
// Vocabulary (shared by every fem/ header, after GooseFEM):
//   elemcoor  Tet4Coords  4 x 3, row a = coordinates of local node a
//   elemgrad  Tet4Grad    4 x 3, row a = grad N_a (constant on a linear tet)
//   elemvec   Tet4Vector  12, local dof 3 a + i (node a, component i)
//   elemmat   Tet4Matrix  12 x 12, on the same local dofs
//
// One kernel serves both Kelvin-Voigt parts: sigma = 2 mu eps + lambda tr(eps) I is the
// elastic law with the Lame constants, and the viscous law sigma_V = eta1 deps/dt +
// eta2 tr(deps/dt) I is the same form with 2 mu -> eta1, lambda -> eta2.
#include <Eigen/Core>

#include "groove/core/physics.hpp"

namespace groove::fem {

using Tet4Coords = Eigen::Matrix<double, 4, 3, Eigen::RowMajor>;
using Tet4Grad = Eigen::Matrix<double, 4, 3, Eigen::RowMajor>;
using Tet4Vector = Eigen::Matrix<double, 12, 1>;
using Tet4Matrix = Eigen::Matrix<double, 12, 12>;

/// Coefficients of an isotropic law sigma = two_mu eps + lambda tr(eps) I.
struct Isotropic {
  double two_mu = 0.0;  ///< 2 mu (elastic, = E/(1+nu)) or eta1 (viscous)
  double lambda = 0.0;  ///< lambda (elastic) or eta2 (viscous)

  /// The elastic part of the Kelvin-Voigt material: 2 mu = E/(1+nu), lambda.
  static Isotropic elastic(const Material& m) { return {2.0 * m.lameMu(), m.lameLambda()}; }
  /// The viscous part: 2 mu -> eta1, lambda -> eta2.
  static Isotropic viscous(const Material& m) { return {m.eta1, m.eta2}; }
};

/// Signed volume det[x1-x0, x2-x0, x3-x0] / 6; positive for the orientation of mesh.hpp.
double tet4Volume(const Tet4Coords& x);

/// Gradients of the four linear shape functions. Throws std::invalid_argument for a
/// degenerate or inverted element (volume <= 1e-14 |edge|^3), which would otherwise
/// turn into a silent negative stiffness.
Tet4Grad tet4Gradients(const Tet4Coords& x);

/// Element matrix of sigma = two_mu eps + lambda tr(eps) I:
/// A_(ai)(bj) = V [ mu (delta_ij g_a.g_b + g_aj g_bi) + lambda g_ai g_bj ], mu = two_mu/2.
Tet4Matrix tet4Matrix(const Tet4Grad& g, double volume, const Isotropic& law);

/// Element stiffness K_e and viscosity matrix C_e of a Kelvin-Voigt material.
Tet4Matrix tet4Stiffness(const Tet4Coords& x, const Material& m);
Tet4Matrix tet4Viscosity(const Tet4Coords& x, const Material& m);

/// Symmetric displacement (or velocity) gradient sym(sum_a u_a g_a^T) of an element.
Eigen::Matrix3d tet4Strain(const Tet4Grad& g, const Tet4Vector& u);

}  // namespace groove::fem
