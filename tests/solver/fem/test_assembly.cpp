// Global assembly (fem/assembly.hpp) and the matrix-free operator (fem/kelvin_voigt.hpp).
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Dense>

#include "box_mesh.hpp"
#include "fem_test_util.hpp"
#include "groove/core/parameter.hpp"
#include "groove/solver/fem/assembly.hpp"
#include "groove/solver/fem/kelvin_voigt.hpp"

using namespace groove;
using namespace groove::fem;
using groove::testing::BoxSpec;

namespace {
Mesh jitteredBox(std::array<int, 3> cells, double jitter = 0.15) {
  BoxSpec s;
  s.lo = {0.0, 0.0, 0.0};
  s.hi = {1.0, 2.0, 0.8};
  s.cells = cells;
  s.jitter = jitter;
  return groove::testing::boxMesh(s);
}
Material paper() { return Material{}; }  // E = rho = 1, nu = 0.34, eta1 = eta2 = 2.83

// Restores the OpenMP thread count when a test ends.
struct Threads {
  int saved = omp_get_max_threads();
  ~Threads() { omp_set_num_threads(saved); }
};
}  // namespace

TEST(FemAssembly, LumpedMassSumsToRhoTimesVolume) {
  const Mesh mesh = jitteredBox({3, 4, 2});
  const double rho = 2.7;
  const Eigen::VectorXd m = lumpedMass(mesh, rho);
  EXPECT_NEAR(meshVolume(mesh), 1.6, 1e-13);  // jitter keeps the box faces planar
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(m(Eigen::seq(c, Eigen::last, 3)).sum(), rho * 1.6, 1e-12) << c;
  EXPECT_GT(m.minCoeff(), 0.0);
  Material mat = paper();
  mat.rho = rho;
  EXPECT_LT((KelvinVoigt(mesh, mat).lumpedMass() - m).norm(), 1e-14);
}

TEST(FemAssembly, PressureLoadTotalIsPressureTimesArea) {
  const Mesh mesh = jitteredBox({3, 4, 2});
  const double p = 0.003;
  const Eigen::VectorXd f = pressureLoad(mesh, group::top, p);
  EXPECT_NEAR(faceArea(mesh, group::top), 2.0, 1e-14);
  const Eigen::Vector3d total(f(Eigen::seq(0, Eigen::last, 3)).sum(), f(Eigen::seq(1, Eigen::last, 3)).sum(),
                              f(Eigen::seq(2, Eigen::last, 3)).sum());
  EXPECT_NEAR(total(2), -p * 2.0, 1e-16);
  EXPECT_NEAR(total(0), 0.0, 1e-17);
  EXPECT_NEAR(total(1), 0.0, 1e-17);
  // Only top nodes are loaded, only along z, each by p A/3 of its triangles (all > 0).
  for (int n = 0; n < mesh.numNodes(); ++n) {
    EXPECT_EQ(f(3 * n), 0.0);
    EXPECT_EQ(f(3 * n + 1), 0.0);
    if (mesh.nodes(n, 2) != 0.8) EXPECT_EQ(f(3 * n + 2), 0.0);
    else EXPECT_LT(f(3 * n + 2), 0.0);
  }
  EXPECT_THROW(pressureLoad(mesh, "no-such-group", p), std::out_of_range);
}

TEST(FemAssembly, MatricesSymmetricPsdWithSixZeroEigenvalues) {
  const Mesh mesh = jitteredBox({2, 2, 2});  // 27 nodes, 81 dofs, free
  for (const SparseMatrix& A : {assembleStiffness(mesh, paper()), assembleViscosity(mesh, paper())}) {
    const Eigen::MatrixXd D(A);
    EXPECT_LT((D - D.transpose()).cwiseAbs().maxCoeff(), 1e-15 * D.cwiseAbs().maxCoeff());  // round-off only
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(D);
    const Eigen::VectorXd& l = es.eigenvalues();
    const double lmax = l(l.size() - 1);
    for (int k = 0; k < 6; ++k) EXPECT_LT(std::abs(l(k)), 1e-12 * lmax) << k;
    EXPECT_GT(l(6), 1e-4 * lmax);  // the seventh is a real deformation mode
    EXPECT_GT(l.minCoeff(), -1e-12 * lmax);
  }
}

TEST(FemAssembly, RigidBodyMotionsCarryNoForce) {
  const Mesh mesh = jitteredBox({3, 4, 2});
  const SparseMatrix K = assembleStiffness(mesh, paper());
  const SparseMatrix C = assembleViscosity(mesh, paper());
  const KelvinVoigt kv(mesh, paper());
  const Eigen::MatrixXd R = groove::testing::rigidModes(mesh);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(kv.numDofs());
  for (int k = 0; k < 6; ++k) {
    const Eigen::VectorXd r = R.col(k);
    const double scale = r.norm();
    EXPECT_LT((K * r).norm(), 1e-13 * K.norm() * scale) << k;
    EXPECT_LT((C * r).norm(), 1e-13 * C.norm() * scale) << k;
    EXPECT_LT(kv.InternalForce(r, r).norm(), 1e-13 * (K.norm() + C.norm()) * scale) << k;
    EXPECT_LT(std::abs(kv.elasticEnergy(r)), 1e-26 * K.norm() * scale * scale) << k;
  }
}

TEST(FemAssembly, MatrixFreeForceEqualsAssembledMatrices) {
  Threads restore;
  const Mesh mesh = jitteredBox({4, 5, 3});
  const KelvinVoigt kv(mesh, paper());
  // Independent paths: element matrices (tet4Matrix) in a sparse gather vs. stresses.
  const SparseMatrix K = assembleStiffness(mesh, paper());
  const SparseMatrix C = assembleViscosity(mesh, paper());
  const Eigen::VectorXd u = Eigen::VectorXd::Random(kv.numDofs());
  const Eigen::VectorXd v = Eigen::VectorXd::Random(kv.numDofs());
  const Eigen::VectorXd ref = K * u + C * v;
  Eigen::VectorXd f1, f2;
  omp_set_num_threads(1);
  kv.internalForce(u, v, f1);
  const SparseMatrix K1 = kv.stiffness();
  omp_set_num_threads(2);
  kv.internalForce(u, v, f2);
  const SparseMatrix K2 = kv.stiffness();
  EXPECT_LT((f1 - ref).norm(), 1e-12 * ref.norm());
  EXPECT_LT((f2 - ref).norm(), 1e-12 * ref.norm());
  EXPECT_EQ((f1 - f2).cwiseAbs().maxCoeff(), 0.0);  // bitwise independent of the thread count
  EXPECT_EQ(Eigen::MatrixXd(K1 - K2).cwiseAbs().maxCoeff(), 0.0);
  // Energies agree with the quadratic forms.
  EXPECT_NEAR(kv.elasticEnergy(u), 0.5 * u.dot(K * u), 1e-12 * u.dot(K * u));
  EXPECT_NEAR(kv.dissipationRate(v), v.dot(C * v), 1e-12 * v.dot(C * v));
}

TEST(FemAssembly, BadInputIsRejected) {
  const Mesh mesh = jitteredBox({1, 1, 1}, 0.0);
  Material m = paper();
  m.nu = 0.5;
  EXPECT_THROW(KelvinVoigt(mesh, m), ParameterError);
  Mesh inverted = mesh;
  std::swap(inverted.tets(0, 1), inverted.tets(0, 2));
  EXPECT_THROW(KelvinVoigt(inverted, paper()), std::invalid_argument);
  const KelvinVoigt kv(mesh, paper());
  Eigen::VectorXd f;
  EXPECT_THROW(kv.internalForce(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), f), std::invalid_argument);
}
