// Verification of the discretisation against exact and analytic solutions: the patch
// test, the bar wave speed and the Kelvin-Voigt decay rate of a mode.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <iostream>
#include <numbers>
#include <vector>

#include "box_mesh.hpp"
#include "fem_test_util.hpp"
#include "groove/solver/fem/assembly.hpp"
#include "groove/solver/fem/kelvin_voigt.hpp"

using namespace groove;
using namespace groove::fem;
using groove::testing::BoxSpec;

namespace {
constexpr double pi = std::numbers::pi;

// Consistent nodal tractions of a constant stress: each boundary triangle gives
// sigma (A n) / 3 to each vertex. Equals int grad N_a . sigma dV for a uniform sigma.
Eigen::VectorXd tractionLoad(const Mesh& mesh, const Eigen::Matrix3d& sigma) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(3 * mesh.numNodes());
  for (const auto& [name, tri] : mesh.faces)
    for (int k = 0; k < tri.rows(); ++k) {
      const Eigen::Vector3d x0 = mesh.nodes.row(tri(k, 0)), x1 = mesh.nodes.row(tri(k, 1)),
                            x2 = mesh.nodes.row(tri(k, 2));
      const Eigen::Vector3d An = 0.5 * (x1 - x0).cross(x2 - x0);
      for (int a = 0; a < 3; ++a) f.segment<3>(3 * tri(k, a)) += sigma * An / 3.0;
    }
  return f;
}

std::vector<char> boundaryNodes(const Mesh& mesh) {
  std::vector<char> on(mesh.numNodes(), 0);
  for (const auto& [name, tri] : mesh.faces)
    for (int k = 0; k < tri.size(); ++k) on[tri.data()[k]] = 1;
  return on;
}

// Patch test of the isotropic law `law` with matrix A (assembled) on an affine field.
void patchTest(const Mesh& mesh, const SparseMatrix& A, const Isotropic& law, const char* what) {
  Eigen::Matrix3d G;  // a general gradient: strain and rotation
  G << 0.3, -0.1, 0.25, 0.05, -0.2, 0.15, -0.35, 0.1, 0.4;
  const Eigen::VectorXd u = groove::testing::affineField(mesh, G, Eigen::Vector3d(0.1, -0.2, 0.3));
  const Eigen::Matrix3d eps = 0.5 * (G + G.transpose());
  const Eigen::Matrix3d sigma = law.two_mu * eps + law.lambda * eps.trace() * Eigen::Matrix3d::Identity();
  const Eigen::VectorXd f = A * u;
  const Eigen::VectorXd expected = tractionLoad(mesh, sigma);
  const double scale = expected.cwiseAbs().maxCoeff();
  const auto boundary = boundaryNodes(mesh);
  double interior = 0.0;
  int ninterior = 0;
  for (int n = 0; n < mesh.numNodes(); ++n)
    if (!boundary[n]) {
      interior = std::max(interior, f.segment<3>(3 * n).cwiseAbs().maxCoeff());
      ++ninterior;
    }
  const double residual = (f - expected).cwiseAbs().maxCoeff() / scale;
  std::cout << "[patch " << what << "] " << ninterior << " interior nodes, max |f_interior|/max|f| = "
            << interior / scale << ", max |K u - t|/max|t| = " << residual << "\n";
  EXPECT_GT(ninterior, 10);
  EXPECT_LT(interior / scale, 1e-12);
  EXPECT_LT(residual, 1e-12);
}

Mesh patchMesh() {
  BoxSpec s;
  s.hi = {1.0, 1.5, 1.2};
  s.cells = {4, 5, 4};
  s.jitter = 0.18;
  return groove::testing::boxMesh(s);
}

// A slender bar along y: length 8, cross-section 0.5 x 0.5.
constexpr double barLength = 8.0;
Mesh bar(int cross, int along, double jitter = 0.0) {
  BoxSpec s;
  s.hi = {0.5, barLength, 0.5};
  s.cells = {cross, along, cross};
  s.jitter = jitter;
  return groove::testing::boxMesh(s);
}

// The first axial mode of the free-free bar, cos(pi y / L) along y.
Eigen::VectorXd axialShape(const Mesh& mesh) {
  Eigen::VectorXd s = Eigen::VectorXd::Zero(3 * mesh.numNodes());
  for (int n = 0; n < mesh.numNodes(); ++n) s(3 * n + 1) = std::cos(pi * mesh.nodes(n, 1) / barLength);
  return s;
}

struct AxialMode {
  double omega;       ///< discrete angular frequency
  double projection;  ///< M-weighted cosine between the mode and cos(pi y/L) e_y
};

// Lowest-projection-winning eigenpair of K x = w^2 M x (dense, via M^-1/2 K M^-1/2).
AxialMode axialMode(const Mesh& mesh, const Material& mat) {
  const KelvinVoigt kv(mesh, mat);
  const Eigen::MatrixXd K(kv.stiffness());
  const Eigen::VectorXd m = kv.lumpedMass();
  const Eigen::VectorXd s = m.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd A = s.asDiagonal() * K * s.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
  // In the M^1/2-scaled space the target is M^1/2 phi.
  Eigen::VectorXd target = m.cwiseSqrt().cwiseProduct(axialShape(mesh));
  target.normalize();
  AxialMode best{0.0, 0.0};
  for (int k = 0; k < es.eigenvalues().size(); ++k) {
    const double p = std::abs(es.eigenvectors().col(k).dot(target));
    if (p > best.projection) best = {std::sqrt(std::max(0.0, es.eigenvalues()(k))), p};
  }
  return best;
}

Material barMaterial(double eta1) {
  Material m;
  m.E = 1.0;
  m.rho = 1.0;
  m.nu = 0.0;  // 1D-stress bar: the axial mode is exact 3D elasticity, c = sqrt(E/rho)
  m.eta1 = eta1;
  m.eta2 = eta1 * m.lameLambda() / (2.0 * m.lameMu());  // C = (eta1/E) K: here eta2 = 0
  return m;
}
}  // namespace

TEST(FemVerification, PatchTestStiffness) {
  const Mesh mesh = patchMesh();
  const Material m;  // paper values, nu = 0.34
  patchTest(mesh, assembleStiffness(mesh, m), Isotropic::elastic(m), "K");
}

TEST(FemVerification, PatchTestViscosity) {
  const Mesh mesh = patchMesh();
  Material m;
  m.eta2 = 1.1;  // eta2 != eta1, so that the two viscous terms are told apart
  patchTest(mesh, assembleViscosity(mesh, m), Isotropic::viscous(m), "C");
}

TEST(FemVerification, PatchTestMatrixFree) {
  // f_int(u, v) with affine u and v is the sum of the two traction sets.
  const Mesh mesh = patchMesh();
  Material m;
  m.eta2 = 1.1;
  const KelvinVoigt kv(mesh, m);
  Eigen::Matrix3d G, Gv;
  G << 0.3, -0.1, 0.25, 0.05, -0.2, 0.15, -0.35, 0.1, 0.4;
  Gv << -0.2, 0.3, 0.1, 0.0, 0.5, -0.25, 0.2, 0.1, -0.1;
  const Eigen::VectorXd u = groove::testing::affineField(mesh, G, Eigen::Vector3d(1.0, 2.0, 3.0));
  const Eigen::VectorXd v = groove::testing::affineField(mesh, Gv, Eigen::Vector3d(-1.0, 0.5, 0.0));
  auto stress = [](const Isotropic& law, const Eigen::Matrix3d& H) {
    const Eigen::Matrix3d e = 0.5 * (H + H.transpose());
    return Eigen::Matrix3d(law.two_mu * e + law.lambda * e.trace() * Eigen::Matrix3d::Identity());
  };
  const Eigen::VectorXd expected =
      tractionLoad(mesh, stress(Isotropic::elastic(m), G) + stress(Isotropic::viscous(m), Gv));
  const double residual = (kv.InternalForce(u, v) - expected).cwiseAbs().maxCoeff() / expected.cwiseAbs().maxCoeff();
  std::cout << "[patch f_int] max |f_int - t|/max|t| = " << residual << "\n";
  EXPECT_LT(residual, 1e-12);
}

TEST(FemVerification, BarWaveSpeedConvergesToSqrtEOverRho) {
  // Free-free bar, lowest axial mode: w = pi c / L with c = sqrt(E/rho) = 1. Lumped-mass
  // linear elements underestimate it by (k h)^2 / 24: second order, checked by refining.
  const Material mat = barMaterial(2.83);
  const double exact = pi * mat.waveSpeed() / barLength;
  std::vector<double> err;
  for (int n : {8, 16, 32}) {
    const AxialMode mode = axialMode(bar(2, n), mat);
    err.push_back(std::abs(mode.omega / exact - 1.0));
    std::cout << "[wave] " << n << " cells along: c_h/c - 1 = " << mode.omega / exact - 1.0
              << " (projection " << mode.projection << ")\n";
    // Not exactly 1: the Kuhn split lumps unequal masses across a cross-section.
    EXPECT_GT(mode.projection, 0.998);
  }
  EXPECT_LT(err[1], 0.01);
  EXPECT_LT(err[2], 0.01);
  const double order1 = std::log2(err[0] / err[1]), order2 = std::log2(err[1] / err[2]);
  std::cout << "[wave] observed orders " << order1 << ", " << order2 << "\n";
  EXPECT_GT(order1, 1.8);  // second order (measured 1.87, 1.91: pre-asymptotic from 2)
  EXPECT_GT(order2, order1 - 0.02);
  EXPECT_LT(order2, 2.1);
  // An unstructured-ish bar: the mode is no longer exactly axial, the speed still is.
  const AxialMode jittered = axialMode(bar(2, 16, 0.15), mat);
  std::cout << "[wave] jittered 16 cells: c_h/c - 1 = " << jittered.omega / exact - 1.0 << " (projection "
            << jittered.projection << ")\n";
  EXPECT_GT(jittered.projection, 0.99);
  EXPECT_LT(std::abs(jittered.omega / exact - 1.0), 0.01);
}

namespace {
// Eigenvalues s of M s^2 x + C s x + K x = 0 whose displacement is the axial mode,
// from the first-order form [0 I; -M^-1 K -M^-1 C].
std::vector<std::complex<double>> axialDampedEigenvalues(const Mesh& mesh, const Material& mat) {
  const KelvinVoigt kv(mesh, mat);
  const int n = kv.numDofs();
  const Eigen::VectorXd minv = kv.lumpedMass().cwiseInverse();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  A.topRightCorner(n, n).setIdentity();
  A.bottomLeftCorner(n, n) = -(minv.asDiagonal() * Eigen::MatrixXd(kv.stiffness()));
  A.bottomRightCorner(n, n) = -(minv.asDiagonal() * Eigen::MatrixXd(kv.viscosity()));
  Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  const Eigen::VectorXd m = kv.lumpedMass();
  Eigen::VectorXcd target = m.cwiseSqrt().cwiseProduct(axialShape(mesh)).cast<std::complex<double>>();
  target.normalize();
  std::vector<std::complex<double>> out;
  for (int k = 0; k < 2 * n; ++k) {
    Eigen::VectorXcd x = m.cwiseSqrt().cast<std::complex<double>>().cwiseProduct(es.eigenvectors().col(k).head(n));
    if (x.norm() == 0.0) continue;
    x.normalize();
    if (std::abs(target.dot(x)) > 0.999) out.push_back(es.eigenvalues()(k));
  }
  return out;
}
}  // namespace

TEST(FemVerification, KelvinVoigtDecayRateOfAnUnderdampedMode) {
  // C = c_r K with c_r = eta1/E (eta2/eta1 = lambda/2mu): the mode q'' + c_r w^2 q' + w^2 q = 0
  // decays at zeta w = c_r w^2/2 and oscillates at w sqrt(1 - zeta^2), w = pi c/L (continuum).
  const Material mat = barMaterial(2.83);  // paper eta1: zeta = 0.556 for this mode
  const double w = pi * mat.waveSpeed() / barLength, cr = mat.eta1 / mat.E;
  const double zeta = 0.5 * cr * w;
  ASSERT_LT(zeta, 1.0);
  const auto s = axialDampedEigenvalues(bar(1, 24), mat);
  ASSERT_EQ(s.size(), 2u);  // the conjugate pair
  const double decay = 0.5 * cr * w * w, damped = w * std::sqrt(1.0 - zeta * zeta);
  const double errDecay = -s[0].real() / decay - 1.0, errFreq = std::abs(s[0].imag()) / damped - 1.0;
  std::cout << "[decay] zeta = " << zeta << ": decay rate error " << errDecay << ", damped frequency error "
            << errFreq << "\n";
  EXPECT_LT(std::abs(errDecay), 0.01);
  EXPECT_LT(std::abs(errFreq), 0.01);
  EXPECT_NEAR(s[0].real(), s[1].real(), 1e-9 * decay);
}

TEST(FemVerification, KelvinVoigtDecayRatesOfAnOverdampedMode) {
  // zeta > 1 (the paper's material is overdamped for short modes): two real decay rates
  // w (zeta -+ sqrt(zeta^2 - 1)).
  const Material mat = barMaterial(8.0);
  const double w = pi * mat.waveSpeed() / barLength, cr = mat.eta1 / mat.E;
  const double zeta = 0.5 * cr * w;
  ASSERT_GT(zeta, 1.0);
  auto s = axialDampedEigenvalues(bar(1, 24), mat);
  ASSERT_EQ(s.size(), 2u);
  std::sort(s.begin(), s.end(), [](auto a, auto b) { return a.real() > b.real(); });
  const double slow = w * (zeta - std::sqrt(zeta * zeta - 1.0)), fast = w * (zeta + std::sqrt(zeta * zeta - 1.0));
  std::cout << "[decay] zeta = " << zeta << ": slow rate error " << -s[0].real() / slow - 1.0
            << ", fast rate error " << -s[1].real() / fast - 1.0 << "\n";
  EXPECT_NEAR(s[0].imag(), 0.0, 1e-9);
  EXPECT_NEAR(-s[0].real() / slow, 1.0, 0.01);
  EXPECT_NEAR(-s[1].real() / fast, 1.0, 0.01);
}
