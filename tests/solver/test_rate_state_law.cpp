// The rate-and-state law (rate_state_law.hpp): its closed forms (steady state, the
// direct effect of a velocity step, the exact state update), its node problems, and a
// 3D run that ends in steady sliding, where the plate force must equal the steady-state
// friction of the whole face.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "groove/core/rate_state_law.hpp"
#include "groove/geometry/generator.hpp"
#include "groove/solver/implicit_integrator.hpp"
#include "groove/solver/relaxation.hpp"

using namespace groove;

TEST(RateStateLaw, SteadyStateAndTheDirectEffectFollowTheClosedForms) {
  RateStateParameters p;  // a 0.01, b 0.015, f0 0.3 at v0
  const RateStateLaw law(p);
  // steady state: f0 + (a - b) ln(v / v0), up to the regularisation exp(-2 mu / a) ~ 1e-26
  for (double v : {1e-3 * p.v0, p.v0, 1e3 * p.v0})
    EXPECT_NEAR(law.steadyState(v), p.f0 + (p.a - p.b) * std::log(v / p.v0), 1e-12) << v;
  // a velocity step v1 -> v2 at fixed state: mu rises by a ln(v2 / v1) (the direct effect)
  const double v1 = p.v0, v2 = 10 * p.v0, theta = p.Dc / v1;
  EXPECT_NEAR(law.mu(v2, &theta) - law.mu(v1, &theta), p.a * std::log(10.0), 1e-12);
  // then the state evolves to the new steady state: mu falls by b ln(v2 / v1)
  double th = theta;
  for (int i = 0; i < 100; ++i) law.evolve(&th, v2, p.Dc / v2);  // 100 memory lengths
  EXPECT_NEAR(th, p.Dc / v2, 1e-12 * th);
  EXPECT_NEAR(law.mu(v2, &th) - law.mu(v1, &theta), (p.a - p.b) * std::log(10.0), 1e-12);
  // dmu is the derivative of mu at fixed state; mu rises with v, steepest at rest
  for (double v : {1e-2 * p.v0, p.v0, 1e2 * p.v0}) {
    const double h = 1e-6 * v;
    const double fd = (law.mu(v + h, &theta) - law.mu(v - h, &theta)) / (2 * h);
    EXPECT_NEAR(law.dmu(v, &theta), fd, 1e-6 * law.dmu(v, &theta)) << v;
    EXPECT_GT(law.dmu(v, &theta), 0.0);
    EXPECT_GT(law.dmu(0.0, &theta), law.dmu(v, &theta));
  }
  EXPECT_EQ(law.mu(0.0, &theta), 0.0);
  EXPECT_EQ(law.weakeningSlope(), 0.0);
  EXPECT_EQ(law.stateSize(), 1);
}

TEST(RateStateLaw, TheStateUpdateIsTheExactSolutionOfTheAgingLaw) {
  RateStateParameters p;
  const RateStateLaw law(p);
  // d theta / dt = 1 - v theta / Dc at constant v, by RK4 with 10^4 steps, against one update
  for (double v : {0.0, 0.1 * p.v0, p.v0, 30 * p.v0}) {
    for (double dt : {0.1 * p.Dc / p.v0, 3 * p.Dc / p.v0}) {
      double theta = 0.3 * p.Dc / p.v0, ref = theta;
      law.evolve(&theta, v, dt);
      const int n = 10000;
      const double h = dt / n;
      auto f = [&](double x) { return 1.0 - v * x / p.Dc; };
      for (int i = 0; i < n; ++i) {
        const double k1 = f(ref), k2 = f(ref + 0.5 * h * k1), k3 = f(ref + 0.5 * h * k2), k4 = f(ref + h * k3);
        ref += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
      EXPECT_NEAR(theta, ref, 1e-10 * ref) << "v " << v << " dt " << dt;
    }
  }
}

TEST(RateStateLaw, NodeProblemsSolveTheirBalances) {
  const RateStateLaw law(RateStateParameters{});
  const double theta = law.parameters().Dc / law.parameters().v0;
  for (double k : {1e-8, 1e-5, 1e-2})
    for (double s_star : {1e-9, 1e-6, 1e-4, 1e-2}) {
      const double s = law.solveNode(s_star, k, &theta);
      EXPECT_GE(s, 0.0);
      EXPECT_LE(s, s_star);
      EXPECT_NEAR(s - s_star + k * law.mu(s, &theta), 0.0, 1e-12 * s_star) << k << " " << s_star;
    }
  // traction: F = -mu(|v|) f_z v / |v|, J its derivative (central differences)
  const Eigen::Vector2d v(3e-5, -1e-5);
  Eigen::Vector2d F;
  Eigen::Matrix2d J;
  law.traction(2.0, v, &theta, F, J);
  EXPECT_LT((F + law.mu(v.norm(), &theta) * 2.0 * v.normalized()).norm(), 1e-15);
  for (int c = 0; c < 2; ++c) {
    Eigen::Vector2d dv = Eigen::Vector2d::Zero(), Fp, Fm;
    Eigen::Matrix2d unused;
    dv[c] = 1e-11;
    law.traction(2.0, v + dv, &theta, Fp, unused);
    law.traction(2.0, v - dv, &theta, Fm, unused);
    EXPECT_LT((J.col(c) - (Fp - Fm) / 2e-11).norm(), 1e-5 * J.norm()) << c;
  }
}

TEST(RateStateLaw, RangesAreEnforced) {
  RateStateParameters p;
  p.Dc = 0;
  try {
    RateStateLaw law(p);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "Dc");
  }
}

// A velocity-strengthening face (a > b) pushed at V ends in steady sliding: every
// node slides at V, the state is D_c / V, and the plate force is the steady-state
// friction of the whole face, F_T / F_N = mu_ss(V) = f0 + (a - b) ln(V / v0). The
// implicit integrator on the coarse flat block, through the law's state and node problems.
TEST(RateStateLaw, AFlatBlockPushedAtVSlidesAtTheSteadyStateFriction) {
  GrooveDesign g;
  g.L = 2.0;
  g.phi = 0;
  MeshOptions mo;
  mo.dx = 0.25;
  mo.half = true;
  RateStateParameters p;
  p.a = 0.015;
  p.b = 0.005;
  p.f0 = 0.3;
  p.Dc = 1e-5;
  p.v0 = 0.1 * Loading{}.V;  // mu_ss(V) = 0.3 + 0.01 ln 10 = 0.323
  auto law = std::make_shared<RateStateLaw>(p);
  const BlockModel block(generateMesh(g, mo), g, Material{}, Friction{}, Loading{}, law);
  const RelaxationResult relaxed = relax(block);
  ImplicitOptions opt;
  ImplicitIntegrator integrator(block, relaxed, opt);
  const double U_end = 0.01 * g.L;
  Sample s = integrator.observe();
  while (s.U < U_end && !integrator.failed()) {
    integrator.step();
    s = integrator.observe();
  }
  ASSERT_FALSE(integrator.failed()) << integrator.diagnose();
  std::printf("steady sliding at U = %.4f after %ld steps: F_T/F_N %.6f, mu_ss(V) %.6f\n", s.U,
              integrator.steps(), s.FT_FN, law->steadyState(Loading{}.V));
  EXPECT_NEAR(s.S_tilde, 1.0, 1e-12);  // every node slides
  EXPECT_NEAR(s.FT_FN, law->steadyState(Loading{}.V), 1e-3 * p.f0);
}
