#include "groove/solver/contact.hpp"

namespace groove {

NormalContact normalContact(double u_z, double vz_star, double dt, double m) {
  if (u_z + dt * vz_star < 0) {
    const double v = -u_z / dt;
    return {v, m * (v - vz_star) / dt, true};
  }
  return {vz_star, 0.0, false};
}

FrictionSolve solveFriction(double s_star, double k, const Friction& f) {
  if (k <= 0 || s_star <= 0) return {s_star, FrictionBranch::None};
  const double s = s_star / (1.0 + k * f.mu_s / f.ve);
  if (s <= f.ve) return {s, FrictionBranch::Static};
  const double denom = 1.0 - k * (f.mu_s - f.mu_k) / f.vc;
  if (denom > 0) {
    const double sw = (s_star - k * f.mu_s) / denom;
    if (sw > f.ve && sw < f.vc) return {sw, FrictionBranch::Weakening};
  }
  const double sk = s_star - k * f.mu_k;
  if (sk >= f.vc) return {sk, FrictionBranch::Kinetic};
  return {f.ve, FrictionBranch::Jump};
}

}  // namespace groove
