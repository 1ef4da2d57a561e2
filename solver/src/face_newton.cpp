#include "face_newton.hpp"

#include <algorithm>
#include <cmath>

#include "gmres.hpp"
#include "wall_clock.hpp"

namespace groove::detail {

void FaceNewton::normalForces(const FaceSystem& sys, double d, const Eigen::VectorXd& x) {
  sys.applyGz(x, fz_);
  fz_ = *fz0_ + fz_ / d;
  for (int i = 0; i < dofs_.nodes(); ++i)
    if (dofs_.open(i)) fz_[i] = 0;
}

// The residual res = S x - d F(x) - g and its squared norm (the merit), with the
// friction's linearization at x for the next refresh of the Newton matrix.
double FaceNewton::residual(const FaceSystem& sys, double d, const Eigen::VectorXd& x,
                            Eigen::VectorXd& res, FrictionLinearization& lin) {
  const int nn = dofs_.nodes();
  const auto& tslot = dofs_.tslot;
  normalForces(sys, d, x);
  sys.applyS(x, res);
  res -= *g_;
  lin.J.resize(nn);
  lin.w.setZero(x.size());
  for (int i = 0; i < nn; ++i) {
    Eigen::Vector2d w, Fi;
    for (int k = 0; k < 2; ++k) w[k] = tslot[2 * i + k] >= 0 ? x[tslot[2 * i + k]] : 0.0;  // symmetry x: 0
    const double fz = std::max(fz_[i], 0.0);
    law_.traction(fz, w, law_.nodeState(theta_, i), Fi, lin.J[i]);
    for (int k = 0; k < 2; ++k) {
      const int a = tslot[2 * i + k];
      if (a < 0) continue;
      res[a] -= d * Fi[k];
      if (fz > 0) lin.w[a] = Fi[k] / fz;
    }
  }
  return res.squaredNorm();
}

// Whether the chord iteration should refresh its factorization: when the
// iterations it still needs at the last contraction (residual ratio^2 `ratio2`,
// the correction `togo` times the tolerance) would cost more than a refresh,
// counted in iterations (FaceSystem::refreshCost), or when it contracts by less
// than 0.9.
bool FaceNewton::slowChord(double ratio2, double togo, double refresh_cost) const {
  if (opt_.refresh_ratio > 0) return ratio2 > opt_.refresh_ratio * opt_.refresh_ratio;
  const double rho = std::sqrt(ratio2);
  if (!(rho < 0.9)) return true;
  if (togo <= 1.0) return false;
  return std::log(togo) / -std::log(rho) > std::max(2.0, refresh_cost);
}

// The Newton step J dx = -res with the exact Jacobian at the iterate, J = S - w G_z
// - d blockdiag(dF_i/dv_i) from its linearization, by GMRES preconditioned with the
// last factorization; false when GMRES does not converge (a new one is due).
bool FaceNewton::krylovStep(const FaceSystem& sys, double d, const FrictionLinearization& lin,
                            const Eigen::VectorXd& res, Eigen::VectorXd& dx) {
  const auto& gz_row = dofs_.gz_row;
  Eigen::VectorXd Gv;
  auto jacobian = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd Jv;
    sys.applyS(v, Jv);
    sys.applyGz(v, Gv);
    for (Eigen::Index a = 0; a < v.size(); ++a)
      if (gz_row[a] >= 0) Jv[a] -= lin.w[a] * Gv[gz_row[a]];
    dofs_.forEachFrictionBlock(
        [&](int i, int k, int l, int a, int b) { Jv[a] -= d * lin.J[i](k, l) * v[b]; });
    return Jv;
  };
  auto precondition = [&](const Eigen::VectorXd& v) { return sys.solve(v); };
  const int iterations = std::clamp(int(res.size()) / 30, 20, 400);
  const GmresResult r = gmres(jacobian, precondition, -res, dx, opt_.krylov_rtol, iterations);
  stats_.krylov_iterations += r.iterations;
  return r.converged && dx.allFinite();
}

bool FaceNewton::solve(FaceSystem& sys, double d, const Eigen::VectorXd& g, const Eigen::VectorXd& fz0,
                       Eigen::VectorXd& x) {
  g_ = &g;
  fz0_ = &fz0;
  worst_ = -1;
  const int nx = dofs_.unknowns();
  Eigen::VectorXd res, res_trial, x_trial;
  FrictionLinearization lin, lin_trial;
  ++stats_.stages;
  const double tn = now();
  double merit = residual(sys, d, x, res, lin);
  bool converged = false, fresh = false;
  for (int it = 0; it < 60 && !converged; ++it) {
    ++stats_.newton_iterations;
    if (!sys.linearized()) {
      const double t0 = now();
      sys.linearize(dofs_, lin, d);
      stats_.t_lu += now() - t0;
      fresh = true;
      ++stats_.lu;
    }
    Eigen::VectorXd dx;
    if (!opt_.krylov) {
      dx = -sys.solve(res);
    } else if (!krylovStep(sys, d, lin, res, dx)) {
      if (fresh) return false;  // even a fresh preconditioner does not do
      sys.dropLinearization();
      continue;
    }
    if (!dx.allFinite()) return false;
    double step = 1.0, merit_trial = 0;
    bool descent = false;
    for (int ls = 0; ls < 30; ++ls) {
      x_trial = x + step * dx;
      merit_trial = residual(sys, d, x_trial, res_trial, lin_trial);
      if (merit_trial <= (1.0 - 1e-4 * step) * merit || merit_trial == 0.0) { descent = true; break; }
      step *= 0.5;
    }
    if (!descent) {
      if (fresh) return false;  // even a fresh Jacobian finds no descent
      sys.dropLinearization();  // retry with a fresh one
      continue;
    }
    const double scale = opt_.V + x.cwiseAbs().maxCoeff(), dxmax = dx.cwiseAbs().maxCoeff();
    converged = (step == 1.0 && dxmax <= opt_.tol * scale) || merit_trial == 0.0;
    if (!converged && !opt_.krylov && slowChord(merit_trial / merit, dxmax / (opt_.tol * scale), sys.refreshCost(nx)))
      sys.dropLinearization();
    x.swap(x_trial);
    res.swap(res_trial);
    std::swap(lin, lin_trial);
    merit = merit_trial;
    fresh = false;
  }
  stats_.t_newton += now() - tn;
  if (!converged) {
    if (res.size() > 0) {
      Eigen::Index a = 0;
      res.cwiseAbs().maxCoeff(&a);  // where the friction balance is worst
      worst_ = int(a);
    }
    return false;
  }
  normalForces(sys, d, x);
  fz_ = fz_.cwiseMax(0.0);
  if (opt_.krylov) lin_ = std::move(lin);
  return true;
}

Eigen::VectorXd FaceNewton::applyInverse(const FaceSystem& sys, double d, const Eigen::VectorXd& r) {
  if (opt_.krylov) {
    Eigen::VectorXd x;
    if (krylovStep(sys, d, lin_, -r, x)) return x;
  }
  return sys.solve(r);
}

}  // namespace groove::detail
