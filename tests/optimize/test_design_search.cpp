// The design search on the reduced model: the target is met to 1e-6 within every
// constraint, and each secondary objective picks the design it promises,
// checked against a brute-force scan of the design space.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>

#include "groove/core/parameter.hpp"
#include "groove/optimize/design_search.hpp"
#include "groove/optimize/verify.hpp"

using namespace groove;

namespace {
DesignProblem problem(double target, Secondary s, double pext = 0.003) {
  DesignProblem p;
  p.target = target;
  p.objective = s;
  p.loading.pext = pext;
  return p;
}
void expectFeasible(const DesignProblem& p, const DesignResult& r) {
  const auto& g = r.design;
  const auto& b = p.bounds;
  EXPECT_NEAR(reducedMuM(p, g), p.target, 1e-6);
  EXPECT_GE(g.nx, b.nx_min);
  EXPECT_LE(g.nx, b.nx_max);
  EXPECT_GE(g.grooveWidth(), b.min_groove - 1e-12);
  EXPECT_GE(g.W / g.nx - g.grooveWidth(), b.min_pillar - 1e-12);
  EXPECT_GE(g.depth, b.min_depth - 1e-12);
  EXPECT_LE(g.depth, b.max_depth + 1e-12);
}
// The best objective over designs exactly on the target, found with nothing but
// reducedMuM: for every groove width on a grid the depth by bisection, and for
// every depth on a grid the groove width by bisection (mu_M falls with both).
double bruteForce(const DesignProblem& p, GrooveDesign* best_design) {
  double best = INFINITY;
  const auto& b = p.bounds;
  auto consider = [&](int nx, double lg, double d) {
    GrooveDesign g = p.block;
    g.nx = nx;
    g.phi = nx * lg / g.W;
    g.depth = d;
    if (std::abs(reducedMuM(p, g) - p.target) > 1e-9) return;
    const double f = secondaryObjective(p, g);
    if (f < best) { best = f; *best_design = g; }
  };
  auto mu = [&](int nx, double lg, double d) {
    GrooveDesign g = p.block;
    g.nx = nx;
    g.phi = nx * lg / g.W;
    g.depth = d;
    return reducedMuM(p, g);
  };
  auto bisect = [&](auto f, double lo, double hi) -> double {  // f falls from >= 0 to <= 0
    if (f(lo) < 0 || f(hi) > 0) return double(NAN);
    for (int k = 0; k < 100; ++k) {
      const double m = 0.5 * (lo + hi);
      (f(m) > 0 ? lo : hi) = m;
    }
    return 0.5 * (lo + hi);
  };
  const int N = 600;
  for (int nx = b.nx_min; nx <= b.nx_max; ++nx) {
    const double lmax = p.block.W / nx - b.min_pillar;
    if (lmax < b.min_groove) continue;
    for (int i = 0; i <= N; ++i) {
      const double lg = b.min_groove + (lmax - b.min_groove) * i / N;
      const double d = bisect([&](double x) { return mu(nx, lg, x) - p.target; }, b.min_depth, b.max_depth);
      if (std::isfinite(d)) consider(nx, lg, d);
      const double dd = b.min_depth + (b.max_depth - b.min_depth) * i / N;
      const double l = bisect([&](double x) { return mu(nx, x, dd) - p.target; }, b.min_groove, lmax);
      if (std::isfinite(l)) consider(nx, l, dd);
    }
  }
  return best;
}
}  // namespace

class EachObjective
    : public ::testing::TestWithParam<std::tuple<Secondary, std::pair<double, double>>> {};

TEST_P(EachObjective, MeetsTheTargetAndBeatsABruteForceScan) {
  const auto [s, tp] = GetParam();
  const auto [target, pext] = tp;
  const DesignProblem p = problem(target, s, pext);
  const DesignResult r = optimizeDesign(p);
  expectFeasible(p, r);
  GrooveDesign g;
  const double brute = bruteForce(p, &g);
  ASSERT_TRUE(std::isfinite(brute));
  // At least as good as every scanned design on the target, and the scan's
  // resolution bounds how much better it can be.
  const double scale = std::abs(brute) + 1e-3;
  EXPECT_LE(r.objective, brute + 1e-6 * scale)
      << toString(s) << ": scan best nx " << g.nx << " phi " << g.phi << " d " << g.depth
      << "; search nx " << r.design.nx << " phi " << r.design.phi << " d " << r.design.depth;
  EXPECT_GE(r.objective, brute - 0.01 * scale);
  switch (s) {
    case Secondary::Contact:  // the groove acts through its whole depth: d >= alpha H
      EXPECT_GE(r.design.depth, p.alpha * p.block.H * (1 - 1e-6));
      break;
    case Secondary::Pillars:
      EXPECT_EQ(r.design.nx, p.bounds.nx_min);
      break;
    case Secondary::Shallow:
      EXPECT_NEAR(r.design.depth, g.depth, 1e-3);
      break;
    case Secondary::Robust:
      EXPECT_LE(r.sensitivity, sensitivity(p, g) * (1 + 1e-6) + 1e-12);
      break;
  }
}

INSTANTIATE_TEST_SUITE_P(
    DesignSearch, EachObjective,
    ::testing::Combine(::testing::Values(Secondary::Contact, Secondary::Shallow, Secondary::Robust,
                                         Secondary::Pillars),
                       ::testing::Values(std::pair{0.22, 0.003}, std::pair{0.26, 0.003},
                                         std::pair{0.19, 0.006}, std::pair{0.21, 0.006})));

TEST(DesignSearch, UnreachableTargetIsRefusedWithTheRange) {
  DesignProblem p = problem(0.05, Secondary::Contact);
  try {
    optimizeDesign(p);
    FAIL() << "accepted an unreachable target";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "target-mu");
    const auto [lo, hi] = reachable(p);
    EXPECT_LT(lo, hi);
    EXPECT_NE(std::string(e.what()).find("<= target-mu <="), std::string::npos) << e.what();
  }
  p.target = 0.5;  // above the flat block's mu_M: no groove can raise it
  EXPECT_THROW(optimizeDesign(p), ParameterError);
}

TEST(DesignSearch, BadBoundsNameTheParameter) {
  DesignProblem p = problem(0.22, Secondary::Contact);
  p.bounds.max_depth = 1.5;
  try {
    optimizeDesign(p);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "max-depth");
  }
  EXPECT_THROW(parseSecondary("cheapest"), ParameterError);
}

// A synthetic "FEM" for the closed loop: a known function of the reduced model's
// mu_M, with an error bar that the keep predicate decides on, as the command's
// evaluator does; it records what each round asked for.
struct SyntheticFem {
  SyntheticFem(const DesignProblem& problem, std::function<double(double)> fem) : p(problem), f(std::move(fem)) {}
  const DesignProblem& p;
  std::function<double(double)> f;
  std::vector<std::size_t> round_sizes;
  int error_runs = 0;
  FemEvaluator evaluator(bool error_bars) {
    FemEvaluator e;
    e.evaluate = [this, error_bars](const std::vector<GrooveDesign>& gs, const std::function<bool(double)>& keep) {
      round_sizes.push_back(gs.size());
      std::vector<FemPoint> pts;
      for (const auto& g : gs) {
        FemPoint pt;
        pt.design = g;
        pt.mu_fem = f(reducedMuM(p, g));
        pt.status = "done";
        if (error_bars && keep(pt.mu_fem)) {
          ++error_runs;
          pt.mu_error = 1e-3;
        }
        pts.push_back(pt);
      }
      return pts;
    };
    return e;
  }
};

// The closed loop against a synthetic "FEM" whose mu_M is a known affine (and a
// curved) function of the reduced model's: it must land within the tolerance.
TEST(VerifyLoop, CorrectsAnAffineAndACurvedDiscrepancy) {
  const DesignProblem p = problem(0.22, Secondary::Contact);
  VerifyOptions o;
  o.tol = 1e-4;
  o.max_evaluations = 8;
  const std::function<double(double)> kinds[] = {[](double m) { return 0.05 + 0.95 * m; },
                                                 [](double m) { return 0.02 + m + 2.0 * (m - 0.2) * (m - 0.2); }};
  for (const auto& kind : kinds) {
    SyntheticFem fem{p, kind};
    const VerifyResult v = verifyDesign(p, fem.evaluator(true), o);
    EXPECT_TRUE(v.converged) << v.message;
    EXPECT_NEAR(v.fem.mu_fem, p.target, o.tol);
    EXPECT_LE(v.history.size(), 5u);
    // Round 1 brackets with two proposals, every later round has one.
    ASSERT_GE(fem.round_sizes.size(), 1u);
    EXPECT_EQ(fem.round_sizes[0], 2u);
    for (std::size_t k = 1; k < fem.round_sizes.size(); ++k) EXPECT_EQ(fem.round_sizes[k], 1u);
    EXPECT_EQ(v.rounds, int(fem.round_sizes.size()));
    // The design returned is the one its FEM value belongs to, with its error bar,
    // and no error run was kept for a proposal that missed.
    EXPECT_NEAR(kind(reducedMuM(p, v.design.design)), v.fem.mu_fem, 1e-12);
    EXPECT_EQ(v.fem.mu_error, 1e-3);
    EXPECT_EQ(fem.error_runs, 1);
  }
}

// The first round's pair brackets the corrected target for an offset in its range,
// so the affine case lands after one correction.
TEST(VerifyLoop, TheFirstRoundBracketsSoOneCorrectionLands) {
  const DesignProblem p = problem(0.27, Secondary::Contact);
  VerifyOptions o;  // tol 0.005
  SyntheticFem fem{p, [](double m) { return 0.07 + 0.9 * m; }};
  const VerifyResult v = verifyDesign(p, fem.evaluator(true), o);
  EXPECT_TRUE(v.converged) << v.message;
  EXPECT_EQ(v.rounds, 2);
  EXPECT_EQ(v.history.size(), 3u);
}

// Where the FEM value is flat over neighbouring designs (the design search changes
// n_x there, which the reduced model cannot see; seen on the default mesh at 0.2752
// for reduced targets 0.206 and 0.21), the secant through the two nearest points
// is flat and points back at a target tried before; the one across the target lands.
TEST(VerifyLoop, LandsWhereTheFemIsFlatOverNeighbouringDesigns) {
  const DesignProblem p = problem(0.27, Secondary::Contact);
  VerifyOptions o;
  o.tol = 0.002;
  o.max_evaluations = 6;
  SyntheticFem fem{p, [](double m) {
    return m < 0.2 ? 0.262 + 0.6 * (m - 0.18) : m < 0.215 ? 0.2752 : 0.2752 + (m - 0.215);
  }};
  const VerifyResult v = verifyDesign(p, fem.evaluator(true), o);
  EXPECT_TRUE(v.converged) << v.message;
}

// A design that landed without an error bar (its error run failed) gets one from a
// run of its own.
TEST(VerifyLoop, ALandedDesignWithoutAnErrorBarGetsOne) {
  const DesignProblem p = problem(0.22, Secondary::Contact);
  VerifyOptions o;
  SyntheticFem fem{p, [](double m) { return 0.05 + 0.95 * m; }};
  FemEvaluator e = fem.evaluator(false);
  int extra = 0;
  e.errorBar = [&](FemPoint& f) {
    ++extra;
    f.mu_error = 2e-3;
  };
  const VerifyResult v = verifyDesign(p, e, o);
  ASSERT_TRUE(v.converged) << v.message;
  EXPECT_EQ(extra, 1);
  EXPECT_EQ(v.fem.mu_error, 2e-3);
}

TEST(VerifyLoop, StopsWithTheBestDesignWhenTheFemCannotReachTheTarget) {
  const DesignProblem p = problem(0.22, Secondary::Contact);
  VerifyOptions o;
  o.max_evaluations = 4;
  SyntheticFem fem{p, [](double m) { return 0.3 + 0.01 * m; }};  // never below 0.3
  const VerifyResult v = verifyDesign(p, fem.evaluator(true), o);
  EXPECT_FALSE(v.converged);
  EXPECT_FALSE(v.message.empty());
  EXPECT_LE(v.history.size(), 4u);
  EXPECT_EQ(fem.error_runs, 0);
  for (const auto& h : v.history) EXPECT_GE(h.mu_fem, v.fem.mu_fem - 1e-15);
}
