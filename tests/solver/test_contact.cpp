// Every branch of the node-local contact and friction solves.
#include <gtest/gtest.h>

#include "groove/solver/contact.hpp"
#include "groove/solver/friction_law.hpp"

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
double residual(double s, double s_star, double k, const Friction& f) {
  return (s - s_star) + k * FrictionLaw(f).mu(s);
}
}  // namespace

TEST(SolveFriction, EveryBranchSolvesTheNodeBalance) {
  const Friction f;  // ve 7.075e-7, vc 4.81e-4
  // static: a small push is held at a creep speed below v_e
  FrictionSolve r = solveFriction(1e-4, 1e-3, f);
  EXPECT_EQ(r.branch, FrictionBranch::Static);
  EXPECT_LE(r.s, f.ve);
  EXPECT_NEAR(residual(r.s, 1e-4, 1e-3, f), 0.0, 1e-16);
  // weakening: a push beyond the static strength with a weak normal force
  const double k = 1e-4;
  r = solveFriction(2e-4 + k * 0.38, k, f);
  EXPECT_EQ(r.branch, FrictionBranch::Weakening);
  EXPECT_GT(r.s, f.ve);
  EXPECT_LT(r.s, f.vc);
  EXPECT_NEAR(residual(r.s, 2e-4 + k * 0.38, k, f), 0.0, 1e-16);
  // kinetic
  r = solveFriction(1e-2, k, f);
  EXPECT_EQ(r.branch, FrictionBranch::Kinetic);
  EXPECT_NEAR(r.s, 1e-2 - k * 0.1, 1e-18);
  EXPECT_NEAR(residual(r.s, 1e-2, k, f), 0.0, 1e-16);
  // no normal force or no motion: nothing to do
  EXPECT_EQ(solveFriction(1e-3, 0.0, f).branch, FrictionBranch::None);
  EXPECT_EQ(solveFriction(0.0, 1.0, f).s, 0.0);
}

// Above v_e the weakening branch always catches s* > v_e + k mu_S while
// k (mu_S - mu_K) < v_c (the stable step), and the kinetic branch catches it
// beyond; so the guard for the jump of mu at v_e is never needed, and every
// solve satisfies its node balance exactly. Checked on a sweep over s* and k.
TEST(SolveFriction, EverySolveSatisfiesTheBalanceAcrossBranches) {
  const Friction f;
  int seen[5] = {0, 0, 0, 0, 0};
  for (double k = 1e-7; k < 1.0; k *= 1.7) {
    for (double s_star = 1e-9; s_star < 1.0; s_star *= 1.3) {
      const FrictionSolve r = solveFriction(s_star, k, f);
      ++seen[int(r.branch)];
      ASSERT_NE(r.branch, FrictionBranch::Jump) << "k " << k << " s* " << s_star;
      EXPECT_NEAR(residual(r.s, s_star, k, f), 0.0, 1e-12 * std::max(s_star, 1e-12))
          << "k " << k << " s* " << s_star;
      EXPECT_GE(r.s, 0.0);
      EXPECT_LE(r.s, s_star);  // friction never accelerates a node
    }
  }
  EXPECT_GT(seen[int(FrictionBranch::Static)], 0);
  EXPECT_GT(seen[int(FrictionBranch::Weakening)], 0);
  EXPECT_GT(seen[int(FrictionBranch::Kinetic)], 0);
}
