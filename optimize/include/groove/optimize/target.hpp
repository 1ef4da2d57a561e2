#pragma once
// Inverting the reduced model: which kappa gives a target mu_M? With
// S_c = (mu_M - mu_K) / (mu_S - mu_K), eq. (sc_ver1) is linear in (1 - kappa):
//   (1 - kappa) [pi^2 eta_t / S_c^2 + 2 pi L sqrt(rho E1) / S_c]
//       = (mu_S - mu_K) P_ext L^2 / (v_c alpha H),
// so the inverse is exact. mu_M falls monotonically with kappa, and kappa of a
// design is at most phi, so the reachable mu_M is [mu_M(phi_max), mu_M(0)].
#include "groove/reduced/reduced_model.hpp"

namespace groove {

struct ReachableRange {
  double mu_min, mu_max;  ///< mu_M at kappa = kappa_max and at kappa = 0
};

/// mu_M reachable with kappa in [0, kappa_max] for this material, friction,
/// loading and block size (design.L, design.H; phi and depth are ignored).
ReachableRange reachableRange(const ReducedModel& flat, double kappa_max);

/// The kappa at which the reduced model gives mu_M = target. Throws
/// ParameterError("target-mu", ...) with the reachable range when no kappa in
/// [0, kappa_max] does.
double kappaForTarget(const ReducedModel& flat, double target, double kappa_max);

}  // namespace groove
