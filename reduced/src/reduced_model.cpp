#include "groove/reduced/reduced_model.hpp"

#include <algorithm>

#include "groove/core/parameter.hpp"

namespace groove {

ReducedModel::ReducedModel(Material m, Friction f, Loading ld, GrooveDesign g, double alpha)
    : m_(m), f_(f), ld_(ld), g_(g), alpha_(alpha) {
  m_.validate();
  f_.validate();
  ld_.validate();
  g_.validate();
  require("alpha", alpha, Range{0.0, 1.0, true, false});
  kappa_ = groove::kappa(g_.phi, g_.depth, g_.H, alpha_);
}

double ReducedModel::ScStar() const {
  return scStar(m_, f_, ld_, g_.L, g_.H, kappa_, alpha_);
}
double ReducedModel::ScApprox() const {
  return scApprox(m_, f_, ld_, g_.L, g_.H, kappa_, alpha_);
}
double ReducedModel::Sc() const { return std::min(ScStar(), 1.0); }
double ReducedModel::muM() const { return f_.mu_k + (f_.mu_s - f_.mu_k) * Sc(); }
double ReducedModel::muMApprox() const {
  return f_.mu_k + M_PI *
                       std::sqrt((f_.mu_s - f_.mu_k) * (1.0 - kappa_) * alpha_ * m_.etaT() *
                                 f_.vc / (ld_.pext * g_.H)) *
                       g_.H / g_.L;
}

std::complex<double> ReducedModel::lambda(int m, double S) const {
  const double k = m * M_PI, L = g_.L, one_k = 1.0 - kappa_;
  const double drive = (f_.mu_s - f_.mu_k) * ld_.pext * L * L / (f_.vc * alpha_ * g_.H);
  const double a = one_k * m_.rho * L * L;
  const double b = one_k * m_.etaT() * k * k / (S * S) - drive;
  const double c = one_k * m_.E1() * k * k / (S * S);
  const std::complex<double> disc = std::sqrt(std::complex<double>(b * b - 4.0 * a * c));
  return (-b + disc) / (2.0 * a);
}

ReducedModel::Stability ReducedModel::classify(double S) const {
  const auto l = lambda(1, S);
  if (l.real() <= 0.0) return Stability::Stable;
  return l.imag() != 0.0 ? Stability::OscillatoryUnstable : Stability::Unstable;
}

double ReducedModel::frictionScale() const {
  return ld_.pext / ((1.0 - kappa_) * alpha_ * g_.H);
}

double ReducedModel::q0(double y) const {
  return f_.mu_k * frictionScale() / (2.0 * m_.E1()) * (y * y - 2.0 * g_.L * y);
}

double ReducedModel::q1(double y, double S) const {
  const double SL = S * g_.L;
  return q0(y) + (f_.mu_s - f_.mu_k) * frictionScale() / (2.0 * m_.E1()) *
                     (y * y - 2.0 * SL * y + SL * SL);
}

double ReducedModel::qa(double y, double U) const {
  const double S = StildeOfU(U);
  return y <= S * g_.L ? q1(y, S) : q0(y);
}

double ReducedModel::StildeOfU(double U) const {
  if (U <= 0) return 0.0;
  const double L = g_.L;
  return std::min(1.0, std::sqrt(2.0 * m_.E1() * U / ((f_.mu_s - f_.mu_k) * frictionScale() * L * L)));
}

double ReducedModel::UOfStilde(double S) const {
  const double L = g_.L;
  return S * S * (f_.mu_s - f_.mu_k) * frictionScale() * L * L / (2.0 * m_.E1());
}

double ReducedModel::FTFNQuasiStatic(double U) const {
  return f_.mu_k + (f_.mu_s - f_.mu_k) * StildeOfU(U);
}

const char* toString(ReducedModel::Stability s) {
  switch (s) {
    case ReducedModel::Stability::Stable: return "stable";
    case ReducedModel::Stability::OscillatoryUnstable: return "oscillatory-unstable";
    default: return "unstable";
  }
}

}  // namespace groove
