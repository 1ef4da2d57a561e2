// The relaxation's readings of the paper (relaxation.hpp): the plate held or
// brought to the relaxed block, Coulomb friction or none, each checked against
// what it must give exactly; the push from a free plate's start; and the speed
// above which S~ counts a node as slipping.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <memory>

#include "groove/geometry/generator.hpp"
#include "groove/solver/explicit_integrator.hpp"
#include "groove/solver/implicit_integrator.hpp"
#include "groove/solver/relaxation.hpp"

using namespace groove;

namespace {
BlockModel makeBlock(double phi, bool half, int nx = 2) {
  GrooveDesign g;
  g.L = 2.0;
  g.phi = phi;
  g.depth = phi > 0 ? 0.5 : 0.0;
  g.nx = phi > 0 ? nx : 1;
  MeshOptions mo;
  mo.dx = 0.125;
  mo.half = half;
  return BlockModel(generateMesh(g, mo), g, Material{}, Friction{}, Loading{});
}

RelaxationResult relaxWith(const BlockModel& b, RelaxedPlate plate, RelaxedFriction friction) {
  RelaxationOptions o;
  o.plate = plate;
  o.friction = friction;
  return relax(b, o);
}

// K u = f_p with u_z = 0 on the contact face and the dofs in `fixed` held at 0:
// the frictionless equilibrium solved directly (Eigen's LDL^T, not the relaxation's
// CHOLMOD with its Uzawa loop and active sets).
Eigen::VectorXd frictionlessEquilibrium(const BlockModel& b, std::vector<char> fixed) {
  for (int n : b.contact().nodes) fixed[3 * n + 2] = 1;
  const auto K = b.bulk().stiffness();
  std::vector<int> map(fixed.size(), -1);
  int nf = 0;
  for (std::size_t d = 0; d < fixed.size(); ++d)
    if (!fixed[d]) map[d] = nf++;
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < K.outerSize(); ++k)
    for (fem::SparseMatrix::InnerIterator it(K, k); it; ++it)
      if (map[it.row()] >= 0 && map[it.col()] >= 0) t.emplace_back(map[it.row()], map[it.col()], it.value());
  Eigen::SparseMatrix<double> A(nf, nf);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::VectorXd rhs(nf);
  for (std::size_t d = 0; d < fixed.size(); ++d)
    if (map[d] >= 0) rhs[map[d]] = b.pressureForce()[d];
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  EXPECT_EQ(ldlt.info(), Eigen::Success);
  const Eigen::VectorXd x = ldlt.solve(rhs);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(fixed.size());
  for (std::size_t d = 0; d < fixed.size(); ++d)
    if (map[d] >= 0) u[d] = x[map[d]];
  return u;
}

std::vector<char> constraintsHeld(const BlockModel& b, bool plate) {
  std::vector<char> fixed(b.numDofs(), 0);
  for (std::size_t d = 0; d < fixed.size(); ++d) {
    const auto c = b.constraintMask()[d];
    fixed[d] = c == DofConstraint::Symmetry || (plate && c == DofConstraint::Plate);
  }
  return fixed;
}

// Normal forces from an equilibrium u: (K u - f_p)_z at the contact nodes.
Eigen::VectorXd normalForces(const BlockModel& b, const Eigen::VectorXd& u) {
  const Eigen::VectorXd r = b.bulk().stiffness() * u - b.pressureForce();
  Eigen::VectorXd fz(b.contact().nodes.size());
  for (std::size_t i = 0; i < b.contact().nodes.size(); ++i) fz[i] = r[3 * b.contact().nodes[i] + 2];
  return fz;
}
}  // namespace

TEST(RelaxationVariants, AFreePlateCarriesNoForceAndTheFaceRelaxesAsAFreeSurface) {
  for (double phi : {0.0, 0.5}) {
    const BlockModel b = makeBlock(phi, true);
    const double FN = b.normalForce();
    const RelaxationResult held = relaxWith(b, RelaxedPlate::Held, RelaxedFriction::Static);
    const RelaxationResult free = relaxWith(b, RelaxedPlate::Free, RelaxedFriction::Static);
    EXPECT_GT(held.plate_force, 0.02 * FN) << "the held plate is pressed on (the preload)";
    EXPECT_NEAR(free.plate_force, 0.0, 1e-10 * FN);
    // the plate face is not flat: it bulges as a free surface would
    double lo = INFINITY, hi = -INFINITY;
    for (int n : b.plateNodes()) lo = std::min(lo, free.u[3 * n + 1]), hi = std::max(hi, free.u[3 * n + 1]);
    EXPECT_GT(hi - lo, 1e-2 * 0.003) << "u_y of the plate face, spread";
    for (int n : b.plateNodes()) EXPECT_EQ(held.u[3 * n + 1], 0.0);
    // the same pressure carried, within Coulomb, and the friction balances: sum f_t,y = -F_T = 0
    EXPECT_NEAR(free.f_z.sum() * b.reportFactor(), FN, 1e-8 * FN);
    for (int i = 0; i < free.f_z.size(); ++i)
      EXPECT_LE(free.f_t.row(i).norm(), 0.38 * free.f_z[i] * (1 + 1e-9))
          << "node at " << b.mesh().nodes.row(b.contact().nodes[i]) << " state " << char(free.state[i])
          << " f_t " << free.f_t.row(i);
    EXPECT_NEAR(free.f_t.col(1).sum() * b.reportFactor(), 0.0, 1e-9 * FN);
  }
}

// A pillar across the symmetry plane: its nodes there carry the mirror half's x
// reaction, which is not friction. Counted as friction it turned them to slipping
// and cut their y friction (the half model's F_T/F_N at U = 0 was 1.2% off the
// full block's). The meshes are not mirror images, so they agree to about 3e-4.
TEST(RelaxationVariants, TheHalfModelRelaxesAsTheFullBlock) {
  for (RelaxedPlate plate : {RelaxedPlate::Held, RelaxedPlate::Free}) {
    const BlockModel half = makeBlock(0.5, true, 1), full = makeBlock(0.5, false, 1);
    const RelaxationResult h = relaxWith(half, plate, RelaxedFriction::Static);
    const RelaxationResult f = relaxWith(full, plate, RelaxedFriction::Static);
    EXPECT_NEAR(h.plate_force, f.plate_force, 1e-3 * f.plate_force + 1e-10 * full.normalForce());
    // the friction the half model's contact carries in y is half the full block's
    EXPECT_NEAR(h.f_t.col(1).sum() * 2, f.f_t.col(1).sum(), 1e-3 * std::abs(f.f_t.col(1).sum()) + 1e-10 * full.normalForce());
  }
}

TEST(RelaxationVariants, WithoutFrictionTheFaceCarriesNoShearAndIsTheDirectEquilibrium) {
  // plate held, half model: the equilibrium is unique, so u itself must agree
  {
    const BlockModel b = makeBlock(0.5, true);
    const RelaxationResult r = relaxWith(b, RelaxedPlate::Held, RelaxedFriction::None);
    ASSERT_EQ(r.open, 0);
    EXPECT_LT(r.f_t.cwiseAbs().maxCoeff(), 1e-12 * r.f_z.maxCoeff()) << "rounding only";
    const Eigen::VectorXd u = frictionlessEquilibrium(b, constraintsHeld(b, true));
    EXPECT_LT((r.u - u).cwiseAbs().maxCoeff(), 1e-9 * u.cwiseAbs().maxCoeff());
    EXPECT_NEAR(r.plate_force, 0.0, 1e-10 * b.normalForce()) << "no friction: nothing to push against";
  }
  // plate free, full block: in-plane rigid modes are free; pinned differently here
  // (a contact node's u_x, u_y and another's u_y), the strains must be the same
  for (bool half : {true, false}) {
    const BlockModel b = makeBlock(0.0, half);
    const RelaxationResult r = relaxWith(b, RelaxedPlate::Free, RelaxedFriction::None);
    ASSERT_EQ(r.open, 0);
    EXPECT_LT(r.f_t.cwiseAbs().maxCoeff(), 1e-12 * r.f_z.maxCoeff()) << "rounding only";
    std::vector<char> fixed = constraintsHeld(b, false);
    const auto& c = b.contact().nodes;
    fixed[3 * c.front() + 1] = 1;
    if (!half) fixed[3 * c.front()] = fixed[3 * c.back() + 1] = 1;
    const Eigen::VectorXd u = frictionlessEquilibrium(b, fixed);
    const Eigen::VectorXd fz = normalForces(b, u);
    EXPECT_LT((r.f_z - fz).cwiseAbs().maxCoeff(), 1e-9 * fz.maxCoeff());
    EXPECT_NEAR(b.elasticEnergy(r.u), b.elasticEnergy(u), 1e-9 * b.elasticEnergy(u));
    EXPECT_NEAR(r.plate_force, 0.0, 1e-10 * b.normalForce());
  }
}

TEST(RelaxationVariants, ThePushMovesEachPlateNodeByUFromWhereItRelaxed) {
  const BlockModel b = makeBlock(0.0, true);
  const RelaxationResult r = relaxWith(b, RelaxedPlate::Free, RelaxedFriction::Static);
  ExplicitIntegrator ex(b, r, ExplicitOptions{});
  ImplicitOptions io;
  io.cache = 4;
  ImplicitIntegrator im(b, r, io);
  for (int k = 0; k < 40; ++k) ex.step();
  for (int k = 0; k < 20; ++k) im.step();
  for (const Integrator* in : {static_cast<const Integrator*>(&ex), static_cast<const Integrator*>(&im)}) {
    const double U = in->observe().U;
    ASSERT_GT(U, 0.0);
    for (int n : b.plateNodes())
      EXPECT_NEAR(in->u()[3 * n + 1] - r.u[3 * n + 1], U, 1e-12 * U + 1e-18) << "plate node " << n;
  }
  // it starts with no plate force: F_T/F_N grows from about 0, not from the preload
  EXPECT_LT(std::abs(ex.observe().FT_FN), 0.01);
}

TEST(SlipThreshold, SetsTheSpeedAboveWhichANodeCountsAsSlipping) {
  BlockModel b = makeBlock(0.0, true);
  const double ve = b.law().slipSpeed();
  EXPECT_EQ(b.slipThreshold(), ve);
  // the first half of the contact nodes move at 2 v_e, the others at v_e / 2
  Eigen::VectorXd v = Eigen::VectorXd::Zero(b.numDofs());
  const auto& c = b.contact();
  double moving = 0;
  for (std::size_t i = 0; i < c.nodes.size(); ++i) {
    const bool fast = i < c.nodes.size() / 2;
    v[3 * c.nodes[i] + 1] = fast ? 2 * ve : 0.5 * ve;
    if (fast) moving += c.area[i];
  }
  const Sample a = b.observe(1.0, 0.5, 0.01, v);
  EXPECT_DOUBLE_EQ(a.S_tilde, moving / c.total_area);
  b.setSlipThreshold(3 * ve);
  const Sample s = b.observe(1.0, 0.5, 0.01, v);
  EXPECT_EQ(s.S_tilde, 0.0);
  b.setSlipThreshold(0.25 * ve);
  EXPECT_DOUBLE_EQ(b.observe(1.0, 0.5, 0.01, v).S_tilde, 1.0);
  // and nothing else moves
  EXPECT_EQ(s.FT_FN, a.FT_FN);
  EXPECT_EQ(s.v_max, a.v_max);
  EXPECT_EQ(s.U, a.U);
}

// Pushed at its top half, the block lifts a few nodes near the plate off the
// substrate (unilateral contact); held down (bilateral), no node ever leaves z = 0
// and a node in tension carries no friction. Otherwise the two runs are the same.
TEST(NormalContact, ABilateralContactNeverOpensAndAUnilateralOneDoes) {
  auto maxLift = [](NormalContactKind kind, bool explicit_scheme) {
    BlockModel b = makeBlock(0.0, true);
    b.setNormalContact(kind);
    const RelaxationResult r = relax(b);
    std::unique_ptr<Integrator> in;
    if (explicit_scheme) in = std::make_unique<ExplicitIntegrator>(b, r, ExplicitOptions{});
    else in = std::make_unique<ImplicitIntegrator>(b, r, ImplicitOptions{});
    double lift = 0, tension_friction = 0;
    // (the explicit scheme's stable step is small: a short push, where the
    // implicit one goes on until nodes near the plate have lifted)
    while (explicit_scheme ? in->steps() < 3000 : in->observe().U < 0.0025) {
      in->step();
      for (std::size_t i = 0; i < b.contact().nodes.size(); ++i) {
        lift = std::max(lift, in->u()[3 * b.contact().nodes[i] + 2]);
        if (in->contactNormalForce()[i] <= 0) tension_friction += in->contactFriction().row(i).norm();
      }
    }
    EXPECT_EQ(tension_friction, 0.0);
    return lift;
  };
  EXPECT_GT(maxLift(NormalContactKind::Unilateral, false), 0.0);
  EXPECT_EQ(maxLift(NormalContactKind::Bilateral, false), 0.0);
  EXPECT_EQ(maxLift(NormalContactKind::Bilateral, true), 0.0);
}

// Held still after the static relaxation, the block creeps under the regularised
// law (a static node carries mu_S f_z v / v_e) towards the shear-free state:
// the preload on the plate decays, and the state approaches the relaxation
// without friction. The plate does not move while it rests.
TEST(RelaxationVariants, ADynamicRelaxationTendsToTheShearFreeState) {
  const BlockModel b = makeBlock(0.0, true);
  const RelaxationResult start = relax(b);
  const RelaxationResult shear_free = relaxWith(b, RelaxedPlate::Held, RelaxedFriction::None);
  ImplicitOptions io;
  io.t_hold = 1e5;
  ImplicitIntegrator in(b, start, io);
  const double F0 = start.plate_force / b.normalForce();
  ASSERT_GT(F0, 0.05);
  double U_max = 0;
  while (in.t() < io.t_hold) {
    in.step();
    if (in.t() < io.t_hold) U_max = std::max(U_max, std::abs(in.observe().U));
  }
  EXPECT_EQ(U_max, 0.0);
  const double F = in.observe().FT_FN;
  EXPECT_LT(std::abs(F), 0.03 * F0) << "the preload decays (measured: 1.1% of it at t = 1e5)";
  const double gap = (in.u() - shear_free.u).norm() / shear_free.u.norm();
  const double gap0 = (start.u - shear_free.u).norm() / shear_free.u.norm();
  EXPECT_LT(gap, 0.05 * gap0) << "start " << gap0 << ", after the hold " << gap;
}
