#include "groove/core/velocity_weakening_law.hpp"

namespace groove {

VelocityWeakeningLaw::VelocityWeakeningLaw(const Friction& f) : f_(f) {}

double VelocityWeakeningLaw::mu(double v, const double*) const {
  switch (branch(v)) {
    case Branch::Static: return muE() * v / f_.ve;
    case Branch::Weakening: return f_.mu_s - (f_.mu_s - f_.mu_k) * v / f_.vc;
    default: return f_.mu_k;
  }
}

double VelocityWeakeningLaw::dmu(double v, const double*) const {
  switch (branch(v)) {
    case Branch::Static: return muE() / f_.ve;
    case Branch::Weakening: return -(f_.mu_s - f_.mu_k) / f_.vc;
    default: return 0.0;
  }
}

VelocityWeakeningLaw::Branch VelocityWeakeningLaw::nodeBranch(double s_star, double k) const {
  return branch(solveNode(s_star, k));
}

double VelocityWeakeningLaw::solveNode(double s_star, double k, const double* theta) const {
  if (k <= 0 || s_star <= 0) return s_star;
  const double s = s_star / (1.0 + k * muE() / f_.ve);
  if (s <= f_.ve) return s;
  const double denom = 1.0 - k * (f_.mu_s - f_.mu_k) / f_.vc;
  if (denom > 0) {
    const double sw = (s_star - k * f_.mu_s) / denom;
    if (sw > f_.ve && sw < f_.vc) return sw;
  }
  const double sk = s_star - k * f_.mu_k;
  if (sk >= f_.vc) return sk;
  // Only beyond the stable step (denom <= 0), where the root need not be unique.
  return FrictionLaw::solveNode(s_star, k, theta);
}

void VelocityWeakeningLaw::traction(double fz, const Eigen::Vector2d& v, const double* theta, Eigen::Vector2d& F,
                                    Eigen::Matrix2d& J) const {
  if (fz > 0 && branch(v.norm()) == Branch::Static) {  // linear: no direction needed, exact at v = 0
    const double c = muE() * fz / f_.ve;
    F = -c * v;
    J = -c * Eigen::Matrix2d::Identity();
    return;
  }
  FrictionLaw::traction(fz, v, theta, F, J);  // the formula, off the static branch
}

}  // namespace groove
