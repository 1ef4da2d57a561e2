#include "groove/solver/implicit_integrator.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "groove/geometry/parameter.hpp"
#include "implicit_factor.hpp"
#include "sparse_util.hpp"

namespace groove {

using detail::now;

void ImplicitOptions::validate() const {
  require("tol", tol, openInterval(0.0, 1.0));
  require("dt-initial", dt_initial, positive());
  require("dt-min", dt_min, positive());
  require("dt-max", dt_max, nonNegative());
  require("cache", cache >= 1, "must be >= 1");
  require("rungs", rungs >= 1 && rungs <= 16, "must be in [1, 16]");
  require("refresh-ratio", refresh_ratio, halfOpen(0.0, 1.0));
  require("newton-tol", newton_tol, halfOpen(0.0, 1.0));
}


namespace {
// Friction force on a node F = -phi(s) v/s, phi = mu(s) f_z, and dF/dv.
void friction(const FrictionLaw& law, double fz, const Eigen::Vector2d& v, Eigen::Vector2d& F,
              Eigen::Matrix2d& J) {
  const double s = v.norm();
  const auto& f = law.parameters();
  if (fz <= 0) {
    F.setZero();
    J.setZero();
    return;
  }
  if (law.branch(s) == FrictionLaw::Branch::Static) {
    // Linear, -mu(v_e+) fz / v_e v: the slope meets the weakening branch at v_e, so
    // the stage equations always have a root (the paper's law jumps down by
    // (mu_S - mu_K) v_e / v_c = 4e-4 there, and a node whose balance falls in that
    // gap has none: Newton then fails at every step size).
    const double c = (f.mu_s - (f.mu_s - f.mu_k) * f.ve / f.vc) * fz / f.ve;
    F = -c * v;
    J = -c * Eigen::Matrix2d::Identity();
    return;
  }
  const Eigen::Vector2d e = v / s;
  const double phi = law.mu(s) * fz, dphi = law.dmu(s) * fz;
  F = -phi * e;
  J = -(dphi * e * e.transpose() + (phi / s) * (Eigen::Matrix2d::Identity() - e * e.transpose()));
}
}  // namespace

ImplicitIntegrator::ImplicitIntegrator(const BlockModel& block, const RelaxationResult& relaxed,
                                       ImplicitOptions opt)
    : block_(block), opt_(opt) {
  opt_.validate();
  const auto& mat = block.bulk().material();
  drive_ = PlateDrive{block.loading().V, opt_.t_ramp < 0 ? mat.etaT() / mat.E1() : opt_.t_ramp};
  if (opt_.newton_tol <= 0) opt_.newton_tol = 1e-3 * opt_.tol;
  if (opt_.dt_max <= 0) opt_.dt_max = block.design().L * 1e-4 / block.loading().V;
  K_ = block.bulk().stiffness();
  C_ = block.bulk().viscosity();
  K_.makeCompressed();
  C_.makeCompressed();
  same_pattern_ = detail::samePattern(K_, C_);
  M_ = block.mass();
  open_.assign(block.contact().nodes.size(), 0);
  for (std::size_t i = 0; i < open_.size(); ++i) open_[i] = relaxed.state[i] == 'o';
  setupFace();
  classify();
  const int ndof = block.numDofs();
  q_ = relaxed.u;
  v_ = Eigen::VectorXd::Zero(ndof);
  a_ = v_;
  Kq_ = detail::symmetricProduct(K_, q_);
  Kv_ = v_;
  Cv_ = v_;
  fz_ = relaxed.f_z;
  ft_ = relaxed.f_t;
  h_ = h_ref_ = opt_.dt_initial;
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

// Whether the chord iteration should refresh its LU: when the iterations it still
// needs at the last contraction (residual ratio^2 `ratio2`, the correction `togo`
// times the tolerance) would cost more than a refresh, counted in flops (2/3 n^3
// for the LU against ~20 n^2 for an iteration with its residuals), or when it
// contracts by less than 0.9.
bool ImplicitIntegrator::slowChord(double ratio2, double togo, int n) const {
  if (opt_.refresh_ratio > 0) return ratio2 > opt_.refresh_ratio * opt_.refresh_ratio;
  const double rho = std::sqrt(ratio2);
  if (!(rho < 0.9)) return true;
  if (togo <= 1.0) return false;
  return std::log(togo) / -std::log(rho) > std::max(2.0, n / 30.0);
}

bool ImplicitIntegrator::solveStage(double d, const Eigen::VectorXd& qbase,
                                    const Eigen::VectorXd& vbase, const Eigen::VectorXd& Kqbase,
                                    double ts, Stage& out) {
  Factor& F = factor(d);
  const auto& law = block_.law();
  const auto& mask = block_.constraintMask();
  const int nb = int(bulk_.size()), nt = int(face_.size()), nx = int(xface_.size());
  const int nn = int(open_.size());
  // Known velocities land the known dofs where they must be: q = q_base + d v
  // (closed contact: u_z = 0). Every stage velocity is vk + w, w = 0 on them.
  Eigen::VectorXd vk = Eigen::VectorXd::Zero(q_.size());
  const double U = drive_.displacement(ts);
  for (int k : known_) vk[k] = ((mask[k] == 1 ? U : 0.0) - qbase[k]) / d;
  // The unknown w = v - vk (zero on the known dofs) is found as a correction to the
  // guess w_g (out.v on the free dofs): the right-hand side is the stage residual at
  // v_g = vk + w_g, r = M (v_base - v_g) + d (f_p - C v_g - K (q_base + d v_g)),
  // which is small, so solves in single precision keep the accuracy of double ones.
  Eigen::VectorXd wg = out.v;
  for (int k : known_) wg[k] = 0;
  const Eigen::VectorXd vg = vk + wg;
  // K v_g and C v_g from the guess's products: v_g differs from out.v on known dofs only.
  Eigen::VectorXd Kvg = out.Kv, Cvg = out.Cv;
  for (int k : known_) {
    const double dk = vg[k] - out.v[k];
    if (dk == 0.0) continue;
    for (fem::SparseMatrix::InnerIterator it(K_, k); it; ++it) Kvg[it.row()] += it.value() * dk;
    for (fem::SparseMatrix::InnerIterator it(C_, k); it; ++it) Cvg[it.row()] += it.value() * dk;
  }
  const Eigen::VectorXd bfull =
      M_.cwiseProduct(vbase - vg) + d * (block_.pressureForce() - Cvg - Kqbase - d * Kvg);
  Eigen::VectorXd r(nb + nt), y;
  for (int i = 0; i < nb; ++i) r[i] = bfull[bulk_[i]];
  for (int j = 0; j < nt; ++j) r[nb + j] = bfull[face_[j]];
  double ts0 = now();
  const Eigen::VectorXd gt = F.schur.condense(r, y);  // y: the forward solve, for expand()
  stats_.t_solve += now() - ts0;
  ++stats_.solves;
  // The face equations for w itself: g = g_t + S w_g (condensing A w_g gives S w_g).
  Eigen::VectorXd wgx(nx), g, gzw;
  for (int a = 0; a < nx; ++a) wgx[a] = wg[face_[xface_[a]]];
  detail::symv(F.S, wgx, g);
  detail::gemv(F.Gz, wgx, gzw);
  for (int a = 0; a < nx; ++a) g[a] += gt[xface_[a]];
  // Normal forces of the closed nodes, affine in x: f_z = fz0 + Gz x / d.
  Eigen::VectorXd fz0 = Eigen::VectorXd::Zero(nn);
  for (int i = 0; i < nn; ++i)
    if (!open_[i]) fz0[i] = -(gt[zface_[i]] + gzw[i]) / d;

  // Semismooth Newton on H(x) = S x - d F(x) - g.
  Eigen::VectorXd vc = wgx;
  std::vector<int> tslot(2 * nn, -1);  // (node, k) -> index in x
  for (int i = 0; i < 2 * nn; ++i)
    if (tslot_face_[i] >= 0) tslot[i] = xslot_[tslot_face_[i]];
  auto nodeVelocity = [&](const Eigen::VectorXd& x, int i) {
    Eigen::Vector2d w;
    for (int k = 0; k < 2; ++k) w[k] = tslot[2 * i + k] >= 0 ? x[tslot[2 * i + k]] : 0.0;
    return w;  // symmetry x is known zero
  };
  Eigen::VectorXd fzu(nn);
  auto normalForces = [&](const Eigen::VectorXd& x) {
    detail::gemv(F.Gz, x, fzu);
    fzu = fz0 + fzu / d;
    for (int i = 0; i < nn; ++i)
      if (open_[i]) fzu[i] = 0;
  };
  // The Jacobian's friction part, kept from the last residual evaluation and
  // assembled only when the LU is refreshed: dF_i/dv_i per node and F_i/f_z per
  // tangential dof (F is proportional to f_z, which depends on every v_c through Gz).
  struct Linearization {
    std::vector<Eigen::Matrix2d> J;
    Eigen::VectorXd w;
  };
  auto residual = [&](const Eigen::VectorXd& x, Eigen::VectorXd& H, Linearization& lin) {
    normalForces(x);
    detail::symv(F.S, x, H);  // S is symmetric
    H -= g;
    lin.J.resize(nn);
    lin.w.setZero(nx);
    for (int i = 0; i < nn; ++i) {
      Eigen::Vector2d Fi;
      const Eigen::Vector2d w = nodeVelocity(x, i);
      const double fz = std::max(fzu[i], 0.0);
      friction(law, fz, w, Fi, lin.J[i]);
      for (int k = 0; k < 2; ++k) {
        const int a = tslot[2 * i + k];
        if (a < 0) continue;
        H[a] -= d * Fi[k];
        if (fz > 0) lin.w[a] = Fi[k] / fz;
      }
    }
    return H.squaredNorm();
  };
  // Assembled straight into the LU's single-precision storage, in one pass over S.
  auto jacobian = [&](const Linearization& lin, Eigen::MatrixXf& J) {
    J.resize(nx, nx);
    for (int b = 0; b < nx; ++b) {
      const double* Sb = F.S.col(b).data();
      const double* Gb = F.Gz.col(b).data();
      float* Jb = J.col(b).data();
      for (int a = 0; a < nx; ++a) {
        const int g = F.gz_row[a];
        Jb[a] = float(g < 0 ? Sb[a] : Sb[a] - lin.w[a] * Gb[g]);
      }
    }
    for (int i = 0; i < nn; ++i)
      for (int k = 0; k < 2; ++k) {
        const int a = tslot[2 * i + k];
        if (a < 0) continue;
        for (int l = 0; l < 2; ++l) {
          const int b = tslot[2 * i + l];
          if (b < 0) continue;
          const int g = F.gz_row[a];
          const double Jab = (g < 0 ? F.S(a, b) : F.S(a, b) - lin.w[a] * F.Gz(g, b)) - d * lin.J[i](k, l);
          J(a, b) = float(Jab);
        }
      }
  };
  Eigen::VectorXd H, Ht, vt;
  Linearization lin, lint;
  const double V = block_.loading().V;
  {
    ++stats_.stages;
    const double tn = now();
    double phi = residual(vc, H, lin);
    bool converged = false;
    // Chord iterations on a cached LU of S - d J, refreshed when it stops
    // paying: a line search that fails, or a contraction too slow for the
    // iterations still to go (slowChord).
    // The law is piecewise linear, so with a fresh LU and the right branches one
    // iteration is exact; in long sticking phases the same LU serves many steps.
    bool fresh = false;
    for (int it = 0; it < 60 && !converged; ++it) {
      ++stats_.newton_iterations;
      if (!F.lu_valid) {
        const double t0 = now();
        jacobian(lin, F.lu.matrix());
        F.lu.factorize();
        stats_.t_lu += now() - t0;
        F.lu_valid = true;
        fresh = true;
        ++stats_.lu;
      }
      const Eigen::VectorXd dv = -F.lu.solve(H);
      if (!dv.allFinite()) return false;
      double step = 1.0, phit = 0;
      bool descent = false;
      for (int ls = 0; ls < 30; ++ls) {
        vt = vc + step * dv;
        phit = residual(vt, Ht, lint);
        if (phit <= (1.0 - 1e-4 * step) * phi || phit == 0.0) { descent = true; break; }
        step *= 0.5;
      }
      if (!descent) {
        if (fresh) return false;  // even a fresh Jacobian finds no descent
        F.lu_valid = false;       // retry with a fresh one
        continue;
      }
      const double scale = V + vc.cwiseAbs().maxCoeff(), dvmax = dv.cwiseAbs().maxCoeff();
      converged = (step == 1.0 && dvmax <= opt_.newton_tol * scale) || phit == 0.0;
      if (!converged && slowChord(phit / phi, dvmax / (opt_.newton_tol * scale), nx)) F.lu_valid = false;
      vc.swap(vt);
      H.swap(Ht);
      std::swap(lin, lint);
      phi = phit;
      fresh = false;
    }
    stats_.t_newton += now() - tn;
    if (!converged) {
      Eigen::Index a = 0;
      H.cwiseAbs().maxCoeff(&a);  // where the friction balance is worst
      if (H.size() > 0) worst_dof_ = face_[xface_[a]];
      return false;
    }
    Eigen::VectorXd wt = Eigen::VectorXd::Zero(nt);
    for (int a = 0; a < nx; ++a) wt[xface_[a]] = vc[a] - wgx[a];
    ts0 = now();
    const Eigen::VectorXd vb = F.schur.expand(y, wt);  // the bulk's correction
    stats_.t_solve += now() - ts0;
    out.v = vk;
    for (int i = 0; i < nb; ++i) out.v[bulk_[i]] = wg[bulk_[i]] + vb[i];
    for (int a = 0; a < nx; ++a) out.v[face_[xface_[a]]] = vc[a];
    out.q = qbase + d * out.v;
    out.a = (out.v - vbase) / d;
    products(out.v, out.Kv, out.Cv);
    out.Kq = Kqbase + d * out.Kv;
    normalForces(vc);
    out.fz = fzu.cwiseMax(0.0);
    return out.v.allFinite();
  }
}

void ImplicitIntegrator::reactions(Stage& s) const {
  // On the known dofs: the substrate / plate force M a - (f_p - K q - C v), from the
  // stage's carried products; zero elsewhere, where it balances. Only the accepted
  // step's end needs it, and only on the plate and the contact (mask 2, the symmetry
  // face's reactions, are not used).
  s.f_sub = Eigen::VectorXd::Zero(q_.size());
  const Eigen::VectorXd& fp = block_.pressureForce();
  const auto& mask = block_.constraintMask();
  for (int k : known_)
    if (mask[k] != 2) s.f_sub[k] = M_[k] * s.a[k] - fp[k] + s.Kq[k] + s.Cv[k];
}

double ImplicitIntegrator::errorNorm(double h, double d, const Stage& sg, const Stage& s1) {
  Factor& F = factor(d);
  const int ndof = block_.numDofs(), nb = int(bulk_.size()), nt = int(face_.size());
  const int nx = int(xface_.size());
  Eigen::VectorXd rq(ndof), rv(ndof), Krq(ndof);
  for (int i = 0; i < ndof; ++i) {
    rq[i] = trbdf2::errorFromSlopes(h, v_[i], sg.v[i], s1.v[i]);
    rv[i] = trbdf2::errorFromSlopes(h, a_[i], sg.a[i], s1.a[i]);
    Krq[i] = trbdf2::errorFromSlopes(h, Kv_[i], sg.Kv[i], s1.Kv[i]);  // K rq: it is linear
  }
  for (int k : known_) {
    if (rq[k] != 0.0)
      for (fem::SparseMatrix::InnerIterator it(K_, k); it; ++it) Krq[it.row()] -= it.value() * rq[k];
    rq[k] = rv[k] = 0;
  }
  // Filter through (I - d J)^-1: (A - d J_F) e_v = M r_v - d K r_q on the free
  // dofs (the closed contact holds: e = 0 there).
  const Eigen::VectorXd rhs = M_.cwiseProduct(rv) - d * Krq;
  Eigen::VectorXd r(nb + nt), y;
  for (int i = 0; i < nb; ++i) r[i] = rhs[bulk_[i]];
  for (int j = 0; j < nt; ++j) r[nb + j] = rhs[face_[j]];
  double ts0 = now();
  const Eigen::VectorXd gt = F.schur.condense(r, y);
  stats_.t_solve += now() - ts0;
  ++stats_.solves;
  Eigen::VectorXd gx(nx);
  for (int a = 0; a < nx; ++a) gx[a] = gt[xface_[a]];
  const Eigen::VectorXd ex = F.lu.solve(gx);
  Eigen::VectorXd et = Eigen::VectorXd::Zero(nt);
  for (int a = 0; a < nx; ++a) et[xface_[a]] = ex[a];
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
  for (int i = 0; i < nb; ++i) account(bulk_[i], eb[i]);
  for (int a = 0; a < nx; ++a) account(face_[xface_[a]], ex[a]);
  return std::isfinite(err) ? err : INFINITY;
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
    bool ok = solveStage(d, q_ + d * v_, v_ + d * a_, Kq_ + d * Kv_, t_ + trbdf2::gamma * h, sg);
    if (ok) {
      s1.v = sg.v;
      s1.Kv = sg.Kv;
      s1.Cv = sg.Cv;
      ok = solveStage(d, trbdf2::a * sg.q + trbdf2::b * q_, trbdf2::a * sg.v + trbdf2::b * v_,
                      trbdf2::a * sg.Kq + trbdf2::b * Kq_, t_ + h, s1);
    }
    const double err = ok ? errorNorm(h, d, sg, s1) : INFINITY;
    if (!ok || err > 1.0) {
      ++stats_.rejected;
      h_ = quantize(ctl_.reject(h, err));
      if (h_ < opt_.dt_min) {
        std::ostringstream s;
        s << "step size fell below dt-min = " << opt_.dt_min << " at step " << stats_.accepted + 1
          << ", t = " << t_ << " ("
          << (ok ? "error control: the local error is largest" : "the contact-face Newton did not converge; "
                                                                  "its residual is largest");
        if (worst_dof_ >= 0) {
          const int n = worst_dof_ / 3;
          const auto x = block_.mesh().nodes.row(n);
          s << " at dof u_" << "xyz"[worst_dof_ % 3] << " of node " << n << ", (x, y, z) = (" << x(0)
            << ", " << x(1) << ", " << x(2) << ")";
        }
        s << ")";
        diagnosis_ = s.str();
        return;
      }
      continue;
    }
    // Accept: energies by the trapezoid rule over the step, then the new state.
    reactions(s1);
    const double r = block_.reportFactor();
    auto frictionPower = [&](const Eigen::VectorXd& v, const Eigen::VectorXd& fz) {
      double p = 0;
      for (std::size_t i = 0; i < c.nodes.size(); ++i) {
        const int n = c.nodes[i];
        const Eigen::Vector2d w(v[3 * n], v[3 * n + 1]);
        Eigen::Vector2d F;
        Eigen::Matrix2d J;
        friction(block_.law(), fz[i], w, F, J);
        p -= F.dot(w);
      }
      return p;
    };
    double FT1 = 0;
    for (int n : block_.plateNodes()) FT1 += s1.f_sub[3 * n + 1];
    const double dU = drive_.displacement(t_ + h) - drive_.displacement(t_);
    e_.plate_work += r * 0.5 * (FT_ + FT1) * dU;
    e_.pressure_work += r * block_.pressureForce().dot(s1.q - q_);
    // Trapezoid rule; the powers at t_n are the ones computed at the end of the last step.
    const double visc1 = s1.v.dot(s1.Cv), fric1 = frictionPower(s1.v, s1.fz);
    e_.viscous += r * 0.5 * h * (visc_power_ + visc1);
    e_.friction += r * 0.5 * h * (fric_power_ + fric1);
    visc_power_ = visc1;
    fric_power_ = fric1;
    for (std::size_t i = 0; i < c.nodes.size(); ++i) {
      const int n = c.nodes[i];
      fz_[i] = s1.f_sub[3 * n + 2];
      Eigen::Vector2d F;
      Eigen::Matrix2d J;
      friction(block_.law(), s1.fz[i], Eigen::Vector2d(s1.v[3 * n], s1.v[3 * n + 1]), F, J);
      ft_.row(i) = F.transpose();
    }
    q_ = s1.q;
    v_ = s1.v;
    Kq_ = s1.Kq;
    Kv_ = s1.Kv;
    Cv_ = s1.Cv;
    // Contact switches: open where the substrate would pull, close on return to z = 0.
    bool switched = false;
    std::vector<int> landed;
    for (std::size_t i = 0; i < c.nodes.size(); ++i) {
      const int n = c.nodes[i];
      if (!open_[i] && fz_[i] < 0) { open_[i] = 1; switched = true; }
      else if (open_[i] && q_[3 * n + 2] < 0) {
        // Land it on z = 0 now: a known velocity -u_z/d that closes the gap within
        // the next stage would grow without bound as d shrinks.
        open_[i] = 0;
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
      if (open_[i] || fz_[i] < 0) fz_[i] = 0;
    }
    if (switched) {
      ++stats_.contact_switches;
      classify();
    }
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
