#pragma once
// FrictionLaw: the regularised local friction coefficient of paper eq. (mu_v),
//   mu = mu_s v/ve                     for 0 <= v <= ve   (static region)
//   mu = mu_s - (mu_s - mu_k) v/vc     for ve < v < vc    (velocity weakening)
//   mu = mu_k                          for v >= vc        (kinetic)
// It returns only the strength mu(v) and its slope; the contact objects turn it
// into a traction. Piecewise linear, so a semismooth Newton that has found every
// node's branch solves the stage equations exactly.
#include "groove/solver/physics.hpp"

namespace groove {

class FrictionLaw {
 public:
  enum class Branch { Static, Weakening, Kinetic };

  explicit FrictionLaw(const Friction& f) : f_(f) {}

  Branch branch(double v) const {
    if (v <= f_.ve) return Branch::Static;
    if (v < f_.vc) return Branch::Weakening;
    return Branch::Kinetic;
  }
  /// mu(v) for a slip speed v >= 0.
  double mu(double v) const {
    switch (branch(v)) {
      case Branch::Static: return f_.mu_s * v / f_.ve;
      case Branch::Weakening: return f_.mu_s - (f_.mu_s - f_.mu_k) * v / f_.vc;
      default: return f_.mu_k;
    }
  }
  /// d mu / dv (the one-sided slope of the branch v falls in).
  double dmu(double v) const {
    switch (branch(v)) {
      case Branch::Static: return f_.mu_s / f_.ve;
      case Branch::Weakening: return -(f_.mu_s - f_.mu_k) / f_.vc;
      default: return 0.0;
    }
  }
  /// A node slips when v > ve (it counts towards the slip area S).
  bool slipping(double v) const { return v > f_.ve; }
  const Friction& parameters() const { return f_; }

 private:
  Friction f_;
};

}  // namespace groove
