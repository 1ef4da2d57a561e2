#pragma once
// The reduced model of the paper (Sect. 3.2 and appendix D) in closed form.
// The precursor lives in a layer 0 <= z <= alpha H whose cross-section the
// grooves reduce by kappa; the friction force per unit length is mu P_ext/(alpha H).
// Formulas are templates on the scalar so that Ceres can differentiate them
// with respect to alpha (calibration).
#include <cmath>
#include <complex>

#include "groove/core/design.hpp"
#include "groove/core/physics.hpp"

namespace groove {

/// kappa(phi, d) = phi d / (alpha H) for d <= alpha H, else phi (eq. def_kappa).
template <typename T>
T kappa(double phi, double depth, double H, const T& alpha) {
  if (T(depth) <= alpha * H) return T(phi * depth) / (alpha * H);
  return T(phi);
}

/// S_c* (the solution of eq. sc_ver1): the exact critical precursor extent.
template <typename T>
T scStar(const Material& m, const Friction& f, const Loading& ld, double L, double H,
         const T& kap, const T& alpha) {
  using std::sqrt;
  const double rhoE1 = m.rho * m.E1();
  const T drive = (f.mu_s - f.mu_k) / (T(1.0) - kap) * (ld.pext * m.etaT()) / (f.vc * alpha * H);
  return M_PI * m.etaT() / (L * (-sqrt(rhoE1) + sqrt(T(rhoE1) + drive)));
}

/// Small-S_c approximation (eq. sc_ver3); also where Re(lambda_1) changes sign.
template <typename T>
T scApprox(const Material& m, const Friction& f, const Loading& ld, double L, double H,
           const T& kap, const T& alpha) {
  using std::sqrt;
  return M_PI * sqrt((T(1.0) - kap) * alpha / (f.mu_s - f.mu_k) * (m.etaT() * f.vc) / (ld.pext * H)) *
         H / L;
}

/// Everything `groove theory` reports, for one design and loading.
class ReducedModel {
 public:
  enum class Stability { Stable, OscillatoryUnstable, Unstable };

  ReducedModel(Material m, Friction f, Loading ld, GrooveDesign g, double alpha);

  double alpha() const { return alpha_; }
  double kappa() const { return kappa_; }
  double ScStar() const;      ///< exact S_c* (may exceed 1)
  double ScApprox() const;    ///< eq. sc_ver3
  double Sc() const;          ///< min(S_c*, 1) (eq. sc_real)
  double muM() const;         ///< mu_K + (mu_S - mu_K) S_c (eq. muM_Sc)
  double muMApprox() const;   ///< eq. muM_Pext_kappa

  /// Growth rate lambda_m of mode m at slip extent S~ (eq. lambda_m): the root
  /// with the larger real part.
  std::complex<double> lambda(int m, double S) const;
  Stability classify(double S) const;  ///< of mode 1

  /// Friction force per unit length and per (1 - kappa): P_ext / ((1-kappa) alpha H).
  double frictionScale() const;
  double q0(double y) const;             ///< eq. qzero (U = 0, after a bulk slip)
  double q1(double y, double S) const;   ///< eq. qone
  double qa(double y, double U) const;   ///< eq. q_a
  double StildeOfU(double U) const;      ///< eq. Stilde, capped at 1
  double UOfStilde(double S) const;      ///< its inverse
  double FTFNQuasiStatic(double U) const;  ///< mu_K + (mu_S - mu_K) S~(U)

  const Material& material() const { return m_; }
  const Friction& friction() const { return f_; }
  const Loading& loading() const { return ld_; }
  const GrooveDesign& design() const { return g_; }

 private:
  Material m_;
  Friction f_;
  Loading ld_;
  GrooveDesign g_;
  double alpha_, kappa_;
};

const char* toString(ReducedModel::Stability s);

}  // namespace groove
