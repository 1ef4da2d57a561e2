#include "groove/optimize/target.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "groove/core/parameter.hpp"

namespace groove {

namespace {
ReducedModel withKappa(const ReducedModel& m, double kappa) {
  // kappa = phi for a groove deeper than alpha H.
  GrooveDesign g = m.design();
  g.phi = kappa;
  g.depth = g.H;
  return ReducedModel(m.material(), m.friction(), m.loading(), g, m.alpha());
}
}  // namespace

ReachableRange reachableRange(const ReducedModel& flat, double kappa_max) {
  require("kappa-max", kappa_max, halfOpen(0.0, 1.0));
  return {withKappa(flat, kappa_max).muM(), withKappa(flat, 0.0).muM()};
}

double kappaForTarget(const ReducedModel& flat, double target, double kappa_max) {
  const ReachableRange r = reachableRange(flat, kappa_max);
  if (!(target >= r.mu_min && target <= r.mu_max) || !std::isfinite(target)) {
    std::ostringstream s;
    s.precision(6);
    s << "parameter 'target-mu' = " << target << " is not reachable; allowed: " << r.mu_min
      << " <= target-mu <= " << r.mu_max << " (kappa from " << kappa_max << " to 0)";
    throw ParameterError("target-mu", s.str());
  }
  const auto& f = flat.friction();
  const auto& m = flat.material();
  const double L = flat.design().L, H = flat.design().H;
  const double S = (target - f.mu_k) / (f.mu_s - f.mu_k);
  if (S >= 1.0) return 0.0;  // S_c is capped at 1: the flat block already reaches it
  const double drive = (f.mu_s - f.mu_k) * flat.loading().pext * L * L / (f.vc * flat.alpha() * H);
  const double per_one_minus_kappa =
      M_PI * M_PI * m.etaT() / (S * S) + 2.0 * M_PI * L * std::sqrt(m.rho * m.E1()) / S;
  return std::clamp(1.0 - drive / per_one_minus_kappa, 0.0, kappa_max);
}

}  // namespace groove
