// The time order of the implicit TR-BDF2 integrator on the 3D block: frictionless
// Kelvin-Voigt creep of the flat block under a step load P_ext on its top, from rest.
// The bottom slides freely (mu ~ 1e-9), the plate holds u_y = 0 on y = 0 and the
// symmetry face u_x = 0 on x = W/2: all compatible with a homogeneous uniaxial stress
// sigma_zz = -P, which linear tetrahedra represent exactly. So the only error is the
// time error, and the quasi-static creep (inertia made negligible by a small rho) has
// the exact solution
//   eps_zz(t) = -(2P/3) (1+nu)/E (1 - exp(-t/tau_d)) - (P/3) (1-2nu)/E (1 - exp(-t/tau_v)),
//   tau_d = eta1 (1+nu) / E,  tau_v = (eta1 + 3 eta2) (1-2nu) / E,
// (deviatoric and volumetric Kelvin-Voigt units), u_z(top) = eps_zz H.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "groove/geometry/generator.hpp"
#include "groove/solver/implicit_integrator.hpp"
#include "groove/solver/relaxation.hpp"

using namespace groove;

namespace {

struct Creep {
  Material mat;
  Loading load;
  BlockModel block;
  explicit Creep(double rho)
      : mat(material(rho)), load(loading()), block(mesh(), design(), mat, frictionless(), load) {}

  static GrooveDesign design() {
    GrooveDesign g;
    g.L = 1;
    g.phi = 0;
    g.depth = 0;
    return g;
  }
  static Mesh mesh() {
    MeshOptions o;
    o.dx = 0.25;
    o.half = true;
    return generateMesh(design(), o);
  }
  static Material material(double rho) {
    Material m;
    m.rho = rho;
    return m;
  }
  static Friction frictionless() {
    Friction f;
    f.mu_s = 2e-9;
    f.mu_k = 1e-9;
    return f;
  }
  static Loading loading() {
    Loading l;
    l.V = 1e-12;  // the plate stands still (U = 1e-12 T)
    return l;
  }

  // The exact quasi-static u_z of the top at t.
  double exactTop(double t) const {
    const double P = load.pext, E = mat.E, nu = mat.nu;
    const double tau_d = mat.eta1 * (1 + nu) / E, tau_v = (mat.eta1 + 3 * mat.eta2) * (1 - 2 * nu) / E;
    return -(2 * P / 3) * (1 + nu) / E * (1 - std::exp(-t / tau_d)) -
           (P / 3) * (1 - 2 * nu) / E * (1 - std::exp(-t / tau_v));
  }

  // Fixed steps h from rest, the load just applied, to T; returns the displacement.
  Eigen::VectorXd run(double h, double T) const {
    RelaxationResult rest;
    rest.u = Eigen::VectorXd::Zero(block.numDofs());
    rest.f_z = Eigen::VectorXd::Zero(block.contact().nodes.size());
    rest.f_t = Eigen::MatrixX2d::Zero(block.contact().nodes.size(), 2);
    rest.state.assign(block.contact().nodes.size(), ContactState::Stuck);
    // At rest under the load just applied: M a = f_p on every dof that is free to move
    // (the plate's u_y, the symmetry face's u_x and the closed contact's u_z are held).
    rest.a = block.pressureForce().cwiseQuotient(block.mass());
    for (int k = 0; k < block.numDofs(); ++k)
      if (block.constraintMask()[k] != DofConstraint::Free) rest.a[k] = 0;
    for (int n : block.contact().nodes) rest.a[3 * n + 2] = 0;
    ImplicitOptions o;
    o.fixed_dt = h;
    o.newton_tol = 1e-8;  // Newton's error (relative to max |v|) far below the time error
    o.single_solves = false;  // and its solves in double precision, which that needs
    ImplicitIntegrator im(block, rest, o);
    while (im.t() < T - 1e-12 && !im.failed()) {
      im.step();
      EXPECT_EQ(im.lastDt(), h);
    }
    EXPECT_FALSE(im.failed()) << im.diagnose();
    EXPECT_EQ(im.stats().rejected, 0);
    EXPECT_NEAR(im.t(), T, 1e-12);
    return im.u();
  }

  // The mean u_z of the top nodes (all equal in the homogeneous creep).
  double top(const Eigen::VectorXd& u) const {
    const TriArray& t = block.mesh().faces.at(group::top);
    double s = 0;
    for (int r = 0; r < t.rows(); ++r)
      for (int k = 0; k < 3; ++k) s += u[3 * t(r, k) + 2];
    return s / (3.0 * t.rows());
  }
};

// The step sizes of both sequences: from 1/14 to 1/110 of the retardation times
// (tau_d = 3.79, tau_v = 3.62), the asymptotic range (measured: orders 2.004, 2.002,
// 2.001; with a start at a = 0 instead of M^-1 f_p they drop to 1.0).
const double kSteps[] = {0.2, 0.1, 0.05, 0.025};
constexpr double kT = 2.0;

TEST(CreepOrder, TrBdf2IsSecondOrderAgainstTheExactCreep) {
  // rho = 1e-6: inertia changes the response by ~rho H^2 / (E tau^2), 1e-7 of it, far
  // below the time errors (1e-7 .. 1e-9 of u_z at these steps).
  const Creep c(1e-6);
  const double exact = c.exactTop(kT);
  std::vector<double> err;
  for (double h : kSteps) err.push_back(std::abs(c.top(c.run(h, kT)) - exact));
  for (std::size_t i = 0; i + 1 < err.size(); ++i) {
    const double order = std::log2(err[i] / err[i + 1]);
    std::printf("h %.4g: |u_z - exact| = %.3e, observed order %.3f\n", kSteps[i + 1], err[i + 1], order);
    // 2 +- 0.2: tells second order from first (1.0, an inconsistent start) and third.
    EXPECT_NEAR(order, 2.0, 0.2) << "h " << kSteps[i] << " -> " << kSteps[i + 1];
  }
  // and it converges to the exact creep, not to something else
  EXPECT_LT(err.back(), 1e-5 * std::abs(exact));
}

TEST(CreepOrder, TrBdf2IsSecondOrderWithInertiaByRichardson) {
  // rho = 1: no closed form; successive differences of the whole displacement field
  // shrink by 2^p.
  const Creep c(1.0);
  std::vector<Eigen::VectorXd> u;
  for (double h : kSteps) u.push_back(c.run(h, kT));
  for (std::size_t i = 0; i + 2 < u.size(); ++i) {
    const double d1 = (u[i] - u[i + 1]).cwiseAbs().maxCoeff(), d2 = (u[i + 1] - u[i + 2]).cwiseAbs().maxCoeff();
    const double order = std::log2(d1 / d2);
    std::printf("h %.4g: max |u_h - u_2h| = %.3e, observed order %.3f\n", kSteps[i + 2], d2, order);
    EXPECT_NEAR(order, 2.0, 0.2) << "h " << kSteps[i + 1] << " -> " << kSteps[i + 2];
  }
}

}  // namespace
