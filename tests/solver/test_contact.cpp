// Every branch of the node-local contact and friction solves.
#include <gtest/gtest.h>

#include <algorithm>

#include "groove/core/velocity_weakening_law.hpp"
#include "groove/solver/contact.hpp"

using namespace groove;

TEST(NormalContact, ClosesOnPenetrationAndOpensOtherwise) {
  // would penetrate: lands exactly on z = 0, pushed up by m (v - v*) / dt
  NormalContact c = normalContact(1e-6, -1.0, 1e-3, 2.0);
  EXPECT_TRUE(c.closed);
  EXPECT_DOUBLE_EQ(1e-6 + 1e-3 * c.v_z, 0.0);
  EXPECT_DOUBLE_EQ(c.f_z, 2.0 * (c.v_z + 1.0) / 1e-3);
  EXPECT_GT(c.f_z, 0.0);
  // moving away: open, no force
  c = normalContact(0.0, 0.5, 1e-3, 2.0);
  EXPECT_FALSE(c.closed);
  EXPECT_EQ(c.f_z, 0.0);
  EXPECT_EQ(c.v_z, 0.5);
  // above the substrate and not reaching it this step: open
  c = normalContact(1e-2, -1.0, 1e-3, 2.0);
  EXPECT_FALSE(c.closed);
}

namespace {
// The residual of the node's momentum balance m (s - s*) / dt + mu(s) f_z, per m / dt.
double residual(double s, double s_star, double k, const VelocityWeakeningLaw& law) {
  return (s - s_star) + k * law.mu(s);
}
}  // namespace

TEST(VelocityWeakeningNodeSolve, EveryBranchSolvesTheNodeBalance) {
  const VelocityWeakeningLaw law{Friction{}};  // ve 7.075e-7, vc 4.81e-4
  const Friction& f = law.parameters();
  using B = VelocityWeakeningLaw::Branch;
  // static: a small push is held at a creep speed below v_e
  double s = law.solveNode(1e-4, 1e-3);
  EXPECT_EQ(law.nodeBranch(1e-4, 1e-3), B::Static);
  EXPECT_LE(s, f.ve);
  EXPECT_NEAR(residual(s, 1e-4, 1e-3, law), 0.0, 1e-16);
  // weakening: a push beyond the static strength with a weak normal force
  const double k = 1e-4;
  s = law.solveNode(2e-4 + k * 0.38, k);
  EXPECT_EQ(law.nodeBranch(2e-4 + k * 0.38, k), B::Weakening);
  EXPECT_GT(s, f.ve);
  EXPECT_LT(s, f.vc);
  EXPECT_NEAR(residual(s, 2e-4 + k * 0.38, k, law), 0.0, 1e-16);
  // kinetic
  s = law.solveNode(1e-2, k);
  EXPECT_EQ(law.nodeBranch(1e-2, k), B::Kinetic);
  EXPECT_NEAR(s, 1e-2 - k * 0.1, 1e-18);
  EXPECT_NEAR(residual(s, 1e-2, k, law), 0.0, 1e-16);
  // no normal force or no motion: nothing to do
  EXPECT_EQ(law.solveNode(1e-3, 0.0), 1e-3);
  EXPECT_EQ(law.solveNode(0.0, 1.0), 0.0);
}

// The law is continuous, so below the stable step (k (mu_S - mu_K) < v_c) s + k mu(s)
// increases with s and exactly one branch holds the root: every solve satisfies its
// node balance to round-off. Checked on a sweep over s* and k, beyond the stable step
// too (where the closed forms miss and the bracketed solve of FrictionLaw takes over).
TEST(VelocityWeakeningNodeSolve, EverySolveSatisfiesTheBalanceAcrossBranches) {
  const VelocityWeakeningLaw law{Friction{}};
  using B = VelocityWeakeningLaw::Branch;
  int seen[3] = {0, 0, 0};
  for (double k = 1e-7; k < 1.0; k *= 1.7) {
    for (double s_star = 1e-9; s_star < 1.0; s_star *= 1.3) {
      const double s = law.solveNode(s_star, k);
      ++seen[int(law.branch(s))];
      const double tol = (k * law.weakeningSlope() < 1 ? 1e-12 : 1e-9) * std::max(s_star, 1e-12);
      EXPECT_NEAR(residual(s, s_star, k, law), 0.0, tol) << "k " << k << " s* " << s_star;
      EXPECT_GE(s, 0.0);
      EXPECT_LE(s, s_star);  // friction never accelerates a node
    }
  }
  EXPECT_GT(seen[int(B::Static)], 0);
  EXPECT_GT(seen[int(B::Weakening)], 0);
  EXPECT_GT(seen[int(B::Kinetic)], 0);
}
