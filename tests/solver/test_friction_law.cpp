#include <gtest/gtest.h>

#include <cmath>

#include "groove/geometry/parameter.hpp"
#include "groove/solver/friction_law.hpp"

using namespace groove;

TEST(FrictionLaw, EveryBranchOfEqMuV) {
  Friction f;  // mu_s 0.38, mu_k 0.1, vc 4.81e-4, ve 7.075e-7
  const FrictionLaw law(f);
  // static branch: mu_s v / ve, through zero
  EXPECT_EQ(law.mu(0.0), 0.0);
  EXPECT_DOUBLE_EQ(law.mu(0.5 * f.ve), 0.19);
  EXPECT_DOUBLE_EQ(law.mu(f.ve), 0.38);
  EXPECT_EQ(law.branch(f.ve), FrictionLaw::Branch::Static);
  EXPECT_DOUBLE_EQ(law.dmu(0.3 * f.ve), 0.38 / f.ve);
  EXPECT_FALSE(law.slipping(f.ve));
  // weakening branch: linear from mu_s at 0 to mu_k at vc
  const double v = 0.5 * f.vc;
  EXPECT_EQ(law.branch(v), FrictionLaw::Branch::Weakening);
  EXPECT_DOUBLE_EQ(law.mu(v), 0.38 - 0.28 * 0.5);
  EXPECT_DOUBLE_EQ(law.dmu(v), -0.28 / f.vc);
  EXPECT_TRUE(law.slipping(v));
  // kinetic branch
  EXPECT_EQ(law.branch(f.vc), FrictionLaw::Branch::Kinetic);
  EXPECT_DOUBLE_EQ(law.mu(f.vc), 0.1);
  EXPECT_DOUBLE_EQ(law.mu(10.0), 0.1);
  EXPECT_EQ(law.dmu(10.0), 0.0);
  // continuity at vc, and the small jump (mu_s - mu_k) ve / vc at ve
  EXPECT_NEAR(law.mu(f.vc * (1 - 1e-12)), 0.1, 1e-10);
  EXPECT_NEAR(law.mu(f.ve) - law.mu(f.ve * (1 + 1e-12)), 0.28 * f.ve / f.vc, 1e-10);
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
