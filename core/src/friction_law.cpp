#include "groove/core/friction_law.hpp"

#include <cmath>

namespace groove {

double FrictionLaw::solveNode(double s_star, double k, const double* theta) const {
  if (k <= 0 || s_star <= 0) return s_star;
  // g(s) = s - s* + k mu(s): g(s*) = k mu(s*) >= 0; a node that g(0) >= 0 holds is stuck.
  auto g = [&](double s) { return s - s_star + k * mu(s, theta); };
  double lo = 0, hi = s_star;
  if (g(lo) >= 0) return 0.0;
  double s = 0.5 * (lo + hi);
  for (int it = 0; it < 200 && hi - lo > 1e-15 * s_star; ++it) {
    const double gs = g(s);
    if (gs == 0) return s;
    (gs < 0 ? lo : hi) = s;
    const double slope = 1.0 + k * dmu(s, theta);
    const double newton = s - gs / slope;
    s = (slope > 0 && newton > lo && newton < hi) ? newton : 0.5 * (lo + hi);
  }
  return s;
}

void FrictionLaw::traction(double fz, const Eigen::Vector2d& v, const double* theta, Eigen::Vector2d& F,
                           Eigen::Matrix2d& J) const {
  const double s = v.norm();
  if (fz <= 0) {
    F.setZero();
    J.setZero();
    return;
  }
  if (s == 0) {  // F ~ -mu'(0) f_z v near rest, for a law with mu(0) = 0
    F.setZero();
    J = -dmu(0.0, theta) * fz * Eigen::Matrix2d::Identity();
    return;
  }
  const Eigen::Vector2d e = v / s;
  const double strength = mu(s, theta) * fz, dstrength = dmu(s, theta) * fz;
  F = -strength * e;
  J = -(dstrength * e * e.transpose() + (strength / s) * (Eigen::Matrix2d::Identity() - e * e.transpose()));
}

}  // namespace groove
