#pragma once
// Time-step control shared by every implicit integrator: the TR-BDF2 constants,
// its embedded local-error constant, and a PI step-size controller with step
// rejection. TR-BDF2 (trapezoid to t + gamma h, then BDF2 to t + h) is second
// order and L-stable; with gamma = 2 - sqrt(2) both stages share one iteration
// matrix M + d C + d^2 K (d = gamma h / 2), so one factorization serves a step.
#include <algorithm>
#include <cmath>

namespace groove {

namespace trbdf2 {
inline const double gamma = 2.0 - std::sqrt(2.0);
/// Stage weight d / h = gamma / 2 = (1 - gamma) / (2 - gamma).
inline const double d_over_h = gamma / 2.0;
/// BDF2 stage: y1 = a y_gamma + b y_n + d F(y1).
inline const double a = 1.0 / (gamma * (2.0 - gamma));
inline const double b = -(1.0 - gamma) * (1.0 - gamma) / (gamma * (2.0 - gamma));
/// Local error of one step: y1 - y(t+h) = c_err h^3 y''' (checked on y' = t^2).
inline const double c_err = (3.0 * gamma * gamma - 4.0 * gamma + 2.0) / (12.0 * (2.0 - gamma));
/// h^3 y''' from the three stage slopes: 2 h [F0/g - Fg/(g(1-g)) + F1/(1-g)].
inline double errorFromSlopes(double h, double F0, double Fg, double F1) {
  const double g = gamma;
  return c_err * 2.0 * h * (F0 / g - Fg / (g * (1.0 - g)) + F1 / (1.0 - g));
}
}  // namespace trbdf2

/// PI controller (Gustafsson) for a method whose local error is O(h^3).
/// `err` is the weighted error norm of the step (accept when err <= 1).
class StepController {
 public:
  double safety = 0.9, grow_max = 4.0, shrink_min = 0.2;
  double kI = 0.3 / 3.0, kP = 0.4 / 3.0;  // exponents over k = order + 1 = 3

  /// Next step after an accepted step of size h with error err.
  double accept(double h, double err) {
    err = std::max(err, 1e-10);
    double fac = safety * std::pow(err, -kI - kP) * std::pow(err_prev_, kP);
    if (rejected_last_) fac = std::min(fac, 1.0);  // no growth right after a rejection
    rejected_last_ = false;
    err_prev_ = err;
    return h * std::clamp(fac, shrink_min, grow_max);
  }
  /// Retry size after a step of size h was rejected with error err (inf: Newton failed).
  double reject(double h, double err) {
    rejected_last_ = true;
    if (!std::isfinite(err)) return h * 0.25;
    return h * std::clamp(safety * std::pow(err, -1.0 / 3.0), shrink_min, 0.9);
  }
  void reset() { err_prev_ = 1.0; rejected_last_ = false; }
  /// The controller's memory, for checkpoints.
  double errorBefore() const { return err_prev_; }
  bool rejectedLast() const { return rejected_last_; }
  void restore(double err_prev, bool rejected_last) {
    err_prev_ = err_prev;
    rejected_last_ = rejected_last;
  }

 private:
  double err_prev_ = 1.0;
  bool rejected_last_ = false;
};

}  // namespace groove
