// TR-BDF2 constants and the error estimate, checked on scalar ODEs solved
// exactly stage by stage.
#include <gtest/gtest.h>

#include <cmath>

#include "groove/core/plate_drive.hpp"
#include "groove/core/time_control.hpp"

using namespace groove;

namespace {
// One TR-BDF2 step of y' = lam y + g(t), stages solved in closed form.
struct Step {
  double y1, Fg, y_g;
};
template <typename G>
Step trbdf2Step(double lam, G g, double t, double y, double h) {
  const double d = trbdf2::d_over_h * h, ga = trbdf2::gamma;
  const double F0 = lam * y + g(t);
  const double yg = (y + d * F0 + d * g(t + ga * h)) / (1 - d * lam);
  const double y1 = (trbdf2::a * yg + trbdf2::b * y + d * g(t + h)) / (1 - d * lam);
  return {y1, lam * yg + g(t + ga * h), yg};
}
}  // namespace

TEST(TrBdf2, BothStagesShareOneIterationMatrix) {
  EXPECT_NEAR(trbdf2::d_over_h, (1 - trbdf2::gamma) / (2 - trbdf2::gamma), 1e-15);
  EXPECT_NEAR(trbdf2::a + trbdf2::b, 1.0, 1e-15);  // constants are preserved
}

TEST(TrBdf2, IsSecondOrderAndLStable) {
  const double lam = -1.0;
  double prev = 0;
  for (int n : {20, 40, 80, 160}) {
    double y = 1, h = 1.0 / n;
    for (int i = 0; i < n; ++i) y = trbdf2Step(lam, [](double) { return 0.0; }, i * h, y, h).y1;
    const double err = std::abs(y - std::exp(-1.0));
    if (prev > 0) {
      EXPECT_NEAR(prev / err, 4.0, 0.1);
    }
    prev = err;
  }
  // amplification factor -> 0 as h lam -> -inf (L-stability)
  const double amp = trbdf2Step(-1e12, [](double) { return 0.0; }, 0, 1.0, 1.0).y1;
  EXPECT_LT(std::abs(amp), 1e-10);
}

TEST(TrBdf2, ErrorEstimateMatchesTheTrueLocalError) {
  // y' = t^2: the local error is exactly c_err h^3 y''' with y''' = 2.
  const double h = 0.1;
  auto g = [](double t) { return t * t; };
  const Step s = trbdf2Step(0.0, g, 0.0, 0.0, h);
  const double exact = h * h * h / 3;
  EXPECT_NEAR(s.y1 - exact, trbdf2::c_err * h * h * h * 2, 1e-15);
  const double est = trbdf2::errorFromSlopes(h, g(0), g(trbdf2::gamma * h), g(h));
  EXPECT_NEAR(est, s.y1 - exact, 1e-15);
  // y' = -y + sin t: estimate within 10% of the true local error for small h
  auto g2 = [](double t) { return std::sin(5 * t); };
  const double hh = 1e-3, y0 = 0.3;
  const Step s2 = trbdf2Step(-1.0, g2, 0.0, y0, hh);
  // exact solution of y' = -y + sin(5t), y(0) = y0
  auto exact2 = [&](double t) {
    const double A = 1.0 / 26.0;
    return (y0 + 5 * A) * std::exp(-t) + A * (std::sin(5 * t) - 5 * std::cos(5 * t));
  };
  const double est2 = trbdf2::errorFromSlopes(hh, -y0 + g2(0), s2.Fg, -s2.y1 + g2(hh));
  EXPECT_NEAR(est2, s2.y1 - exact2(hh), 0.1 * std::abs(s2.y1 - exact2(hh)));
}

TEST(StepController, GrowsOnSmallErrorsAndShrinksOnRejection) {
  StepController c;
  EXPECT_GT(c.accept(1.0, 1e-3), 1.0);
  EXPECT_LE(c.accept(1.0, 1e-12), 4.0);  // bounded growth
  EXPECT_LT(c.reject(1.0, 10.0), 1.0);
  EXPECT_LE(c.accept(1.0, 1e-3), 1.0);  // no growth right after a rejection
  EXPECT_DOUBLE_EQ(c.reject(1.0, INFINITY), 0.25);
}

TEST(PlateDrive, RampIsSmoothAndIntegratesToTheDisplacement) {
  const PlateDrive d{2.0, 3.0};
  EXPECT_EQ(d.velocity(0), 0.0);
  EXPECT_EQ(d.velocity(3.0), 2.0);
  EXPECT_NEAR(d.velocity(3.0 - 1e-9), 2.0, 1e-8);
  EXPECT_NEAR(d.acceleration(1e-12), 0.0, 1e-10);
  // U is the integral of V (Simpson on a fine grid), and continues linearly
  double U = 0;
  const int n = 3000;
  for (int i = 0; i < n; ++i) {
    const double a = 3.0 * i / n, b = 3.0 * (i + 1) / n;
    U += (b - a) / 6 * (d.velocity(a) + 4 * d.velocity(0.5 * (a + b)) + d.velocity(b));
  }
  EXPECT_NEAR(d.displacement(3.0), U, 1e-12);
  EXPECT_NEAR(d.displacement(10.0), 2.0 * (10.0 - 1.5), 1e-12);
  const PlateDrive abrupt{2.0, 0.0};
  EXPECT_EQ(abrupt.velocity(0.0), 2.0);
  EXPECT_EQ(abrupt.displacement(4.0), 8.0);
}
