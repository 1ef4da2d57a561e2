#pragma once
// RateStateLaw: rate-and-state friction with one state variable theta per node
// (Dieterich-Ruina, aging law), regularised at v = 0 as in Rice and Ben-Zion (1996)
// and Lapusta et al. (2000), the form PyLith and SEAS codes use:
//   mu(v, theta) = a asinh( v / (2 v_0) exp(psi / a) ),  psi = f_0 + b ln(v_0 theta / D_c)
//   d theta / dt = 1 - v theta / D_c
// At steady state (theta = D_c / v) mu = f_0 + (a - b) ln(v / v_0) up to the
// regularisation (relative exp(-2 mu / a)): velocity weakening for b > a. At fixed
// theta mu rises with v (the direct effect a), so every node problem has one root
// and the explicit scheme needs no friction limit on its step.
// The state is advanced by the exact solution of the aging law at the step's speed,
//   theta(t + dt) = D_c / v + (theta - D_c / v) exp(-v dt / D_c)   (theta + dt at v = 0),
// which is stable for any step. This file is the whole law: it is the example of how
// a law is added (friction_law.hpp).
#include <cmath>
#include <string>

#include "groove/core/friction_law.hpp"
#include "groove/core/parameter.hpp"

namespace groove {

struct RateStateParameters {
  double a = 0.01;       ///< direct effect
  double b = 0.015;      ///< evolution effect (b > a: steady-state velocity weakening)
  double Dc = 1e-4;      ///< memory length D_c (in units of H)
  double v0 = 2.83e-5;   ///< reference speed (default: the paper's V)
  double f0 = 0.3;       ///< steady-state mu at v_0
  double theta0 = 0;     ///< initial state; 0: D_c / v_0 (steady state at v_0)
  double v_slip = 0;     ///< a node slips above it (S~); 0: 2.5e-2 v_0, as the paper's v_e / V

  void validate() const {
    require("a", a, positive());
    require("b", b, nonNegative());
    require("Dc", Dc, positive());
    require("v0", v0, positive());
    require("f0", f0, positive());
    require("theta0", theta0, nonNegative());
    require("v-slip", v_slip, nonNegative());
  }
};

class RateStateLaw final : public FrictionLaw {
 public:
  explicit RateStateLaw(const RateStateParameters& p) : p_(p) {
    p_.validate();
    if (p_.theta0 == 0) p_.theta0 = p_.Dc / p_.v0;
    if (p_.v_slip == 0) p_.v_slip = 2.5e-2 * p_.v0;
  }
  std::string name() const override { return "rate-state"; }

  int stateSize() const override { return 1; }
  void initialState(double* theta) const override { theta[0] = p_.theta0; }
  void evolve(double* theta, double v, double dt) const override {
    if (v <= 0) {
      theta[0] += dt;
      return;
    }
    const double ss = p_.Dc / v;
    theta[0] = ss + (theta[0] - ss) * std::exp(-v * dt / p_.Dc);
  }

  double mu(double v, const double* theta) const override { return p_.a * std::asinh(v * scale(theta)); }
  double dmu(double v, const double* theta) const override {
    const double c = scale(theta), x = v * c;
    return p_.a * c / std::sqrt(1.0 + x * x);
  }
  /// At rest the law creeps under any load; the relaxation takes its strength at v_0.
  double staticLimit(const double* theta) const override { return mu(p_.v0, theta); }
  double weakeningSlope() const override { return 0.0; }
  double slipSpeed() const override { return p_.v_slip; }

  /// The steady-state mu at slip speed v (theta = D_c / v), for tests and users.
  double steadyState(double v) const {
    const double theta = p_.Dc / v;
    return mu(v, &theta);
  }
  const RateStateParameters& parameters() const { return p_; }

 private:
  // exp(psi / a) / (2 v_0): mu = a asinh(v scale)
  double scale(const double* theta) const {
    const double psi = p_.f0 + p_.b * std::log(p_.v0 * theta[0] / p_.Dc);
    return std::exp(psi / p_.a) / (2.0 * p_.v0);
  }
  RateStateParameters p_;
};

}  // namespace groove
