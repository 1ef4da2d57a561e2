// The 1D reduced dynamics against the closed forms of the same model (appendix
// D and eq. sc_ver1), its periodic regime, and its run file.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <cmath>
#include <filesystem>

#include "groove/core/parameter.hpp"
#include "groove/reduced/reduced_dynamics.hpp"
#include "groove/runfile/run_file.hpp"

using namespace groove;

namespace {
ReducedModel model(double phi, double depth) {
  GrooveDesign g;
  g.phi = phi;
  g.depth = depth;
  return ReducedModel(Material{}, Friction{}, Loading{}, g, 0.2);
}
}  // namespace

// Quasi-static growth of the precursor: S~(U) of eq. (Stilde) while S~ <= S_c*/2.
// S~ of a discrete front moves in steps of one element, so the bound is 2% plus
// one element (1/N). Appendix D neglects the viscous stress eta_t V / (S~ L) in
// the slip zone, whose share of the plate force falls like 1/S~^2: at the
// paper's V it lifts S~ by 10% at S~ = 0.1 and by 1% at S~ = 0.2. So the check
// starts at S~ = 0.2 at the paper's V, and at S~ = 0.1 with V (and v_e) ten
// times smaller, where the same deviation is ten times smaller.
struct PrecursorCase {
  double phi, V_scale, S_from;
};
class Precursor : public ::testing::TestWithParam<PrecursorCase> {};

TEST_P(Precursor, FollowsAppendixD) {
  const auto c = GetParam();
  GrooveDesign g;
  g.phi = c.phi;
  g.depth = 0.5;
  Loading ld;
  ld.V *= c.V_scale;
  Friction f;
  f.ve *= c.V_scale;
  const ReducedModel m(Material{}, f, ld, g, 0.2);
  ReducedDynamicsOptions o;
  o.elements = 800;
  o.cycles = 0;
  o.u_max = m.UOfStilde(0.5 * m.ScStar());
  ReducedDynamics dyn(m, o);
  int checked = 0;
  dyn.run({}, [&](const Sample& s, const StickSlipAnalysis&) {
    const double S_th = m.StildeOfU(s.U);
    if (S_th < c.S_from || S_th > 0.5 * m.ScStar()) return;
    EXPECT_LE(std::abs(s.S_tilde - S_th), 0.02 * S_th + 1.0 / o.elements) << "U = " << s.U;
    ++checked;
  });
  EXPECT_GT(checked, 10);
}

INSTANTIATE_TEST_SUITE_P(ReducedDynamics, Precursor,
                         ::testing::Values(PrecursorCase{0.0, 1.0, 0.2},
                                           PrecursorCase{0.0, 0.1, 0.1},
                                           PrecursorCase{0.5, 0.1, 0.1}),
                         [](const auto& info) {
                           return "phi" + std::to_string(int(info.param.phi * 10)) + "_Vx" +
                                  std::to_string(int(info.param.V_scale * 100)) + "pct";
                         });

// The first bulk slip from q_0: the precursor goes unstable near S_c*, and the
// peak of F_T/F_N is the closed-form mu_M. For the flat block within 5%. For
// kappa = 0.5 the bounded rapid precursors carry the slip front past S_c*
// before the bulk slip (S_c, the largest BRP extent, is ~0.78 against
// S_c* = 0.44) and the peak lands ~6.5% above the closed form, converged in N
// and tol (studies/reduced/README.md); there we check that it lies between the closed
// form and mu_K + (mu_S - mu_K) S_c of the measured precursor.
TEST(ReducedDynamics, FirstBulkSlipMatchesClosedForm) {
  for (double phi : {0.0, 0.5}) {
    const ReducedModel m = model(phi, 0.5);
    ReducedDynamicsOptions o;
    o.cycles = 1;
    ReducedDynamics dyn(m, o);
    const auto res = dyn.run();
    ASSERT_TRUE(res.finished) << res.stop_reason;
    ASSERT_EQ(dyn.analysis().cycles(), 1);
    const BulkSlip& e = dyn.analysis().events()[0];
    EXPECT_NEAR(e.S_onset, m.ScStar(), 0.15 * m.ScStar()) << "phi = " << phi;
    if (phi == 0.0) {
      EXPECT_NEAR(e.mu_peak, m.muM(), 0.05 * m.muM());
    } else {
      EXPECT_GT(e.mu_peak, m.muM());
      EXPECT_LT(e.mu_peak, 0.1 + 0.28 * e.S_c);
    }
    EXPECT_GT(e.mu_peak, 0.1);
    EXPECT_LT(e.mu_peak, 0.38);
  }
}

// From rest the first cycle differs (no residual stress); the later ones repeat.
TEST(ReducedDynamics, FromRestReachesAndDetectsPeriodicStickSlip) {
  const ReducedModel m = model(0.0, 0.0);
  ReducedDynamicsOptions o;
  o.start = ReducedDynamicsOptions::Start::Rest;
  o.cycles = 12;
  o.stop_when_periodic = true;
  ReducedDynamics dyn(m, o);
  RunFile run;
  run.parameters["code"] = std::string("groove");
  const auto res = dyn.run([&](const Sample& s, double dt) { run.addSample(s, dt); });
  ASSERT_TRUE(res.finished);
  EXPECT_EQ(res.stop_reason, "periodic stick-slip");
  const auto& a = dyn.analysis();
  ASSERT_TRUE(a.periodic());
  ASSERT_GE(a.cycles(), 3);
  // The first cycle from rest peaks higher than the periodic ones.
  EXPECT_GT(a.events()[0].mu_peak, *a.muM() * 1.005);
  // every cycle in the run file
  run.events = a.events();
  const std::string path = (std::filesystem::temp_directory_path() / "groove_rest.h5").string();
  run.write(path);
  const auto mu = readDataset(path, "/events/mu_peak");
  const auto sc = readDataset(path, "/events/S_c");
  ASSERT_EQ(mu.size(), std::size_t(a.cycles()));
  for (int i = 0; i < a.cycles(); ++i) {
    EXPECT_EQ(mu[i], a.events()[i].mu_peak);
    EXPECT_EQ(sc[i], a.events()[i].S_c);
  }
  std::filesystem::remove(path);
}

// Every accepted step is a valid mechanical state: F_T/F_N stays within the
// friction bounds once the initial ramp is over, and U follows the drive.
TEST(ReducedDynamics, ObservablesStayPhysical) {
  const ReducedModel m = model(0.5, 0.5);
  ReducedDynamicsOptions o;
  o.cycles = 2;
  ReducedDynamics dyn(m, o);
  double prev_t = -1;
  dyn.run({}, [&](const Sample& s, const StickSlipAnalysis&) {
    EXPECT_GT(s.t, prev_t);
    prev_t = s.t;
    EXPECT_GE(s.S_tilde, 0.0);
    EXPECT_LE(s.S_tilde, 1.0);
    EXPECT_TRUE(std::isfinite(s.FT_FN));
    if (s.t > 10.0) {
      EXPECT_NEAR(s.U, 2.83e-5 * (s.t - 0.5 * 4.245 / m.material().E1()), 1e-12);
    }
  });
}

TEST(ReducedDynamics, RejectsBadOptions) {
  const ReducedModel m = model(0.0, 0.0);
  ReducedDynamicsOptions o;
  o.elements = 2;
  EXPECT_THROW(ReducedDynamics(m, o), ParameterError);
  o = {};
  o.tol = -1;
  EXPECT_THROW(ReducedDynamics(m, o), ParameterError);
  o = {};
  o.cycles = 0;
  EXPECT_THROW(ReducedDynamics(m, o), ParameterError);  // no bound at all
}

// The adaptive controller respects its tolerance: over the precursor growth to
// S~ = 0.3, F_T/F_N at every accepted step of an adaptive run differs from a
// reference with a tiny fixed step (interpolated to the same U) by less than the
// tolerance, and a looser tolerance takes fewer steps. (Measured: 5.5e-5 at
// tol 1e-2 and 1e-3, 2.5e-5 at 1e-4, 27 / 50 / 184 steps: the controller is
// conservative on this smooth phase, the error sits near the reference's floor.)
TEST(ReducedDynamics, AdaptiveStepRespectsItsTolerance) {
  const ReducedModel m = model(0.0, 0.0);
  auto runTo = [&](double tol, double dt) {
    ReducedDynamicsOptions o;
    o.elements = 50;
    o.cycles = 0;
    o.u_max = m.UOfStilde(0.3);
    o.tol = tol;
    o.dt = dt;
    ReducedDynamics dyn(m, o);
    std::vector<std::pair<double, double>> trace;  // (U, F_T/F_N) per accepted step
    const auto res = dyn.run({}, [&](const Sample& s, const StickSlipAnalysis&) {
      trace.emplace_back(s.U, s.FT_FN);
    });
    EXPECT_TRUE(res.finished) << res.stop_reason;
    return trace;
  };
  const auto ref = runTo(1e-4, 0.002);
  auto refAt = [&](double U) {
    auto it = std::lower_bound(ref.begin(), ref.end(), std::pair<double, double>{U, -INFINITY});
    if (it == ref.begin()) return it->second;
    if (it == ref.end()) return ref.back().second;
    const auto& [u1, f1] = *(it - 1);
    const auto& [u2, f2] = *it;
    return f1 + (f2 - f1) * (U - u1) / (u2 - u1);
  };
  std::size_t last = 0;
  for (double tol : {1e-2, 1e-3, 1e-4}) {
    const auto trace = runTo(tol, 0.0);
    double err = 0;
    for (const auto& [U, f] : trace)
      if (U > ref.front().first && U < ref.back().first) err = std::max(err, std::abs(f / refAt(U) - 1));
    std::printf("tol %.0e: %zu steps, largest relative error of F_T/F_N %.3e\n", tol, trace.size(), err);
    EXPECT_LT(err, tol) << "tol " << tol;
    EXPECT_GT(trace.size(), last) << "a tighter tolerance must take more steps";
    last = trace.size();
  }
}
