#include "groove/solver/implicit_integrator.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "face_dofs.hpp"
#include "face_newton.hpp"
#include "factor_cache.hpp"
#include "groove/core/parameter.hpp"
#include "sparse_util.hpp"
#include "wall_clock.hpp"

namespace groove {

using detail::now;

namespace {
// auto: the hierarchical face method from this many face unknowns (z-graded H/32 has
// 4,257): there a dense refresh costs 5 times a hierarchical one and the face blocks
// 2.7 times the memory, at H/48 14 and 4 times (face_method_benchmark); at H/24
// (2,425) the runs' face Newton was 3.2 times faster but the compression added to the
// factorizations that dominate (first 1,000 steps, cache cut to 11 and 13: 1,738 s
// dense, 1,764 s hodlr).
constexpr int kHodlrFromUnknowns = 4000;
}  // namespace

void ImplicitOptions::validate() const {
  require("tol", tol, openInterval(0.0, 1.0));
  require("dt-initial", dt_initial, positive());
  require("dt-min", dt_min, positive());
  require("dt-max", dt_max, nonNegative());
  require("fixed-dt", fixed_dt, nonNegative());
  require("cache", cache >= 1, "must be >= 1");
  require("rungs", rungs >= 1 && rungs <= 16, "must be in [1, 16]");
  require("reach", reach >= 0 && reach <= 8, "must be in [0, 8]");
  require("reach-budget", reach_budget >= 1 && reach_budget <= 100000, "must be in [1, 100000]");
  require("refresh-ratio", refresh_ratio, halfOpen(0.0, 1.0));
  require("newton-tol", newton_tol, halfOpen(0.0, 1.0));
  require("memory-limit", memory_limit_mb, nonNegative());
  require("face-solver",
          face_solver == "auto" || face_solver == "dense" || face_solver == "krylov" || face_solver == "hodlr",
          "must be auto, dense, krylov or hodlr");
  require("face-tol", face_tol, openInterval(0.0, 1e-2));
}


ImplicitIntegrator::ImplicitIntegrator(const BlockModel& block, const RelaxationResult& relaxed,
                                       ImplicitOptions opt)
    : block_(block), opt_(opt) {
  opt_.validate();
  const auto& mat = block.bulk().material();
  drive_ = PlateDrive{block.loading().V, opt_.t_ramp < 0 ? mat.etaT() / mat.E1() : opt_.t_ramp, opt_.t_hold};
  if (opt_.newton_tol <= 0) opt_.newton_tol = 1e-3 * opt_.tol;
  if (opt_.dt_max <= 0) opt_.dt_max = block.design().L * 1e-4 / block.loading().V;
  K_ = block.bulk().stiffness();
  C_ = block.bulk().viscosity();
  K_.makeCompressed();
  C_.makeCompressed();
  same_pattern_ = detail::samePattern(K_, C_);
  M_ = block.mass();
  gap_.assign(block.contact().nodes.size(), Gap::Closed);
  for (std::size_t i = 0; i < gap_.size(); ++i)
    if (relaxed.state[i] == ContactState::Open) gap_[i] = Gap::Open;
  dofs_ = std::make_unique<detail::FaceDofs>(block);
  dofs_->classify(gap_);
  if (opt_.face_solver == "auto")  // (see ImplicitOptions::face_solver)
    opt_.face_solver = dofs_->unknowns() >= kHodlrFromUnknowns ? "hodlr" : "dense";
  cache_ = std::make_unique<detail::FactorCache>(K_, C_, M_, *dofs_, opt_, stats_);
  h_ = h_ref_ = opt_.fixed_dt > 0 ? opt_.fixed_dt : opt_.dt_initial;
  planMemory();
  theta_ = block.law().initialStates(int(block.contact().nodes.size()));
  newton_ = std::make_unique<detail::FaceNewton>(
      *dofs_, block.law(), theta_,
      detail::FaceNewtonOptions{opt_.newton_tol, opt_.refresh_ratio, block.loading().V, opt_.face_solver == "krylov"},
      stats_);
  const int ndof = block.numDofs();
  q_ = relaxed.u;
  plate_u0_ = Eigen::VectorXd::Zero(ndof);  // where each plate node relaxed (0 when held)
  for (int n : block.plateNodes()) plate_u0_[3 * n + 1] = relaxed.u[3 * n + 1];
  v_ = Eigen::VectorXd::Zero(ndof);
  a_ = relaxed.a.size() == ndof ? relaxed.a : v_;
  Kq_ = detail::symmetricProduct(K_, q_);
  Kv_ = v_;
  Cv_ = v_;
  fz_ = relaxed.f_z;
  ft_ = relaxed.f_t;
  FT_ = relaxed.plate_force / block.reportFactor();
  e_.elastic = block.elasticEnergy(q_);
  e_.initial = e_.elastic;
}

ImplicitIntegrator::~ImplicitIntegrator() = default;

void ImplicitIntegrator::products(const Eigen::VectorXd& x, Eigen::VectorXd& Kx,
                                  Eigen::VectorXd& Cx) const {
  if (same_pattern_) return detail::symmetricProducts(K_, C_, x, Kx, Cx);
  Kx = detail::symmetricProduct(K_, x);
  Cx = detail::symmetricProduct(C_, x);
}

int ImplicitIntegrator::rungOf(double d) const {
  return static_cast<int>(std::lround(opt_.rungs * std::log2(d / (trbdf2::d_over_h * h_ref_))));
}

detail::CachedFactor& ImplicitIntegrator::factor(double d) { return cache_->at(rungOf(d), d); }

double ImplicitIntegrator::quantize(double h) const {
  // Step sizes on the ladder h_ref 2^(k/rungs), so that factorizations can be reused.
  const double r = opt_.rungs;
  const double k = std::floor(r * std::log2(h / h_ref_) + 1e-9);
  return h_ref_ * std::exp2(k / r);
}

bool ImplicitIntegrator::solveStage(detail::CachedFactor& F, double d, const Eigen::VectorXd& qbase,
                                    const Eigen::VectorXd& vbase, const Eigen::VectorXd& Kqbase,
                                    double ts, Stage& out) {
  const auto& mask = block_.constraintMask();
  const auto& known = dofs_->known;
  const auto& bulk = dofs_->bulk;
  const auto& face = dofs_->face;
  const auto& xface = dofs_->xface;
  const int nb = int(bulk.size()), nt = int(face.size()), nx = dofs_->unknowns();
  const int nn = dofs_->nodes();
  // Known velocities land the known dofs where they must be: q = q_base + d v
  // (closed contact: u_z = 0). Every stage velocity is vk + w, w = 0 on them.
  Eigen::VectorXd vk = Eigen::VectorXd::Zero(q_.size());
  const double U = drive_.displacement(ts);
  for (int k : known) vk[k] = ((mask[k] == DofConstraint::Plate ? plate_u0_[k] + U : 0.0) - qbase[k]) / d;
  // The unknown w = v - vk (zero on the known dofs) is found as a correction to the
  // guess w_g (out.v on the free dofs): the right-hand side is the stage residual at
  // v_g = vk + w_g, r = M (v_base - v_g) + d (f_p - C v_g - K (q_base + d v_g)),
  // which is small, so solves in single precision keep the accuracy of double ones.
  Eigen::VectorXd wg = out.v;
  for (int k : known) wg[k] = 0;
  const Eigen::VectorXd vg = vk + wg;
  // K v_g and C v_g from the guess's products: v_g differs from out.v on known dofs only.
  Eigen::VectorXd Kvg = out.Kv, Cvg = out.Cv;
  for (int k : known) {
    const double dk = vg[k] - out.v[k];
    if (dk == 0.0) continue;
    for (fem::SparseMatrix::InnerIterator it(K_, k); it; ++it) Kvg[it.row()] += it.value() * dk;
    for (fem::SparseMatrix::InnerIterator it(C_, k); it; ++it) Cvg[it.row()] += it.value() * dk;
  }
  const Eigen::VectorXd bfull =
      M_.cwiseProduct(vbase - vg) + d * (block_.pressureForce() - Cvg - Kqbase - d * Kvg);
  Eigen::VectorXd r(nb + nt), y;
  for (int i = 0; i < nb; ++i) r[i] = bfull[bulk[i]];
  for (int j = 0; j < nt; ++j) r[nb + j] = bfull[face[j]];
  double ts0 = now();
  const Eigen::VectorXd gt = F.schur.condense(r, y);  // y: the forward solve, for expand()
  stats_.t_solve += now() - ts0;
  ++stats_.solves;
  // The face equations for w itself: g = g_t + S w_g (condensing A w_g gives S w_g),
  // and the closed nodes' normal forces, affine in x: f_z = fz0 + G_z x / d.
  Eigen::VectorXd wgx(nx), g, gzw;
  for (int a = 0; a < nx; ++a) wgx[a] = wg[face[xface[a]]];
  F.face->applyS(wgx, g);
  F.face->applyGz(wgx, gzw);
  for (int a = 0; a < nx; ++a) g[a] += gt[xface[a]];
  Eigen::VectorXd fz0 = Eigen::VectorXd::Zero(nn);
  for (int i = 0; i < nn; ++i)
    if (!dofs_->open(i)) fz0[i] = -(gt[dofs_->zface[i]] + gzw[i]) / d;
  Eigen::VectorXd x = wgx;
  if (!newton_->solve(*F.face, d, g, fz0, x)) {
    if (newton_->worst() >= 0) worst_dof_ = face[xface[newton_->worst()]];
    return false;
  }
  Eigen::VectorXd wt = Eigen::VectorXd::Zero(nt);
  for (int a = 0; a < nx; ++a) wt[xface[a]] = x[a] - wgx[a];
  ts0 = now();
  const Eigen::VectorXd vb = F.schur.expand(y, wt);  // the bulk's correction
  stats_.t_solve += now() - ts0;
  out.v = vk;
  for (int i = 0; i < nb; ++i) out.v[bulk[i]] = wg[bulk[i]] + vb[i];
  for (int a = 0; a < nx; ++a) out.v[face[xface[a]]] = x[a];
  out.q = qbase + d * out.v;
  out.a = (out.v - vbase) / d;
  products(out.v, out.Kv, out.Cv);
  out.Kq = Kqbase + d * out.Kv;
  out.fz = newton_->normalForces();
  return out.v.allFinite();
}

void ImplicitIntegrator::reactions(Stage& s) const {
  // On the known dofs: the substrate / plate force M a - (f_p - K q - C v), from the
  // stage's carried products; zero elsewhere, where it balances. Only the accepted
  // step's end needs it, and only on the plate and the contact (the symmetry face's
  // reactions are not used).
  s.f_sub = Eigen::VectorXd::Zero(q_.size());
  const Eigen::VectorXd& fp = block_.pressureForce();
  const auto& mask = block_.constraintMask();
  for (int k : dofs_->known)
    if (mask[k] != DofConstraint::Symmetry) s.f_sub[k] = M_[k] * s.a[k] - fp[k] + s.Kq[k] + s.Cv[k];
}

double ImplicitIntegrator::errorNorm(double h, double d, const Stage& sg, const Stage& s1) {
  detail::CachedFactor& F = *stage_factor_;  // A(d)'s, or the one its stages reached from
  const auto& bulk = dofs_->bulk;
  const auto& face = dofs_->face;
  const auto& xface = dofs_->xface;
  const int ndof = block_.numDofs(), nb = int(bulk.size()), nt = int(face.size());
  const int nx = dofs_->unknowns();
  Eigen::VectorXd rq(ndof), rv(ndof), Krq(ndof);
  for (int i = 0; i < ndof; ++i) {
    rq[i] = trbdf2::errorFromSlopes(h, v_[i], sg.v[i], s1.v[i]);
    rv[i] = trbdf2::errorFromSlopes(h, a_[i], sg.a[i], s1.a[i]);
    Krq[i] = trbdf2::errorFromSlopes(h, Kv_[i], sg.Kv[i], s1.Kv[i]);  // K rq: it is linear
  }
  for (int k : dofs_->known) {
    if (rq[k] != 0.0)
      for (fem::SparseMatrix::InnerIterator it(K_, k); it; ++it) Krq[it.row()] -= it.value() * rq[k];
    rq[k] = rv[k] = 0;
  }
  // Filter through (I - d J)^-1 (the face Newton's last linearization): (A - d J_F) e_v = M r_v - d K r_q on the free
  // dofs (the closed contact holds: e = 0 there).
  const Eigen::VectorXd rhs = M_.cwiseProduct(rv) - d * Krq;
  Eigen::VectorXd r(nb + nt), y;
  for (int i = 0; i < nb; ++i) r[i] = rhs[bulk[i]];
  for (int j = 0; j < nt; ++j) r[nb + j] = rhs[face[j]];
  double ts0 = now();
  const Eigen::VectorXd gt = F.schur.condense(r, y);
  stats_.t_solve += now() - ts0;
  ++stats_.solves;
  Eigen::VectorXd gx(nx);
  for (int a = 0; a < nx; ++a) gx[a] = gt[xface[a]];
  const Eigen::VectorXd ex = newton_->applyInverse(*F.face, d, gx);
  Eigen::VectorXd et = Eigen::VectorXd::Zero(nt);
  for (int a = 0; a < nx; ++a) et[xface[a]] = ex[a];
  ts0 = now();
  const Eigen::VectorXd eb = F.schur.expand(y, et);
  stats_.t_solve += now() - ts0;
  const auto& ld = block_.loading();
  const auto& mat = block_.bulk().material();
  const double atol_v = opt_.tol * ld.V, atol_q = opt_.tol * ld.V * mat.etaT() / mat.E1();
  double err = 0;
  auto account = [&](int dof, double ev) {
    const double eq = rq[dof] + d * ev;
    const double e = std::max(std::abs(eq) / (atol_q + opt_.tol * std::abs(s1.q[dof])),
                              std::abs(ev) / (atol_v + opt_.tol * std::abs(s1.v[dof])));
    if (!(e <= err)) {  // (a NaN is the worst)
      err = std::isfinite(e) ? e : INFINITY;
      worst_dof_ = dof;
    }
  };
  for (int i = 0; i < nb; ++i) account(bulk[i], eb[i]);
  for (int a = 0; a < nx; ++a) account(face[xface[a]], ex[a]);
  return std::isfinite(err) ? err : INFINITY;
}

std::string ImplicitIntegrator::stepSizeFailure(bool newton_failed) const {
  std::ostringstream s;
  s << "step size fell below dt-min = " << opt_.dt_min << " at step " << stats_.accepted + 1
    << ", t = " << t_ << " ("
    << (newton_failed ? "the contact-face Newton did not converge; its residual is largest"
                      : "error control: the local error is largest");
  if (worst_dof_ >= 0) {
    const int n = worst_dof_ / 3;
    const auto x = block_.mesh().nodes.row(n);
    s << " at dof u_" << "xyz"[worst_dof_ % 3] << " of node " << n << ", (x, y, z) = (" << x(0)
      << ", " << x(1) << ", " << x(2) << ")";
  }
  s << ")";
  return s.str();
}

// The energy flows over an accepted step to s1, by the trapezoid rule (the powers at
// t_n are the ones computed at the end of the last step); returns the plate force at its end.
double ImplicitIntegrator::accountEnergies(double h, const Stage& s1) {
  const auto& c = block_.contact();
  const auto& law = block_.law();
  const double r = block_.reportFactor();
  auto frictionPower = [&](const Eigen::VectorXd& v, const Eigen::VectorXd& fz) {
    double p = 0;
    for (std::size_t i = 0; i < c.nodes.size(); ++i) {
      const int n = c.nodes[i];
      const Eigen::Vector2d w(v[3 * n], v[3 * n + 1]);
      Eigen::Vector2d F;
      Eigen::Matrix2d J;
      law.traction(fz[i], w, law.nodeState(theta_, int(i)), F, J);
      p -= F.dot(w);
    }
    return p;
  };
  double FT1 = 0;
  for (int n : block_.plateNodes()) FT1 += s1.f_sub[3 * n + 1];
  const double dU = drive_.displacement(t_ + h) - drive_.displacement(t_);
  e_.plate_work += r * 0.5 * (FT_ + FT1) * dU;
  e_.pressure_work += r * block_.pressureForce().dot(s1.q - q_);
  const double visc1 = s1.v.dot(s1.Cv), fric1 = frictionPower(s1.v, s1.fz);
  e_.viscous += r * 0.5 * h * (visc_power_ + visc1);
  e_.friction += r * 0.5 * h * (fric_power_ + fric1);
  visc_power_ = visc1;
  fric_power_ = fric1;
  return FT1;
}

std::vector<int> ImplicitIntegrator::switchContacts() {
  // Open where the substrate would pull, close on return to z = 0.
  const auto& c = block_.contact();
  bool switched = false;
  std::vector<int> landed;
  for (std::size_t i = 0; i < c.nodes.size(); ++i) {
    const int n = c.nodes[i];
    if (gap_[i] == Gap::Closed && fz_[i] < 0 && block_.contactOpens()) {
      gap_[i] = Gap::Open;
      switched = true;
    } else if (gap_[i] == Gap::Open && q_[3 * n + 2] < 0) {
      // Land it on z = 0 now: a known velocity -u_z/d that closes the gap within
      // the next stage would grow without bound as d shrinks.
      gap_[i] = Gap::Closed;
      switched = true;
      const int k = 3 * n + 2;
      for (fem::SparseMatrix::InnerIterator it(K_, k); it; ++it) {
        Kq_[it.row()] -= it.value() * q_[k];
        Kv_[it.row()] -= it.value() * v_[k];
      }
      for (fem::SparseMatrix::InnerIterator it(C_, k); it; ++it) Cv_[it.row()] -= it.value() * v_[k];
      q_[k] = 0;
      v_[k] = 0;  // an inelastic landing
      landed.push_back(3 * n + 2);
    }
    if (gap_[i] == Gap::Open || fz_[i] < 0) fz_[i] = 0;
  }
  if (switched) {
    ++stats_.contact_switches;
    dofs_->classify(gap_);
  }
  return landed;
}

void ImplicitIntegrator::step() {
  const double t_enter = now();
  struct Timer {  // t_step on every way out
    double t0;
    double& acc;
    ~Timer() { acc += now() - t0; }
  } timer{t_enter, stats_.t_step};
  const auto& c = block_.contact();
  while (true) {
    const double h = h_, d = trbdf2::d_over_h * h;
    // Each stage's guess is the last velocity (with its products); the state at t_n
    // stays in the members until the step is accepted.
    Stage sg, s1;
    sg.v = v_;
    sg.Kv = Kv_;
    sg.Cv = Cv_;
    bool ok = stage(d, q_ + d * v_, v_ + d * a_, Kq_ + d * Kv_, t_ + trbdf2::gamma * h, sg);
    if (ok) {
      s1.v = sg.v;
      s1.Kv = sg.Kv;
      s1.Cv = sg.Cv;
      ok = stage(d, trbdf2::a * sg.q + trbdf2::b * q_, trbdf2::a * sg.v + trbdf2::b * v_,
                      trbdf2::a * sg.Kq + trbdf2::b * Kq_, t_ + h, s1);
    }
    // A fixed step takes no error estimate (it would be one more solve a step, unused).
    const bool fixed = opt_.fixed_dt > 0;
    const double err = !ok ? INFINITY : fixed ? 0.0 : errorNorm(h, d, sg, s1);
    if (!ok && fixed) {
      std::ostringstream why;
      why << "the contact-face Newton did not converge at step " << stats_.accepted + 1 << ", t = " << t_
          << ", with the fixed step " << h;
      diagnosis_ = why.str();
      return;
    }
    if (!ok || err > 1.0) {
      ++stats_.rejected;
      h_ = quantize(ctl_.reject(h, err));
      if (h_ < opt_.dt_min) {
        diagnosis_ = stepSizeFailure(!ok);
        return;
      }
      continue;
    }
    // Accept: the energies over the step, then the new state.
    reactions(s1);
    const double FT1 = accountEnergies(h, s1);
    const auto& law = block_.law();
    for (std::size_t i = 0; i < c.nodes.size(); ++i) {
      const int n = c.nodes[i];
      fz_[i] = s1.f_sub[3 * n + 2];
      const Eigen::Vector2d w(s1.v[3 * n], s1.v[3 * n + 1]);
      Eigen::Vector2d F;
      Eigen::Matrix2d J;
      law.traction(s1.fz[i], w, law.nodeState(theta_, int(i)), F, J);
      ft_.row(i) = F.transpose();
      if (law.stateSize() > 0) law.evolve(law.nodeState(theta_, int(i)), w.norm(), h);
    }
    q_ = s1.q;
    v_ = s1.v;
    Kq_ = s1.Kq;
    Kv_ = s1.Kv;
    Cv_ = s1.Cv;
    const std::vector<int> landed = switchContacts();
    if (!landed.empty()) {
      // A landing is an inelastic impact: the energy it removes (the kinetic energy
      // of v_z, the elastic energy of the small penetration) is work of the contact.
      const double before = block_.elasticEnergy(s1.q) + block_.kineticEnergy(s1.v);
      e_.contact_work += block_.elasticEnergy(q_) + block_.kineticEnergy(v_) - before;
    }
    a_ = s1.a;
    for (int dof : landed) a_[dof] = 0;
    FT_ = FT1;
    t_ += h;
    h_last_ = h;
    ++stats_.accepted;
    if (fixed) return;
    // Grow by at least a factor 1.4 or not at all: every new rung is a factorization.
    const double proposal = quantize(std::min(ctl_.accept(h, err), opt_.dt_max));
    h_ = proposal > h && proposal < 1.4 * h ? h : proposal;
    return;
  }
}

Sample ImplicitIntegrator::observe() const {
  return block_.observe(t_, drive_.displacement(t_), FT_, v_);
}

Energies ImplicitIntegrator::energies() const {
  Energies e = e_;
  e.elastic = block_.elasticEnergy(q_);
  e.kinetic = block_.kineticEnergy(v_);
  return e;
}

}  // namespace groove
