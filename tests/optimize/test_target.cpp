#include <gtest/gtest.h>

#include "groove/core/parameter.hpp"
#include "groove/optimize/target.hpp"

using namespace groove;

namespace {
ReducedModel flat(double pext) {
  Loading ld;
  ld.pext = pext;
  GrooveDesign g;
  g.phi = 0;
  return ReducedModel(Material{}, Friction{}, ld, g, 0.2);
}
}  // namespace

TEST(Target, InverseReproducesTheClosedForm) {
  for (double pext : {0.003, 0.006}) {
    const ReducedModel m = flat(pext);
    for (double kappa : {0.0, 0.1, 0.3, 0.5, 0.75, 0.9}) {
      GrooveDesign g;
      g.phi = kappa;
      g.depth = 1.0;  // deeper than alpha H: kappa = phi
      const ReducedModel design(Material{}, Friction{}, m.loading(), g, 0.2);
      ASSERT_NEAR(design.kappa(), kappa, 1e-15);
      EXPECT_NEAR(kappaForTarget(m, design.muM(), 0.95), kappa, 1e-10) << pext;
    }
  }
}

TEST(Target, UnreachableTargetsNameTheRange) {
  const ReducedModel m = flat(0.003);
  const ReachableRange r = reachableRange(m, 0.75);
  EXPECT_NEAR(r.mu_max, 0.282434, 1e-6);
  EXPECT_LT(r.mu_min, r.mu_max);
  try {
    kappaForTarget(m, 0.35, 0.75);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "target-mu");
    EXPECT_NE(std::string(e.what()).find("0.282434"), std::string::npos) << e.what();
  }
  EXPECT_THROW(kappaForTarget(m, r.mu_min - 1e-6, 0.75), ParameterError);
  EXPECT_NEAR(kappaForTarget(m, r.mu_min, 0.75), 0.75, 1e-10);
}
