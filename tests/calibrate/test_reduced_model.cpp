// The closed forms of the reduced model against values computed here by other
// means (root finding on eq. sc_ver1 and on the dispersion relation), and their
// internal consistency.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "groove/reduced/reduced_model.hpp"

using namespace groove;

namespace {
ReducedModel model(double pext, double phi, double depth, double alpha = 0.2) {
  GrooveDesign g;
  g.phi = phi;
  g.depth = depth;
  Loading ld;
  ld.pext = pext;
  return ReducedModel(Material{}, Friction{}, ld, g, alpha);
}

// Independent: S_c* as the root of eq. (sc_ver1),
//   pi^2 (1-k) eta_t S^-2 + 2 pi (1-k) L sqrt(rho E1) S^-1 = (mu_S-mu_K) P L^2/(v_c alpha H),
// by bisection on S, written from the paper's equation and the raw parameters.
double scStarByBisection(double pext, double kap, double alpha) {
  const double E = 1, nu = 0.34, rho = 1, eta1 = 2.83, eta2 = 2.83, L = 4, H = 1;
  const double mus = 0.38, muk = 0.1, vc = 4.81e-4;
  const double E1 = E / ((1 + nu) * (1 - nu)), etat = eta1 * (eta1 + 2 * eta2) / (eta1 + eta2);
  auto g = [&](double S) {
    return M_PI * M_PI * (1 - kap) * etat / (S * S) +
           2 * M_PI * (1 - kap) * L * std::sqrt(rho * E1) / S -
           (mus - muk) * pext * L * L / (vc * alpha * H);
  };
  double lo = 1e-6, hi = 100;  // g decreasing in S
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct Case {
  double pext, phi, depth, kappa;
};
}  // namespace

class ClosedForm : public ::testing::TestWithParam<Case> {};

TEST_P(ClosedForm, MatchesIndependentValues) {
  const Case c = GetParam();
  const ReducedModel m = model(c.pext, c.phi, c.depth);
  EXPECT_NEAR(m.kappa(), c.kappa, 1e-15);
  const double sc = scStarByBisection(c.pext, c.kappa, 0.2);
  EXPECT_NEAR(m.ScStar(), sc, 1e-12 * sc);
  EXPECT_DOUBLE_EQ(m.Sc(), std::min(sc, 1.0));
  EXPECT_NEAR(m.muM(), 0.1 + 0.28 * std::min(sc, 1.0), 1e-12);
  // eq. sc_ver3 written out with the raw numbers.
  const double approx = M_PI * std::sqrt((1 - c.kappa) * 0.2 / 0.28 * (4.245 * 4.81e-4) / c.pext) / 4;
  EXPECT_NEAR(m.ScApprox(), approx, 1e-12);
  EXPECT_NEAR(m.muMApprox(), 0.1 + 0.28 * approx, 1e-12);  // eq. muM_Pext_kappa = eq. muM_Sc o sc_ver3
}

INSTANTIATE_TEST_SUITE_P(PaperCases, ClosedForm,
                         ::testing::Values(Case{0.003, 0.0, 0.5, 0.0}, Case{0.003, 0.5, 0.5, 0.5},
                                           Case{0.006, 0.0, 0.5, 0.0}, Case{0.006, 0.5, 0.5, 0.5}),
                         [](const auto& info) {
                           return "pext" + std::to_string(int(info.param.pext * 1000)) + "em3_phi" +
                                  std::to_string(int(info.param.phi * 10));
                         });

TEST(ClosedForm, PublishedNumbersForTheFlatBlock) {
  // Hand calculation, P_ext = 0.003, kappa = 0: E1 = 1/(1.34 * 0.66), eta_t = 1.5 * 2.83.
  const ReducedModel m = model(0.003, 0.0, 0.0);
  EXPECT_NEAR(m.material().E1(), 1.130710, 1e-6);
  EXPECT_NEAR(m.material().etaT(), 4.245, 1e-12);
  EXPECT_NEAR(m.ScStar(), 0.651551, 1e-6);
  EXPECT_NEAR(m.muM(), 0.282434, 1e-6);
}

TEST(ClosedForm, KappaIsContinuousAtAlphaH) {
  const double alpha = 0.2, phi = 0.6;
  const double below = kappa(phi, alpha * 1.0 - 1e-12, 1.0, alpha);
  const double above = kappa(phi, alpha * 1.0 + 1e-12, 1.0, alpha);
  EXPECT_NEAR(below, phi, 1e-10);
  EXPECT_NEAR(above, phi, 0.0);
  EXPECT_NEAR(kappa(phi, 0.05, 1.0, alpha), phi * 0.05 / 0.2, 1e-15);
  EXPECT_EQ(kappa(phi, 0.0, 1.0, alpha), 0.0);
}

TEST(ClosedForm, ScIsCappedAtOne) {
  // Low pressure: the viscosity wins everywhere and S_c* > 1.
  const ReducedModel m = model(1e-5, 0.0, 0.0);
  EXPECT_GT(m.ScStar(), 1.0);
  EXPECT_EQ(m.Sc(), 1.0);
  EXPECT_NEAR(m.muM(), 0.38, 1e-15);
}

TEST(ClosedForm, ApproximationMeetsExactFormAsScGoesToZero) {
  double prev = INFINITY;
  for (double p : {1e-2, 1e-1, 1.0, 10.0, 100.0, 1000.0}) {
    const ReducedModel m = model(p, 0.5, 0.5);
    const double rel = std::abs(m.ScApprox() / m.ScStar() - 1.0);
    EXPECT_LT(rel, prev);  // monotone approach
    prev = rel;
  }
  EXPECT_LT(prev, 0.01);
}

// The dispersion relation (eq. lambda_m) a l^2 + b l + c = 0: Re(lambda_1)
// changes sign where b = 0, which is eq. sc_ver3, and the oscillation (Im) ends
// where the discriminant vanishes, which is eq. sc_ver1 = S_c*. Bulk slip needs
// both (Re > 0, Im = 0): S_c* is the critical extent.
TEST(Stability, SignChangesSitAtTheClosedForms) {
  for (double p : {0.003, 0.006}) {
    for (double phi : {0.0, 0.5}) {
      const ReducedModel m = model(p, phi, 0.5);
      const double Sa = m.ScApprox(), Ss = m.ScStar();
      ASSERT_LT(Sa, Ss);
      EXPECT_LT(m.lambda(1, Sa * (1 - 1e-9)).real(), 0.0);
      EXPECT_GT(m.lambda(1, Sa * (1 + 1e-9)).real(), 0.0);
      EXPECT_NEAR(m.lambda(1, Sa).real(), 0.0, 1e-12);
      EXPECT_NE(m.lambda(1, Ss * (1 - 1e-6)).imag(), 0.0);
      EXPECT_EQ(m.lambda(1, Ss * (1 + 1e-6)).imag(), 0.0);
      EXPECT_EQ(m.classify(0.5 * Sa), ReducedModel::Stability::Stable);
      EXPECT_EQ(m.classify(0.5 * (Sa + Ss)), ReducedModel::Stability::OscillatoryUnstable);
      EXPECT_EQ(m.classify(std::min(1.0, 1.01 * Ss)), ReducedModel::Stability::Unstable);
    }
  }
}

TEST(Stability, LambdaSolvesTheDispersionRelation) {
  const ReducedModel m = model(0.003, 0.5, 0.5);
  const double k = 1 - m.kappa(), L = 4;
  const double drive = 0.28 * 0.003 * L * L / (4.81e-4 * 0.2);
  for (int mode : {1, 2, 3}) {
    for (double S : {0.1, 0.4, 0.42, 0.7, 1.0}) {
      const std::complex<double> l = m.lambda(mode, S);
      const double km = mode * M_PI;
      const std::complex<double> res = k * L * L * l * l + k * m.material().E1() * km * km / (S * S) +
                                       k * 4.245 * km * km / (S * S) * l - drive * l;
      EXPECT_LT(std::abs(res), 1e-9 * (1 + std::abs(drive * l)));
    }
  }
  // Higher modes are more stable: mode 1 destabilises first.
  EXPECT_GT(m.lambda(1, 0.6).real(), m.lambda(2, 0.6).real());
}

TEST(QuasiStatic, ProfilesSatisfyTheBoundaryAndMatchingConditions) {
  const ReducedModel m = model(0.003, 0.5, 0.5);
  const double L = 4, U = 0.004;
  const double S = m.StildeOfU(U), SL = S * L, h = 1e-6;
  EXPECT_NEAR(m.qa(0.0, U), U, 1e-15);                     // q(0) = U
  EXPECT_NEAR(m.q0(L + h) - m.q0(L - h), 0.0, 1e-15);      // dq/dy(L) = 0
  EXPECT_NEAR(m.q1(SL, S), m.q0(SL), 1e-15);               // continuity
  EXPECT_NEAR((m.q1(SL + h, S) - m.q1(SL - h, S)) / (2 * h),
              (m.q0(SL + h) - m.q0(SL - h)) / (2 * h), 1e-9);  // slope continuity
  // Quasi-static equilibrium E1 q'' = mu P/((1-k) alpha H): mu_S in the slip zone.
  const double f0 = 0.003 / (0.5 * 0.2), E1 = m.material().E1();
  auto second = [&](auto q, double y) { return (q(y + 1e-3) - 2 * q(y) + q(y - 1e-3)) / 1e-6; };
  EXPECT_NEAR(E1 * second([&](double y) { return m.q1(y, S); }, 0.3 * SL), 0.38 * f0, 1e-6);
  EXPECT_NEAR(E1 * second([&](double y) { return m.q0(y); }, 0.5 * (SL + L)), 0.1 * f0, 1e-6);
  EXPECT_NEAR(m.UOfStilde(S), U, 1e-15);
  EXPECT_NEAR(m.FTFNQuasiStatic(U), 0.1 + 0.28 * S, 1e-15);
}
