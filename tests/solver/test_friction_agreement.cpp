// One friction law for every solver. The implicit scheme's node force (traction), the
// explicit scheme's node solve (solveNode), the strength the reduced model integrates
// (mu) and the relaxation's bound (staticLimit) agree branch by branch; and the
// generic FrictionLaw paths, which a new law inherits, agree with the closed forms of
// the paper's law.
#include <gtest/gtest.h>

#include <cmath>

#include "groove/core/velocity_weakening_law.hpp"

using namespace groove;

namespace {
// The paper's strength and nothing else: it inherits FrictionLaw's generic node solve
// (bracketed Newton) and traction (the formula), an independent path to the closed forms.
class StrengthOnly final : public FrictionLaw {
 public:
  explicit StrengthOnly(const VelocityWeakeningLaw& law) : law_(law) {}
  std::string name() const override { return "strength-only"; }
  double mu(double v, const double*) const override { return law_.mu(v); }
  double dmu(double v, const double*) const override { return law_.dmu(v); }
  double staticLimit(const double*) const override { return law_.staticLimit(); }
  double weakeningSlope() const override { return law_.weakeningSlope(); }
  double slipSpeed() const override { return law_.slipSpeed(); }

 private:
  const VelocityWeakeningLaw& law_;
};
}  // namespace

TEST(FrictionLaw, TheIntegratorsNodeProblemsAgreeBranchByBranch) {
  const VelocityWeakeningLaw law{Friction{}};
  const StrengthOnly generic(law);
  const Friction& f = law.parameters();
  using B = VelocityWeakeningLaw::Branch;
  // A node of mass m under f_z over a step dt: k = dt f_z / m is below the stable
  // step's 1 / weakening slope = 1.7e-3.
  const double m = 1.0, dt = 1e-3, fz = 0.1, k = dt * fz / m;
  const Eigen::Vector2d e(0.6, 0.8);
  const struct {
    double s;
    B branch;
  } cases[] = {{0.3 * f.ve, B::Static},         {0.9 * f.ve, B::Static},
               {0.5 * (f.ve + f.vc), B::Weakening}, {0.99 * f.vc, B::Weakening},
               {2.0 * f.vc, B::Kinetic}};
  for (const auto& c : cases) {
    const double s = c.s;
    ASSERT_EQ(law.branch(s), c.branch);
    // implicit: F(s e) = -mu(s) f_z e
    Eigen::Vector2d F, Fg;
    Eigen::Matrix2d J, Jg;
    law.traction(fz, s * e, nullptr, F, J);
    EXPECT_LT((F + law.mu(s) * fz * e).norm(), 1e-15) << "s " << s;
    // J = dF/dv, by central differences inside the branch
    for (int col = 0; col < 2; ++col) {
      const double h = 1e-6 * s;
      Eigen::Vector2d dv = Eigen::Vector2d::Zero(), Fp, Fm;
      dv[col] = h;
      Eigen::Matrix2d unused;
      law.traction(fz, s * e + dv, nullptr, Fp, unused);
      law.traction(fz, s * e - dv, nullptr, Fm, unused);
      const Eigen::Vector2d fd = (Fp - Fm) / (2 * h);
      EXPECT_LT((J.col(col) - fd).norm(), 1e-6 * J.norm() + 1e-12) << "s " << s << " col " << col;
    }
    // explicit: the node pushed to s* = s + k mu(s) is brought back to s, and there the
    // implicit node's backward-Euler balance m (s - s*) e / dt = F(s e) holds
    const double s_star = s + k * law.mu(s);
    EXPECT_NEAR(law.solveNode(s_star, k), s, 1e-12 * s_star) << "s " << s;
    EXPECT_LT((m * (s - s_star) / dt * e - F).norm(), 1e-12 * fz) << "s " << s;
    // the generic paths of a new law give the same
    generic.traction(fz, s * e, nullptr, Fg, Jg);
    EXPECT_LT((Fg - F).norm(), 1e-14 * fz) << "s " << s;
    EXPECT_LT((Jg - J).norm(), 1e-9 * J.norm()) << "s " << s;
    EXPECT_NEAR(generic.solveNode(s_star, k), s, 1e-12 * s_star) << "s " << s;
  }
  // at rest: no force, the static slope; the relaxation's bound is no lower than the
  // strength of any node in the static region
  Eigen::Vector2d F;
  Eigen::Matrix2d J;
  law.traction(fz, Eigen::Vector2d::Zero(), nullptr, F, J);
  EXPECT_EQ(F.norm(), 0.0);
  EXPECT_DOUBLE_EQ(J(0, 0), -law.muE() / f.ve * fz);
  EXPECT_GE(law.staticLimit(), law.mu(f.ve));
  // no normal force, no friction
  law.traction(0.0, e, nullptr, F, J);
  EXPECT_EQ(F.norm() + J.norm(), 0.0);
}
