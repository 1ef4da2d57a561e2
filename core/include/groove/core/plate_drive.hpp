#pragma once
// PlateDrive: the prescribed plate motion. The plate accelerates smoothly from
// rest to V over t_ramp (V(t) = V (3x^2 - 2x^3), x = t / t_ramp) and then moves
// at V. A jump from 0 to V would put a viscous stress eta V / dx on the first
// element that no physics asks for and that grows without bound under mesh
// refinement; the ramp removes it, and shifts U by only V t_ramp / 2. The plate
// may rest for t_hold first (a dynamic relaxation before the push).
#include <algorithm>

namespace groove {

struct PlateDrive {
  double V = 0;       ///< final plate velocity
  double t_ramp = 0;  ///< 0: the paper's abrupt start
  double t_hold = 0;  ///< the plate rests until t_hold, then starts

  double velocity(double time) const {
    const double t = time - t_hold;
    if (t <= 0) return t_ramp > 0 || t < 0 ? 0.0 : V;
    if (t >= t_ramp) return V;
    const double x = t / t_ramp;
    return V * x * x * (3.0 - 2.0 * x);
  }
  double acceleration(double time) const {
    const double t = time - t_hold;
    if (t <= 0 || t >= t_ramp) return 0.0;
    const double x = t / t_ramp;
    return V * 6.0 * x * (1.0 - x) / t_ramp;
  }
  /// U(t): the plate displacement, the integral of velocity().
  double displacement(double time) const {
    const double t = time - t_hold;
    if (t <= 0) return 0.0;
    if (t >= t_ramp) return V * (t - 0.5 * t_ramp);
    const double x = t / t_ramp;
    return V * t_ramp * x * x * x * (1.0 - 0.5 * x);
  }
};

}  // namespace groove
