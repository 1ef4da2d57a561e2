#pragma once
// Validated physical parameters (DESIGN.md section 1). Defaults are the paper's
// values in units E = rho = H = 1, so v_s = sqrt(E/rho) = 1.
namespace groove {

/// Kelvin-Voigt solid: sigma = sigma_E(E, nu) + eta1 deps/dt + eta2 tr(deps/dt) I.
struct Material {
  double E = 1.0;
  double nu = 0.34;
  double rho = 1.0;
  double eta1 = 2.83;
  double eta2 = 2.83;

  /// E1 = E / ((1 + nu)(1 - nu)), the plane-stress modulus of the reduced model.
  double E1() const { return E / ((1.0 + nu) * (1.0 - nu)); }
  /// eta_t = eta1 (eta1 + 2 eta2) / (eta1 + eta2), its viscous counterpart.
  double etaT() const { return eta1 * (eta1 + 2.0 * eta2) / (eta1 + eta2); }
  /// Lame constants of sigma_E = 2 mu_L eps + lambda_L tr(eps) I.
  double lameMu() const { return E / (2.0 * (1.0 + nu)); }
  double lameLambda() const { return nu * E / ((1.0 + nu) * (1.0 - 2.0 * nu)); }
  double waveSpeed() const;  ///< sqrt(E / rho)

  /// E, rho, eta1 > 0; -1 < nu < 0.5; eta2 > -eta1/3 (positive bulk viscosity).
  void validate() const;
};

/// Regularised velocity-weakening friction (paper eq. mu_v).
struct Friction {
  double mu_s = 0.38;
  double mu_k = 0.1;
  double vc = 4.81e-4;
  double ve = 2.5e-2 * 2.83e-5;

  /// 0 < mu_k < mu_s; 0 < ve < vc.
  void validate() const;
};

/// Normal load and drive.
struct Loading {
  double pext = 0.003;  ///< P_ext on the top face
  double V = 2.83e-5;   ///< plate velocity

  /// P_ext > 0, V > 0.
  void validate() const;
};

}  // namespace groove
