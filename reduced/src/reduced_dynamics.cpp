#include "groove/reduced/reduced_dynamics.hpp"

#include <chrono>
#include <cmath>

#include "groove/core/parameter.hpp"
#include "groove/core/time_control.hpp"

namespace groove {

void ReducedDynamicsOptions::validate() const {
  require("elements", elements >= 4 && elements <= 10'000'000,
          "must be an integer in 4 <= elements <= 1e7 (got " + std::to_string(elements) + ")");
  require("tol", tol, openInterval(0.0, 1.0));
  require("t-ramp", t_ramp == -1 || t_ramp >= 0, "must be >= 0 (or -1 for eta_t / E1)");
  require("dt", dt, nonNegative());
  require("dt-max", dt_max, nonNegative());
  require("dt-min", dt_min, positive());
  require("u-max", u_max, nonNegative());
  require("cycles", cycles >= 0, "must be an integer >= 0 (got " + std::to_string(cycles) + ")");
  require("max-steps", max_steps >= 1, "must be >= 1");
  require("cycles", cycles > 0 || u_max > 0 || stop_when_periodic,
          "a run needs a bound: cycles > 0, u-max > 0 or a stop when periodic");
}

namespace {
StickSlipOptions withDefaults(StickSlipOptions a, double V) {
  if (a.v_rapid <= 0) a.v_rapid = 5.0 * V;
  return a;
}

// Solves a symmetric tridiagonal system (diagonal D, constant off-diagonal o) in
// place by the Thomas algorithm; returns false on a (near) zero pivot.
bool solveTridiagonal(Eigen::VectorXd D, double o, Eigen::VectorXd& rhs) {
  const int n = static_cast<int>(D.size());
  for (int i = 1; i < n; ++i) {
    if (std::abs(D[i - 1]) < 1e-300) return false;
    const double f = o / D[i - 1];
    D[i] -= f * o;
    rhs[i] -= f * rhs[i - 1];
  }
  if (std::abs(D[n - 1]) < 1e-300) return false;
  rhs[n - 1] /= D[n - 1];
  for (int i = n - 2; i >= 0; --i) rhs[i] = (rhs[i] - o * rhs[i + 1]) / D[i];
  return rhs.allFinite();
}
}  // namespace

ReducedDynamics::ReducedDynamics(const ReducedModel& model, ReducedDynamicsOptions opt)
    : model_(model),
      opt_(opt),
      law_(model.friction()),
      analysis_(withDefaults(opt.analysis, model.loading().V)) {
  opt_.validate();
  opt_.analysis = analysis_.options();
  const auto& m = model_.material();
  const double L = model_.design().L;
  n_ = opt_.elements + 1;
  he_ = L / opt_.elements;
  ke_ = m.E1() / he_;
  ce_ = m.etaT() / he_;
  f0_ = model_.frictionScale();
  if (opt_.dt_max <= 0) opt_.dt_max = L * 1e-4 / model_.loading().V;
  if (opt_.t_ramp < 0) opt_.t_ramp = m.etaT() / m.E1();
  drive_ = PlateDrive{model_.loading().V, opt_.t_ramp};
  y_ = Eigen::VectorXd::LinSpaced(n_, 0.0, L);
  w_ = Eigen::VectorXd::Constant(n_, he_);
  w_[0] = w_[n_ - 1] = 0.5 * he_;
  m_ = m.rho * w_;

  q_ = Eigen::VectorXd::Zero(n_);
  v_ = Eigen::VectorXd::Zero(n_);
  if (opt_.start == ReducedDynamicsOptions::Start::PostSlip) {
    // q_0 holds mu_K everywhere; in the regularised law that is the creep speed
    // v = ve mu_K / mu_e of the static branch.
    for (int i = 0; i < n_; ++i) q_[i] = model_.q0(y_[i]);
    v_.setConstant(model_.friction().ve * model_.friction().mu_k / law_.muE());
  }
  q_[0] = drive_.displacement(0.0);
  v_[0] = drive_.velocity(0.0);
  a_ = force(q_, v_).cwiseQuotient(m_);
  a_[0] = drive_.acceleration(0.0);
}

Eigen::VectorXd ReducedDynamics::force(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  Eigen::VectorXd R(n_);
  for (int i = 0; i < n_; ++i) {
    const double s = v[i] >= 0 ? 1.0 : -1.0;
    R[i] = -f0_ * w_[i] * law_.mu(std::abs(v[i])) * s;
  }
  for (int e = 0; e + 1 < n_; ++e) {  // element e joins nodes e and e + 1
    const double fe = ke_ * (q[e + 1] - q[e]) + ce_ * (v[e + 1] - v[e]);  // A sigma_yy
    R[e] += fe;
    R[e + 1] -= fe;
  }
  return R;
}

double ReducedDynamics::plateReaction(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  // Node 0 moves with the plate, which supplies everything that acts on it.
  return m_[0] * drive_.acceleration(t_) - force(q, v)[0];
}

Sample ReducedDynamics::observe() const {
  Sample s;
  s.t = t_;
  s.U = q_[0];  // the plate node: U = V t
  s.FT_FN = plateReaction(q_, v_) / (f0_ * model_.design().L);
  double slip = 0, vmax = 0;
  for (int i = 0; i < n_; ++i) {
    const double vi = std::abs(v_[i]);
    if (law_.slipping(vi)) slip += w_[i];
    vmax = std::max(vmax, vi);
  }
  s.S_tilde = std::min(1.0, slip / w_.sum());  // exactly 1 when every node slips
  s.v_max = vmax;
  return s;
}

bool ReducedDynamics::solveStage(double d, const Eigen::VectorXd& qbase,
                                 const Eigen::VectorXd& vbase, double t_stage, Stage& out,
                                 int& iterations) const {
  // Solve m (v - vbase) = d R(qbase + d v, v) for the free nodes 1..N.
  const double V = model_.loading().V;
  const int nf = n_ - 1;
  Eigen::VectorXd v = out.v;  // warm start
  v[0] = drive_.velocity(t_stage);
  auto residual = [&](const Eigen::VectorXd& vv, Eigen::VectorXd& q, Eigen::VectorXd& G) {
    q = qbase + d * vv;
    q[0] = drive_.displacement(t_stage);
    const Eigen::VectorXd R = force(q, vv);
    G = (m_.cwiseProduct(vv - vbase) - d * R).tail(nf);
    return G.squaredNorm();
  };
  Eigen::VectorXd q, G, Gt, qt;
  double phi = residual(v, q, G);
  const double off = -d * (ce_ + d * ke_);
  for (int it = 0; it < 60; ++it) {
    ++iterations;
    Eigen::VectorXd D(nf);
    for (int j = 0; j < nf; ++j) {
      const int i = j + 1;
      const double deg = (i == n_ - 1) ? 1.0 : 2.0;
      const double vi = std::abs(v[i]);
      D[j] = m_[i] + d * (ce_ + d * ke_) * deg + d * f0_ * w_[i] * law_.dmu(vi);
    }
    Eigen::VectorXd dv = -G;
    if (!solveTridiagonal(D, off, dv)) return false;
    // Backtracking line search on |G|^2: the friction force is not monotonic in v.
    double step = 1.0;
    Eigen::VectorXd vt = v;
    double phit = 0;
    for (int ls = 0; ls < 30; ++ls) {
      vt.tail(nf) = v.tail(nf) + step * dv;
      phit = residual(vt, qt, Gt);
      if (phit <= (1.0 - 1e-4 * step) * phi || phit == 0.0) break;
      step *= 0.5;
    }
    v.swap(vt);
    q.swap(qt);
    G.swap(Gt);
    phi = phit;
    if (!std::isfinite(phi)) return false;
    const double scale = V + v.cwiseAbs().maxCoeff();
    if (step * dv.cwiseAbs().maxCoeff() <= 1e-12 * scale) {
      out.v = v;
      out.q = q;
      out.a = (v - vbase) / d;
      out.a[0] = drive_.acceleration(t_stage);
      return true;
    }
  }
  return false;
}

double ReducedDynamics::errorNorm(double h, double d, const Stage& s0, const Stage& sg,
                                  const Stage& s1) const {
  const int nf = n_ - 1;
  Eigen::VectorXd rq(nf), rv(nf);
  for (int j = 0; j < nf; ++j) {
    const int i = j + 1;
    rq[j] = trbdf2::errorFromSlopes(h, s0.v[i], sg.v[i], s1.v[i]);
    rv[j] = trbdf2::errorFromSlopes(h, s0.a[i], sg.a[i], s1.a[i]);
  }
  // Filter through (I - d J)^-1 so that stiff, well-damped components do not
  // masquerade as error (Hosea and Shampine): M ev + d(C + dK + F') ev = M rv - d K rq.
  Eigen::VectorXd D(nf), rhs(nf);
  for (int j = 0; j < nf; ++j) {
    const int i = j + 1;
    const double deg = (i == n_ - 1) ? 1.0 : 2.0;
    D[j] = m_[i] + d * (ce_ + d * ke_) * deg + d * f0_ * w_[i] * law_.dmu(std::abs(s1.v[i]));
    double Kr = deg * rq[j];
    if (j > 0) Kr -= rq[j - 1];
    if (j + 1 < nf) Kr -= rq[j + 1];
    rhs[j] = m_[i] * rv[j] - d * ke_ * Kr;
  }
  if (!solveTridiagonal(D, -d * (ce_ + d * ke_), rhs)) return INFINITY;
  const Eigen::VectorXd ev = rhs, eq = rq + d * ev;
  const auto& ld = model_.loading();
  const auto& mat = model_.material();
  const double atol_v = opt_.tol * ld.V;
  const double atol_q = opt_.tol * ld.V * mat.etaT() / mat.E1();
  double err = 0;
  for (int j = 0; j < nf; ++j) {
    const int i = j + 1;
    err = std::max(err, std::abs(eq[j]) / (atol_q + opt_.tol * std::abs(s1.q[i])));
    err = std::max(err, std::abs(ev[j]) / (atol_v + opt_.tol * std::abs(s1.v[i])));
  }
  return err;
}

ReducedDynamicsResult ReducedDynamics::run(
    const std::function<void(const Sample&, double dt)>& record,
    const std::function<void(const Sample&, const StickSlipAnalysis&)>& progress) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  ReducedDynamicsResult res;
  const bool adaptive = opt_.dt <= 0;
  StepController ctl;
  double h = adaptive ? std::min(opt_.dt_max, 1.0) : opt_.dt;
  Sample s = observe();
  analysis_.add(s);
  if (record) record(s, 0.0);
  int newton_it = 0;

  while (res.steps < opt_.max_steps) {
    const double d = trbdf2::d_over_h * h;
    Stage s0{q_, v_, a_}, sg{q_, v_, a_}, s1{q_, v_, a_};
    const double tg = t_ + trbdf2::gamma * h, t1 = t_ + h;
    bool ok = solveStage(d, q_ + d * v_, v_ + d * a_, tg, sg, newton_it);
    if (ok) {
      s1.v = sg.v;  // warm start the second stage from the first
      ok = solveStage(d, trbdf2::a * sg.q + trbdf2::b * q_, trbdf2::a * sg.v + trbdf2::b * v_, t1,
                      s1, newton_it);
    }
    double err = ok ? (adaptive ? errorNorm(h, d, s0, sg, s1) : 0.0) : INFINITY;
    if (!ok || err > 1.0) {
      ++res.rejected;
      if (!adaptive && ok) err = 0;  // cannot happen: fixed steps are not error-tested
      h = adaptive ? ctl.reject(h, err) : h * 0.5;
      if (h < opt_.dt_min) {
        res.stop_reason = "step size fell below dt-min = " + std::to_string(opt_.dt_min) +
                          " at t = " + std::to_string(t_) +
                          (ok ? " (error control)" : " (Newton did not converge)");
        break;
      }
      continue;
    }
    // Accept.
    const double h_used = h;
    t_ = t1;
    q_ = s1.q;
    v_ = s1.v;
    a_ = s1.a;
    ++res.steps;
    if (adaptive)
      h = std::min(ctl.accept(h, err), opt_.dt_max);
    else
      h = opt_.dt;
    s = observe();
    analysis_.add(s);
    if (record) record(s, h_used);
    if (progress) progress(s, analysis_);

    res.stop_reason = stopReason({opt_.cycles, opt_.stop_when_periodic, opt_.u_max}, analysis_, s);
    if (!res.stop_reason.empty()) {
      res.finished = true;
      break;
    }
  }
  if (res.stop_reason.empty()) res.stop_reason = "reached max-steps";
  res.newton_iterations = newton_it;
  res.wall_s = std::chrono::duration<double>(clock::now() - t0).count();
  return res;
}

}  // namespace groove
