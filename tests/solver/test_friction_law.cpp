#include <gtest/gtest.h>

#include <cmath>

#include "groove/core/parameter.hpp"
#include "groove/core/velocity_weakening_law.hpp"

using namespace groove;

TEST(VelocityWeakeningLaw, EveryBranchOfEqMuVWithTheContinuousRegularisation) {
  Friction f;  // mu_s 0.38, mu_k 0.1, vc 4.81e-4, ve 7.075e-7
  const VelocityWeakeningLaw law(f);
  using B = VelocityWeakeningLaw::Branch;
  const double mu_e = 0.38 - 0.28 * f.ve / f.vc;  // the weakening branch at v_e
  EXPECT_DOUBLE_EQ(law.muE(), mu_e);
  // static branch: mu_e v / ve, through zero
  EXPECT_EQ(law.mu(0.0), 0.0);
  EXPECT_DOUBLE_EQ(law.mu(0.5 * f.ve), 0.5 * mu_e);
  EXPECT_DOUBLE_EQ(law.mu(f.ve), mu_e);
  EXPECT_EQ(law.branch(f.ve), B::Static);
  EXPECT_DOUBLE_EQ(law.dmu(0.3 * f.ve), mu_e / f.ve);
  EXPECT_FALSE(law.slipping(f.ve));
  // weakening branch: linear from mu_s at 0 to mu_k at vc
  const double v = 0.5 * f.vc;
  EXPECT_EQ(law.branch(v), B::Weakening);
  EXPECT_DOUBLE_EQ(law.mu(v), 0.38 - 0.28 * 0.5);
  EXPECT_DOUBLE_EQ(law.dmu(v), -0.28 / f.vc);
  EXPECT_TRUE(law.slipping(v));
  // kinetic branch
  EXPECT_EQ(law.branch(f.vc), B::Kinetic);
  EXPECT_DOUBLE_EQ(law.mu(f.vc), 0.1);
  EXPECT_DOUBLE_EQ(law.mu(10.0), 0.1);
  EXPECT_EQ(law.dmu(10.0), 0.0);
  // continuous at ve and at vc: no jump left at ve (the paper's static branch jumps
  // down by (mu_s - mu_k) ve / vc = 4.1e-4 there)
  EXPECT_NEAR(law.mu(f.ve * (1 + 1e-12)), law.mu(f.ve), 1e-12);
  EXPECT_NEAR(law.mu(f.vc * (1 - 1e-12)), 0.1, 1e-10);
  // at rest a node carries up to mu_s (the relaxation); the explicit step's slope
  EXPECT_EQ(law.staticLimit(), 0.38);
  EXPECT_DOUBLE_EQ(law.weakeningSlope(), 0.28 / f.vc);
  EXPECT_EQ(law.stateSize(), 0);
}

TEST(FrictionParameters, RangesAreEnforced) {
  Friction f;
  f.mu_k = 0.5;  // above mu_s
  EXPECT_THROW(f.validate(), ParameterError);
  f = {};
  f.ve = f.vc * 2;
  try {
    f.validate();
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "vc");
  }
  Material m;
  m.nu = 0.5;
  EXPECT_THROW(m.validate(), ParameterError);
  m = {};
  m.eta2 = -m.eta1;
  EXPECT_THROW(m.validate(), ParameterError);
  Loading l;
  l.pext = 0;
  EXPECT_THROW(l.validate(), ParameterError);
  l = {};
  l.V = NAN;
  EXPECT_THROW(l.validate(), ParameterError);
}
