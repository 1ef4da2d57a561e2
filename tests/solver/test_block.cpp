// The 3D block: relaxation against exact sums, the stuck-bottom plate stiffness
// against a matrix-free solve, and the energy balance of the explicit scheme.
#include <gtest/gtest.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <filesystem>
#include <omp.h>

#include "groove/core/parameter.hpp"
#include "groove/core/state_archive.hpp"
#include "groove/geometry/generator.hpp"
#include "groove/solver/explicit_integrator.hpp"
#include "groove/solver/implicit_integrator.hpp"
#include "groove/solver/relaxation.hpp"
#include "groove/solver/simulation.hpp"

using namespace groove;

namespace {
BlockModel makeBlock(double L, double phi, double depth, int nx, double dx, bool half = false,
                     Loading ld = {}) {
  GrooveDesign g;
  g.L = L;
  g.phi = phi;
  g.depth = depth;
  g.nx = nx;
  MeshOptions mo;
  mo.dx = dx;
  mo.half = half;
  return BlockModel(generateMesh(g, mo), g, Material{}, Friction{}, ld);
}
}  // namespace

TEST(Relaxation, ContactForcesCarryThePressureWithinCoulomb) {
  for (bool half : {false, true}) {
    const BlockModel b = makeBlock(2.0, 0.5, 0.5, 2, 0.125, half);
    const RelaxationResult r = relax(b);
    const double FN = b.normalForce() / b.reportFactor();  // of the model
    EXPECT_NEAR(r.f_z.sum(), FN, 1e-8 * FN);
    // mean p over the contact is P_ext / (1 - phi)
    EXPECT_NEAR(r.f_z.sum() / b.contact().total_area, 0.003 / 0.5, 1e-8 * 0.006);
    EXPECT_NEAR(b.contact().total_area * b.reportFactor(), 2.0 * 1.0 * 0.5, 1e-12);
    for (int i = 0; i < r.f_z.size(); ++i) {
      EXPECT_GE(r.f_z[i], 0.0);
      EXPECT_LE(r.f_t.row(i).norm(), 0.38 * r.f_z[i] * (1 + 1e-9));
      if (r.state[i] == ContactState::Stuck) {  // stuck nodes did not move
        const int n = b.contact().nodes[i];
        EXPECT_LT(std::hypot(r.u[3 * n], r.u[3 * n + 1]), 1e-9 * 0.003);
      }
    }
    EXPECT_GT(r.slipping, 0);  // the edges slip
    // the tangential forces balance the plate: sum f_t,y + F_T = 0
    EXPECT_NEAR(r.f_t.col(1).sum() * b.reportFactor() + r.plate_force, 0.0, 1e-9 * FN);
  }
}

// Pull the plate by U with the whole contact face stuck: F_T = k U. The direct
// solve uses the assembled K; the check solves the same problem by conjugate
// gradients on the matrix-free element loop (KelvinVoigt::internalForce).
TEST(PlateStiffness, DirectSolveEqualsMatrixFreePath) {
  const BlockModel b = makeBlock(2.0, 0.5, 0.5, 2, 0.125);
  const int ndof = b.numDofs();
  std::vector<char> fixed(ndof, 0);
  for (int n : b.contact().nodes) fixed[3 * n] = fixed[3 * n + 1] = fixed[3 * n + 2] = 1;
  for (int n : b.plateNodes()) fixed[3 * n + 1] = 1;
  const double U = 1e-4;
  Eigen::VectorXd ub = Eigen::VectorXd::Zero(ndof);
  for (int n : b.plateNodes()) ub[3 * n + 1] = U;
  std::vector<int> map(ndof);
  int nf = 0;
  for (int d = 0; d < ndof; ++d) map[d] = fixed[d] ? -1 : nf++;

  // (a) assembled K, sparse Cholesky
  const fem::SparseMatrix K = b.bulk().stiffness();
  std::vector<Eigen::Triplet<double>> t;
  for (int c = 0; c < K.outerSize(); ++c)
    for (fem::SparseMatrix::InnerIterator it(K, c); it; ++it)
      if (map[it.row()] >= 0 && map[c] >= 0) t.emplace_back(map[it.row()], map[c], it.value());
  fem::SparseMatrix Kff(nf, nf);
  Kff.setFromTriplets(t.begin(), t.end());
  const Eigen::VectorXd Kub = K * ub;
  Eigen::VectorXd rhs(nf);
  for (int d = 0; d < ndof; ++d)
    if (map[d] >= 0) rhs[map[d]] = -Kub[d];
  Eigen::SimplicialLDLT<fem::SparseMatrix> ldlt(Kff);
  const Eigen::VectorXd xa = ldlt.solve(rhs);
  Eigen::VectorXd ua = ub;
  for (int d = 0; d < ndof; ++d)
    if (map[d] >= 0) ua[d] = xa[map[d]];
  const Eigen::VectorXd fa = K * ua;
  double Fa = 0;
  for (int n : b.plateNodes()) Fa += fa[3 * n + 1];

  // (b) matrix-free CG on the free dofs
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(ndof);
  auto apply = [&](const Eigen::VectorXd& x) {  // K_ff x through the element loop
    Eigen::VectorXd full = Eigen::VectorXd::Zero(ndof), f;
    for (int d = 0; d < ndof; ++d)
      if (map[d] >= 0) full[d] = x[map[d]];
    b.bulk().internalForce(full, zero, f);
    Eigen::VectorXd y(nf);
    for (int d = 0; d < ndof; ++d)
      if (map[d] >= 0) y[map[d]] = f[d];
    return y;
  };
  Eigen::VectorXd fb0;
  b.bulk().internalForce(ub, zero, fb0);
  Eigen::VectorXd r(nf);
  for (int d = 0; d < ndof; ++d)
    if (map[d] >= 0) r[map[d]] = -fb0[d];
  Eigen::VectorXd x = Eigen::VectorXd::Zero(nf), p = r;
  double rr = r.squaredNorm();
  const double rr0 = rr;
  for (int it = 0; it < 20000 && rr > 1e-30 * rr0; ++it) {
    const Eigen::VectorXd Ap = apply(p);
    const double alpha = rr / p.dot(Ap);
    x += alpha * p;
    r -= alpha * Ap;
    const double rr_new = r.squaredNorm();
    p = r + (rr_new / rr) * p;
    rr = rr_new;
  }
  Eigen::VectorXd ubb = ub;
  for (int d = 0; d < ndof; ++d)
    if (map[d] >= 0) ubb[d] = x[map[d]];
  Eigen::VectorXd fb;
  b.bulk().internalForce(ubb, zero, fb);
  double Fb = 0;
  for (int n : b.plateNodes()) Fb += fb[3 * n + 1];
  EXPECT_GT(Fa, 0.0);
  EXPECT_NEAR(Fa / U, Fb / U, 1e-8 * Fa / U);
}

// A short block (L = 1, S_c capped at 1) goes through a whole stick-slip cycle in
// a few seconds of explicit steps; the energy flows must close.
TEST(ExplicitIntegrator, EnergyBalanceClosesOverAStickSlipCycle) {
  const BlockModel b = makeBlock(1.0, 0.0, 0.0, 1, 0.25);
  const RelaxationResult r = relax(b);
  ExplicitIntegrator in(b, r, ExplicitOptions{});
  StickSlipOptions so;
  so.v_rapid = 5 * b.loading().V;
  StickSlipAnalysis a(so);
  SimulationOptions opt;
  opt.cycles = 1;
  opt.u_max = 0.02;
  const SimulationResult res = runStickSlip(b, in, opt, a, nullptr);
  ASSERT_EQ(a.cycles(), 1) << res.stop_reason;
  const Energies e = in.energies();
  EXPECT_GT(e.plate_work, 0.0);
  EXPECT_GT(e.friction, 0.0);
  EXPECT_GT(e.viscous, 0.0);
  EXPECT_LT(e.relativeResidual(), 0.01) << "residual " << e.residual() << " of plate work "
                                        << e.plate_work;
  // The historic value of this run (fixed steps: no step control to flip). Round-off-sized changes move it by 6e-14 (P_ext (1 + 1e-13)),
  // a 1e-3 change of mu_K by 1.1e-6, of mu_S by 1.1e-3; 1e-8 lies between. (With the
  // paper's jump at v_e, before the law's static branch met the weakening branch there,
  // it was 0.33164934612036057.)
  EXPECT_NEAR(a.events()[0].mu_peak, 0.33158574255877826, 1e-8 * 0.3316);
}

TEST(ExplicitIntegrator, StableStepIsReportedAndTooLargeAStepDiverges) {
  const BlockModel b = makeBlock(1.0, 0.0, 0.0, 1, 0.25);
  const RelaxationResult r = relax(b);
  ExplicitOptions o;
  o.dt = 0;
  ExplicitIntegrator ok(b, r, o);
  EXPECT_GT(ok.stable().bulk, 0.0);
  EXPECT_GT(ok.stable().friction, 0.0);
  EXPECT_NEAR(ok.dt(), 0.9 * std::min(ok.stable().bulk, ok.stable().friction), 1e-15);
  o.dt = 20 * ok.dt();
  ExplicitIntegrator bad(b, r, o);
  StickSlipOptions so;
  so.v_rapid = 1e-4;
  StickSlipAnalysis a(so);
  SimulationOptions opt;
  opt.max_steps = 200000;
  RunFile run;
  run.parameters["code"] = std::string("groove");
  const SimulationResult res = runStickSlip(b, bad, opt, a, &run);
  EXPECT_TRUE(res.diverged);
  EXPECT_NE(res.stop_reason.find("diverged"), std::string::npos);
  EXPECT_LT(res.steps, 200000);
  // what was computed up to the divergence is still a valid run file
  const std::string path = (std::filesystem::temp_directory_path() / "groove_diverged.h5").string();
  run.write(path);
  EXPECT_NO_THROW(checkRunFile(path, "run"));
  std::filesystem::remove(path);
}

// A short block (L = 1, dx = H/4) relaxed, and a run to its first bulk slip.
struct CoarseCycle {
  BlockModel block = makeBlock(1.0, 0.0, 0.0, 1, 0.25);
  RelaxationResult relaxed = relax(block);
  StickSlipOptions analysis;
  SimulationOptions run;
  CoarseCycle() {
    analysis.v_rapid = 5 * block.loading().V;
    run.cycles = 1;
    run.u_max = 0.02;
  }
};

// The implicit TR-BDF2 integrator and the explicit reference on the same short
// block (L = 1, dx = H/4): the first bulk slip's mu_peak within 0.5%, and the
// implicit energy balance closes too.
TEST(ImplicitIntegrator, AgreesWithTheExplicitReferenceOnACoarseCycle) {
  const CoarseCycle c;
  const BlockModel& b = c.block;
  const RelaxationResult& r = c.relaxed;
  const StickSlipOptions& so = c.analysis;
  const SimulationOptions& opt = c.run;
  ExplicitIntegrator ex(b, r, ExplicitOptions{});
  StickSlipAnalysis ae(so);
  runStickSlip(b, ex, opt, ae, nullptr);
  ImplicitIntegrator im(b, r, ImplicitOptions{});
  StickSlipAnalysis ai(so);
  const SimulationResult res = runStickSlip(b, im, opt, ai, nullptr);
  ASSERT_EQ(ae.cycles(), 1);
  ASSERT_EQ(ai.cycles(), 1) << res.stop_reason;
  EXPECT_NEAR(ai.events()[0].mu_peak, ae.events()[0].mu_peak, 0.005 * ae.events()[0].mu_peak);
  EXPECT_NEAR(ai.events()[0].U, ae.events()[0].U, 0.01 * ae.events()[0].U);
  EXPECT_LT(im.energies().relativeResidual(), 0.01);
}

// The stages' sparse solves in single precision (the default) against double ones:
// each stage solves for a correction to its guess, so the cycle's mu_M peak must
// agree far inside the local-error tolerance (1e-3): within a tenth of it.
TEST(ImplicitIntegrator, SinglePrecisionSolvesAgreeWithDoubleOnACoarseCycle) {
  const CoarseCycle c;
  double peak[2], U[2];
  for (int single = 0; single < 2; ++single) {
    ImplicitOptions io;
    io.single_solves = single == 1;
    ImplicitIntegrator im(c.block, c.relaxed, io);
    StickSlipAnalysis a(c.analysis);
    const SimulationResult res = runStickSlip(c.block, im, c.run, a, nullptr);
    ASSERT_EQ(a.cycles(), 1) << res.stop_reason;
    peak[single] = a.events()[0].mu_peak;
    U[single] = a.events()[0].U;
    EXPECT_LT(im.energies().relativeResidual(), 0.01);
  }
  EXPECT_NEAR(peak[1], peak[0], 1e-4 * peak[0]);
  EXPECT_NEAR(U[1], U[0], 1e-4 * U[0]);
}

// The memory plan: under a limit the factor cache is cut to the largest number of
// factorizations that fits (one more would not), and a limit that does not hold two
// is refused before any factorization, naming --memory-limit.
TEST(ImplicitIntegrator, TheMemoryPlanCutsTheCacheToFitAndRefusesBelowTwoFactorizations) {
  const CoarseCycle c;
  const MemoryPlan free = ImplicitIntegrator(c.block, c.relaxed, ImplicitOptions{}).memoryPlan();
  EXPECT_EQ(free.cache, ImplicitOptions{}.cache);
  ASSERT_GT(free.factor_mb, 0);
  ImplicitOptions io;
  io.memory_limit_mb = free.base_mb + free.transient_mb + 10.5 * free.factor_mb;
  ImplicitIntegrator cut(c.block, c.relaxed, io);
  const MemoryPlan& p = cut.memoryPlan();
  EXPECT_LT(p.cache, p.cache_asked);
  EXPECT_GE(p.cache, 2);
  EXPECT_LE(p.estimateMB(), io.memory_limit_mb);
  EXPECT_GT(p.estimateMB() + p.factor_mb, io.memory_limit_mb);
  StickSlipAnalysis a(c.analysis);
  const SimulationResult res = runStickSlip(c.block, cut, c.run, a, nullptr);
  ASSERT_EQ(a.cycles(), 1) << res.stop_reason;  // a cut cache still runs
  io.memory_limit_mb = p.base_mb + p.transient_mb + 1.5 * p.factor_mb;
  try {
    ImplicitIntegrator refused(c.block, c.relaxed, io);
    FAIL() << "a limit below two factorizations was accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "memory-limit");
    EXPECT_NE(std::string(e.what()).find("MB"), std::string::npos) << e.what();
  }
}

// A checkpoint carries the wall seconds by phase with the counts, so that a resumed
// run reports the whole run's: the integrator that loads it starts from the saved
// seconds (its factorizations of the cached rungs only add to t_factor).
TEST(ImplicitIntegrator, ACheckpointCarriesTheSecondsByPhase) {
  const CoarseCycle c;
  ImplicitIntegrator ran(c.block, c.relaxed, ImplicitOptions{});
  for (int i = 0; i < 100; ++i) ran.step();
  ran.checkpointBoundary();
  StateArchive a;
  ran.save(a);
  ImplicitIntegrator resumed(c.block, c.relaxed, ImplicitOptions{});
  resumed.load(a);
  const ImplicitStats &s = ran.stats(), &r = resumed.stats();
  ASSERT_GT(s.t_step, 0);
  EXPECT_EQ(r.t_step, s.t_step);
  EXPECT_EQ(r.t_solve, s.t_solve);
  EXPECT_EQ(r.t_newton, s.t_newton);
  EXPECT_EQ(r.t_lu, s.t_lu);
  EXPECT_EQ(r.t_factor_wait, s.t_factor_wait);
  EXPECT_GE(r.t_factor, s.t_factor);
  EXPECT_GE(r.factorizations, s.factorizations);
}

// The krylov face method (Newton steps by GMRES on the exact face Jacobian, the dense
// LU its preconditioner) against the dense one (chord steps on the LU) on the coarse
// cycle: the same model solved to the same Newton tolerance, so the first bulk slip's
// peak and its U agree far inside the local-error tolerance, and the krylov method
// refreshes its LU less often.
TEST(ImplicitIntegrator, TheKrylovFaceMethodAgreesWithTheDenseOne) {
  const CoarseCycle c;
  double peak[2], U[2];
  long lu[2];
  for (int krylov = 0; krylov < 2; ++krylov) {
    ImplicitOptions io;
    io.face_solver = krylov ? "krylov" : "dense";
    ImplicitIntegrator im(c.block, c.relaxed, io);
    StickSlipAnalysis a(c.analysis);
    const SimulationResult res = runStickSlip(c.block, im, c.run, a, nullptr);
    ASSERT_EQ(a.cycles(), 1) << io.face_solver << ": " << res.stop_reason;
    peak[krylov] = a.events()[0].mu_peak;
    U[krylov] = a.events()[0].U;
    lu[krylov] = im.stats().lu;
    EXPECT_EQ(im.stats().krylov_iterations > 0, krylov == 1);
    EXPECT_LT(im.energies().relativeResidual(), 0.01);
  }
  EXPECT_NEAR(peak[1], peak[0], 1e-3 * peak[0]);
  EXPECT_NEAR(U[1], U[0], 1e-3 * U[0]);
  EXPECT_LT(lu[1], lu[0]);
}

// The first bulk slip of the coarse block L = 1, H/8 (face 9 x 9 nodes) with the
// integrator options io on `threads` threads.
struct FirstSlip {
  double peak, U;
  ImplicitStats stats;
  std::string face_solver;
};
FirstSlip firstSlipOfACoarseBlock(const ImplicitOptions& io, int threads = 1) {
  static const BlockModel block = makeBlock(1.0, 0.0, 0.0, 1, 0.125);
  static const RelaxationResult relaxed = relax(block);
  StickSlipOptions analysis;
  analysis.v_rapid = 5 * block.loading().V;
  SimulationOptions run;
  run.cycles = 1;
  run.u_max = 0.02;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  ImplicitIntegrator im(block, relaxed, io);
  StickSlipAnalysis a(analysis);
  const SimulationResult res = runStickSlip(block, im, run, a, nullptr);
  omp_set_num_threads(saved);
  EXPECT_EQ(a.cycles(), 1) << io.face_solver << ": " << res.stop_reason;
  EXPECT_LT(im.energies().relativeResidual(), 0.01);
  if (a.cycles() < 1) return {NAN, NAN, im.stats(), im.faceSolver()};
  return {a.events()[0].mu_peak, a.events()[0].U, im.stats(), im.faceSolver()};
}

// The hierarchical face method (S and the chord LU in HODLR form) against the dense
// one on a coarse cycle whose face the method splits over three levels: the first
// bulk slip's peak and U within 0.1%, and bitwise the same on 1 and 2 threads (each
// cluster's work is the same whichever thread does it).
TEST(ImplicitIntegrator, TheHodlrFaceMethodAgreesWithTheDenseOne) {
  ImplicitOptions dense, hodlr;
  dense.face_solver = "dense";
  hodlr.face_solver = "hodlr";
  const FirstSlip d = firstSlipOfACoarseBlock(dense), h1 = firstSlipOfACoarseBlock(hodlr),
                  h2 = firstSlipOfACoarseBlock(hodlr, 2);
  EXPECT_EQ(d.face_solver, "dense");
  EXPECT_EQ(h1.face_solver, "hodlr");
  EXPECT_NEAR(h1.peak, d.peak, 1e-3 * d.peak);
  EXPECT_NEAR(h1.U, d.U, 1e-3 * d.U);
  EXPECT_EQ(h2.peak, h1.peak);
  EXPECT_EQ(h2.U, h1.U);
}

// A stage whose rung has no factorization (the cache is full) is solved with a
// neighbour rung's by the accelerated defect correction, whose fixed point is the
// stage's own solution: the first bulk slip as with every rung factorized, and (at tol
// 1e-4) each reached stage in at most 8 iterations on average (a neighbour rung is a
// ratio 2 in A's stiff part, two rungs 4; measured 4.7). A reached step's error filter,
// with the neighbour's matrix, changes the step sequence, so the runs differ by the time
// error; they are compared at tol 2.5e-5, where it is 3e-5 of U and 1.2e-5 of the peak
// (against tol 1.25e-5; at 1e-4 it is 3.6e-4 of U, above the bound here).
TEST(ImplicitIntegrator, AStageReachedFromANeighbourRungConvergesToItsOwnSolution) {
  ImplicitOptions every, reached, cut;
  for (ImplicitOptions* io : {&every, &reached, &cut}) {
    io->face_solver = "dense";
    io->tol = 2.5e-5;
  }
  every.cache = 400;  // (more than the rungs it visits)
  reached.cache = cut.cache = 3;
  reached.reach = 2;
  cut.reach = 0;
  ImplicitOptions coarse = reached;
  coarse.tol = 1e-4;
  const FirstSlip q = firstSlipOfACoarseBlock(coarse);
  EXPECT_GT(q.stats.reached_stages, q.stats.stages / 10);
  EXPECT_LE(q.stats.reach_iterations, 8 * (q.stats.reached_stages + q.stats.reach_fallbacks));
  // Rungs that spend their budget are factorized ahead (on a second thread on two):
  // the same run to the bit on one and two threads.
  const FirstSlip q2 = firstSlipOfACoarseBlock(coarse, 2);
  EXPECT_GT(q.stats.factorizations_ahead, q.stats.factorizations / 4);
  EXPECT_EQ(q2.peak, q.peak);
  EXPECT_EQ(q2.U, q.U);
  EXPECT_EQ(q2.stats.stages, q.stats.stages);
  EXPECT_EQ(q2.stats.factorizations_ahead, q.stats.factorizations_ahead);
  // A large budget keeps that mean: a stage that does not converge stops at 30 passes
  // and is factorized, not run on to its rung's whole budget (without that stop, 10.4
  // passes a stage here at budget 720; with it 5.8 on the same block on the CLI).
  ImplicitOptions generous = coarse;
  generous.reach_budget = 720;
  const FirstSlip g = firstSlipOfACoarseBlock(generous);
  EXPECT_GT(g.stats.reached_stages, q.stats.reached_stages);
  EXPECT_LE(g.stats.reach_iterations, 8 * (g.stats.reached_stages + g.stats.reach_fallbacks));
  const FirstSlip e = firstSlipOfACoarseBlock(every), r = firstSlipOfACoarseBlock(reached),
                  c = firstSlipOfACoarseBlock(cut);
  EXPECT_EQ(e.stats.reached_stages, 0);
  EXPECT_EQ(c.stats.reached_stages, 0);
  EXPECT_GT(r.stats.reached_stages, r.stats.stages / 20);  // (8% measured)
  EXPECT_NEAR(r.peak, e.peak, 2e-4 * e.peak);
  EXPECT_NEAR(r.U, e.U, 2e-4 * e.U);
  EXPECT_NEAR(c.peak, e.peak, 2e-4 * e.peak);
}
