#include "groove/solver/implicit_integrator.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/CholmodSupport>

#include "groove/geometry/parameter.hpp"
#include "groove/solver/schur_factor.hpp"
#include "sparse_util.hpp"

namespace groove {

void ImplicitOptions::validate() const {
  require("tol", tol, openInterval(0.0, 1.0));
  require("dt-initial", dt_initial, positive());
  require("dt-min", dt_min, positive());
  require("dt-max", dt_max, nonNegative());
  require("cache", cache >= 1, "must be >= 1");
  require("rungs", rungs >= 1 && rungs <= 16, "must be in [1, 16]");
  require("linear-solver", linear_solver == "ldlt" || linear_solver == "cholmod",
          "must be 'ldlt' (Eigen simplicial) or 'cholmod' (supernodal)");
}

namespace {
// The sparse Cholesky of A_bb: Eigen's simplicial LDL^T or CHOLMOD's supernodal
// LL^T (ImplicitOptions::linear_solver), behind one solve().
class BulkSolver {
 public:
  void compute(const fem::SparseMatrix& A, bool cholmod) {
    if (cholmod) {
      chol_ = std::make_unique<Eigen::CholmodSupernodalLLT<fem::SparseMatrix>>();
      chol_->compute(A);
      ok_ = chol_->info() == Eigen::Success;
    } else {
      ldlt_ = std::make_unique<Eigen::SimplicialLDLT<fem::SparseMatrix>>();
      ldlt_->compute(A);
      ok_ = ldlt_->info() == Eigen::Success;
    }
  }
  bool ok() const { return ok_; }
  template <typename M>
  Eigen::MatrixXd solve(const M& b) const {
    return chol_ ? Eigen::MatrixXd(chol_->solve(b)) : Eigen::MatrixXd(ldlt_->solve(b));
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const {
    return chol_ ? Eigen::VectorXd(chol_->solve(b)) : Eigen::VectorXd(ldlt_->solve(b));
  }

 private:
  std::unique_ptr<Eigen::SimplicialLDLT<fem::SparseMatrix>> ldlt_;
  std::unique_ptr<Eigen::CholmodSupernodalLLT<fem::SparseMatrix>> chol_;
  bool ok_ = false;
};
}  // namespace

struct ImplicitIntegrator::Factor {
  double d = 0;
  fem::SparseMatrix A, Abc;  // full iteration matrix; bulk-tangential coupling
  BulkSolver Abb;            // "ldlt": A_bb alone, S by solves with every column of A_bc
  detail::SchurFactor schur;  // "cholmod": [b, c, z] with the face last, S read off the factor
  bool use_schur = false;
  std::vector<int> zrow;      // contact nodes whose u_z trails the factorization (closed)
  Eigen::VectorXd solveB(const Eigen::VectorXd& r) const {
    return use_schur ? schur.solveLeading(r) : Abb.solve(r);
  }
  // v_b for given v_c (closed contact: v_z known, already in the right-hand side).
  Eigen::VectorXd expand(const Eigen::VectorXd& y, const Eigen::VectorXd& vc) const {
    Eigen::VectorXd vt = Eigen::VectorXd::Zero(vc.size() + Eigen::Index(zrow.size()));
    vt.head(vc.size()) = vc;
    return schur.expand(y, vt);
  }
  Eigen::MatrixXd S;  // condensed onto the tangential contact dofs
  Eigen::MatrixXd Gz;  // d f_z / d v_c times d: the normal forces are affine in v_c
  Eigen::MatrixXd Gzt;  // Gz row of each tangential dof's node
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;  // of S - d J at the last Newton iterate
  bool lu_valid = false;
  long used = 0;
};

namespace {
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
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
  if (opt_.dt_max <= 0) opt_.dt_max = block.design().L * 1e-4 / block.loading().V;
  K_ = block.bulk().stiffness();
  C_ = block.bulk().viscosity();
  M_ = block.mass();
  open_.assign(block.contact().nodes.size(), 0);
  for (std::size_t i = 0; i < open_.size(); ++i) open_[i] = relaxed.state[i] == 'o';
  classify();
  const int ndof = block.numDofs();
  q_ = relaxed.u;
  v_ = Eigen::VectorXd::Zero(ndof);
  a_ = v_;
  fz_ = relaxed.f_z;
  ft_ = relaxed.f_t;
  h_ = h_ref_ = opt_.dt_initial;
  FT_ = relaxed.plate_force / block.reportFactor();
  e_.elastic = block.elasticEnergy(q_);
  e_.initial = e_.elastic;
}

ImplicitIntegrator::~ImplicitIntegrator() = default;

void ImplicitIntegrator::classify() {
  const int ndof = block_.numDofs();
  const auto& mask = block_.constraintMask();
  std::vector<char> kind(ndof, 'b');  // b bulk, c tangential contact, k known
  for (int d = 0; d < ndof; ++d)
    if (mask[d]) kind[d] = 'k';
  const auto& c = block_.contact();
  std::vector<int> node_of_dof(ndof, -1);
  for (std::size_t i = 0; i < c.nodes.size(); ++i) {
    const int n = c.nodes[i];
    if (!open_[i]) kind[3 * n + 2] = 'k';
    for (int k = 0; k < 2; ++k) {
      if (kind[3 * n + k] != 'k') kind[3 * n + k] = 'c';
      node_of_dof[3 * n + k] = int(i);
    }
  }
  known_.clear();
  bulk_.clear();
  tang_.clear();
  tang_node_.clear();
  where_.assign(ndof, 0);
  for (int d = 0; d < ndof; ++d) {
    if (kind[d] == 'k') known_.push_back(d);
    else if (kind[d] == 'b') { where_[d] = int(bulk_.size()); bulk_.push_back(d); }
    else { where_[d] = -1 - int(tang_.size()); tang_.push_back(d); tang_node_.push_back(node_of_dof[d]); }
  }
}

double ImplicitIntegrator::quantize(double h) const {
  // Step sizes on the ladder h_ref 2^(k/rungs), so that factorizations can be reused.
  const double r = opt_.rungs;
  const double k = std::floor(r * std::log2(h / h_ref_) + 1e-9);
  return h_ref_ * std::exp2(k / r);
}

ImplicitIntegrator::Factor& ImplicitIntegrator::factor(double d) {
  // Keyed by the open contact nodes too: the same nodes open and close again in
  // every bulk slip, and their factorizations are worth keeping.
  const std::pair<std::string, int> key{
      std::string(open_.begin(), open_.end()),
      static_cast<int>(std::lround(opt_.rungs * std::log2(d / (trbdf2::d_over_h * h_ref_))))};
  auto it = cache_.find(key);
  if (it != cache_.end()) {
    it->second->used = ++use_clock_;
    return *it->second;
  }
  if (static_cast<int>(cache_.size()) >= opt_.cache) {  // evict the least recently used
    auto lru = cache_.begin();
    for (auto j = cache_.begin(); j != cache_.end(); ++j)
      if (j->second->used < lru->second->used) lru = j;
    cache_.erase(lru);
  }
  const double t0 = now();
  auto f = std::make_unique<Factor>();
  f->d = d;
  fem::SparseMatrix Md(M_.size(), M_.size());
  Md.reserve(Eigen::VectorXi::Constant(M_.size(), 1));
  for (int i = 0; i < M_.size(); ++i) Md.insert(i, i) = M_[i];
  f->A = Md + d * C_ + (d * d) * K_;
  const int ndof = block_.numDofs(), nb = int(bulk_.size()), nc = int(tang_.size());
  std::vector<int> bmap(ndof, -1), cmap(ndof, -1);
  for (int i = 0; i < nb; ++i) bmap[bulk_[i]] = i;
  for (int i = 0; i < nc; ++i) cmap[tang_[i]] = i;
  f->Abc = detail::submatrix(f->A, bmap, nb, cmap, nc);
  const auto& cn = block_.contact().nodes;
  const int nz = int(cn.size());
  if (opt_.linear_solver == "cholmod") {
    // One factorization of [b, c, z_closed]: the Schur complement of b gives S
    // (the c block) and Gz (the z-c block) at once.
    std::vector<int> tmap(ndof, -1);
    auto& zrow = f->zrow;
    for (int i = 0; i < nb; ++i) tmap[bulk_[i]] = i;
    for (int i = 0; i < nc; ++i) tmap[tang_[i]] = nb + i;
    int nt = nc;
    for (int i = 0; i < nz; ++i)
      if (!open_[i]) { tmap[3 * cn[i] + 2] = nb + nt++; zrow.push_back(i); }
    const int n = nb + nt;
    f->use_schur = true;
    if (!f->schur.compute(detail::submatrix(f->A, tmap, n, tmap, n), nb))
      throw std::runtime_error("implicit: the iteration matrix is not positive definite");
    const Eigen::MatrixXd& Sf = f->schur.schur();
    f->S = Sf.topLeftCorner(nc, nc);
    f->Gz = Eigen::MatrixXd::Zero(nz, nc);
    for (std::size_t k = 0; k < zrow.size(); ++k) f->Gz.row(zrow[k]) = Sf.block(nc + k, 0, 1, nc);
  } else {
    f->Abb.compute(detail::submatrix(f->A, bmap, nb, bmap, nb), false);
    if (!f->Abb.ok()) throw std::runtime_error("implicit: A_bb is not positive definite");
    const Eigen::MatrixXd Acc = Eigen::MatrixXd(detail::submatrix(f->A, cmap, nc, cmap, nc));
    const Eigen::MatrixXd X = f->Abb.solve(Eigen::MatrixXd(f->Abc));  // the dominant cost
    f->S = Acc - Eigen::MatrixXd(f->Abc.transpose() * X);
    // Normal reactions f_z = (A_z. v - b0_z) / d of the closed contact nodes, with
    // v_b = A_bb^-1 (b_b - A_bc v_c): their v_c part is (A_zc - A_zb X) v_c / d.
    std::vector<int> zmap(ndof, -1);
    for (int i = 0; i < nz; ++i)
      if (!open_[i]) zmap[3 * cn[i] + 2] = i;
    f->Gz = Eigen::MatrixXd(detail::submatrix(f->A, zmap, nz, cmap, nc)) -
            Eigen::MatrixXd(detail::submatrix(f->A, zmap, nz, bmap, nb)) * X;
  }
  // Gz expanded to one row per tangential dof, for the Newton Jacobian.
  f->Gzt.resize(nc, nc);
  for (int a = 0; a < nc; ++a) f->Gzt.row(a) = f->Gz.row(tang_node_[a]);
  f->used = ++use_clock_;
  ++stats_.factorizations;
  stats_.t_factor += now() - t0;
  auto& ref = *f;
  cache_[key] = std::move(f);
  return ref;
}

bool ImplicitIntegrator::solveStage(double d, const Eigen::VectorXd& qbase,
                                    const Eigen::VectorXd& vbase, double ts, Stage& out) {
  Factor& F = factor(d);
  const auto& law = block_.law();
  const auto& c = block_.contact();
  const auto& mask = block_.constraintMask();
  const int nb = int(bulk_.size()), nc = int(tang_.size());
  // Known velocities land the known dofs where they must be: q = q_base + d v.
  Eigen::VectorXd vk = Eigen::VectorXd::Zero(q_.size());
  const double U = drive_.displacement(ts);
  for (int k : known_) vk[k] = ((mask[k] == 1 ? U : 0.0) - qbase[k]) / d;  // contact z: 0
  // b = M v_base + d (f_p - K q_base) - A v_known, on the free dofs.
  const Eigen::VectorXd bfull_raw = M_.cwiseProduct(vbase) + d * (block_.pressureForce() - K_ * qbase);
  const Eigen::VectorXd bfull = bfull_raw - F.A * vk;
  Eigen::VectorXd bb(nb), bc(nc);
  for (int i = 0; i < nb; ++i) bb[i] = bfull[bulk_[i]];
  for (int i = 0; i < nc; ++i) bc[i] = bfull[tang_[i]];
  const int nn = int(c.nodes.size());
  // The condensed right-hand side g, and the normal forces as an affine function
  // of v_c: fz = fz0 + Gz v_c / d (closed nodes).
  Eigen::VectorXd g, y, fz0 = Eigen::VectorXd::Zero(nn);
  if (F.use_schur) {
    const int nzc = int(F.zrow.size());
    Eigen::VectorXd r(nb + nc + nzc);
    r << bb, bc, Eigen::VectorXd::Zero(nzc);
    for (int k = 0; k < nzc; ++k) r[nb + nc + k] = bfull[3 * c.nodes[F.zrow[k]] + 2];
    const Eigen::VectorXd gt = F.schur.condense(r, y);  // y: the forward solve, for expand()
    g = gt.head(nc);
    for (int k = 0; k < nzc; ++k) fz0[F.zrow[k]] = -gt[nc + k] / d;
  } else {
    y = F.solveB(bb);
    g = bc - F.Abc.transpose() * y;
    Eigen::VectorXd w = vk;
    for (int i = 0; i < nb; ++i) w[bulk_[i]] = y[i];
    const Eigen::VectorXd Aw = F.A * w;
    for (int i = 0; i < nn; ++i) {
      const int z = 3 * c.nodes[i] + 2;
      if (!open_[i]) fz0[i] = (Aw[z] - bfull_raw[z]) / d;
    }
  }

  // Semismooth Newton on H(v_c) = S v_c - d F(v_c) - g.
  Eigen::VectorXd vc(nc);
  for (int i = 0; i < nc; ++i) vc[i] = out.v[tang_[i]];
  auto nodeVelocity = [&](const Eigen::VectorXd& x, int i) {
    const int n = c.nodes[i];
    Eigen::Vector2d w;
    for (int k = 0; k < 2; ++k) {
      const int dof = 3 * n + k;
      w[k] = where_[dof] < 0 ? x[-1 - where_[dof]] : 0.0;  // symmetry x is known zero
    }
    return w;
  };
  Eigen::VectorXd fzu(nn);
  auto normalForces = [&](const Eigen::VectorXd& x) {
    fzu = fz0 + F.Gz * x / d;
    for (int i = 0; i < nn; ++i)
      if (open_[i]) fzu[i] = 0;
  };
  std::vector<int> tslot(2 * nn, -1);  // (node, k) -> tangential index
  for (int i = 0; i < nc; ++i) tslot[2 * tang_node_[i] + (tang_[i] % 3)] = i;
  // The Jacobian's friction part, kept from the last residual evaluation and
  // assembled only when the LU is refreshed: dF_i/dv_i per node and F_i/f_z per
  // tangential dof (F is proportional to f_z, which depends on every v_c through Gz).
  struct Linearization {
    std::vector<Eigen::Matrix2d> J;
    Eigen::VectorXd w;
  };
  auto residual = [&](const Eigen::VectorXd& x, Eigen::VectorXd& H, Linearization& lin) {
    normalForces(x);
    H.noalias() = F.S * x;
    H -= g;
    lin.J.resize(nn);
    lin.w.setZero(nc);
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
  auto jacobian = [&](const Linearization& lin, Eigen::MatrixXd& J) {
    J = F.S;
    J.noalias() -= lin.w.asDiagonal() * F.Gzt;
    for (int i = 0; i < nn; ++i)
      for (int k = 0; k < 2; ++k) {
        const int a = tslot[2 * i + k];
        if (a < 0) continue;
        for (int l = 0; l < 2; ++l)
          if (tslot[2 * i + l] >= 0) J(a, tslot[2 * i + l]) -= d * lin.J[i](k, l);
      }
  };
  Eigen::VectorXd H, Ht, vt;
  Eigen::MatrixXd J;
  Linearization lin, lint;
  const double V = block_.loading().V;
  {
    ++stats_.stages;
    const double tn = now();
    double phi = residual(vc, H, lin);
    bool converged = false;
    // Chord iterations on a cached LU of S - d J, refreshed when it stops
    // paying: a line search that fails, or a residual reduction worse than 0.3.
    // The law is piecewise linear, so with a fresh LU and the right branches one
    // iteration is exact; in long sticking phases the same LU serves many steps.
    bool fresh = false;
    for (int it = 0; it < 60 && !converged; ++it) {
      ++stats_.newton_iterations;
      if (!F.lu_valid) {
        const double t0 = now();
        jacobian(lin, J);
        F.lu.compute(J);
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
      const double scale = V + vc.cwiseAbs().maxCoeff();
      converged = (step == 1.0 && dv.cwiseAbs().maxCoeff() <= 1e-11 * scale) || phit == 0.0;
      if (!converged && phit > 0.09 * phi) F.lu_valid = false;  // slow: refresh the LU
      vc.swap(vt);
      H.swap(Ht);
      std::swap(lin, lint);
      phi = phit;
      fresh = false;
    }
    stats_.t_newton += now() - tn;
    if (!converged) return false;
    // The normal forces this velocity implies; repeat until they agree.
    const Eigen::VectorXd vb = F.use_schur ? F.expand(y, vc) : F.solveB(bb - F.Abc * vc);
    out.v = vk;
    for (int i = 0; i < nb; ++i) out.v[bulk_[i]] = vb[i];
    for (int i = 0; i < nc; ++i) out.v[tang_[i]] = vc[i];
    out.q = qbase + d * out.v;
    out.a = (out.v - vbase) / d;
    const Eigen::VectorXd R = block_.pressureForce() - K_ * out.q - C_ * out.v;
    out.f_sub = M_.cwiseProduct(out.a) - R;  // on known dofs: the substrate / plate / symmetry force
    normalForces(vc);
    out.fz = fzu.cwiseMax(0.0);
    return out.v.allFinite();
  }
}
double ImplicitIntegrator::errorNorm(double h, double d, const Stage& s0, const Stage& sg,
                                     const Stage& s1) {
  Factor& F = factor(d);
  const int ndof = block_.numDofs(), nb = int(bulk_.size()), nc = int(tang_.size());
  Eigen::VectorXd rq(ndof), rv(ndof);
  for (int i = 0; i < ndof; ++i) {
    rq[i] = trbdf2::errorFromSlopes(h, s0.v[i], sg.v[i], s1.v[i]);
    rv[i] = trbdf2::errorFromSlopes(h, s0.a[i], sg.a[i], s1.a[i]);
  }
  for (int k : known_) rq[k] = rv[k] = 0;
  // Filter through (I - d J)^-1: (A - d J_F) e_v = M r_v - d K r_q on the free dofs.
  const Eigen::VectorXd rhs = M_.cwiseProduct(rv) - d * (K_ * rq);
  Eigen::VectorXd rb(nb), rc(nc);
  for (int i = 0; i < nb; ++i) rb[i] = rhs[bulk_[i]];
  for (int i = 0; i < nc; ++i) rc[i] = rhs[tang_[i]];
  Eigen::VectorXd ec, eb;
  if (F.use_schur) {  // the error's z components are zero: the contact holds
    Eigen::VectorXd r = Eigen::VectorXd::Zero(nb + nc + Eigen::Index(F.zrow.size())), y;
    r << rb, rc, Eigen::VectorXd::Zero(Eigen::Index(F.zrow.size()));
    ec = F.lu.solve(F.schur.condense(r, y).head(nc));
    eb = F.expand(y, ec);
  } else {
    ec = F.lu.solve(rc - F.Abc.transpose() * F.solveB(rb));
    eb = F.solveB(rb - F.Abc * ec);
  }
  const auto& ld = block_.loading();
  const auto& mat = block_.bulk().material();
  const double atol_v = opt_.tol * ld.V, atol_q = opt_.tol * ld.V * mat.etaT() / mat.E1();
  double err = 0;
  auto account = [&](int dof, double ev) {
    const double eq = rq[dof] + d * ev;
    err = std::max(err, std::abs(eq) / (atol_q + opt_.tol * std::abs(s1.q[dof])));
    err = std::max(err, std::abs(ev) / (atol_v + opt_.tol * std::abs(s1.v[dof])));
  };
  for (int i = 0; i < nb; ++i) account(bulk_[i], eb[i]);
  for (int i = 0; i < nc; ++i) account(tang_[i], ec[i]);
  return std::isfinite(err) ? err : INFINITY;
}

void ImplicitIntegrator::step() {
  const auto& c = block_.contact();
  while (true) {
    const double h = h_, d = trbdf2::d_over_h * h;
    Stage s0{q_, v_, a_, {}, fz_}, sg{q_, v_, a_, {}, fz_}, s1{q_, v_, a_, {}, fz_};
    bool ok = solveStage(d, q_ + d * v_, v_ + d * a_, t_ + trbdf2::gamma * h, sg);
    if (ok) {
      s1.v = sg.v;
      s1.fz = sg.fz;
      ok = solveStage(d, trbdf2::a * sg.q + trbdf2::b * q_, trbdf2::a * sg.v + trbdf2::b * v_,
                      t_ + h, s1);
    }
    const double err = ok ? errorNorm(h, d, s0, sg, s1) : INFINITY;
    if (!ok || err > 1.0) {
      ++stats_.rejected;
      h_ = quantize(ctl_.reject(h, err));
      if (h_ < opt_.dt_min) {
        std::ostringstream s;
        s << "step size fell below dt-min = " << opt_.dt_min << " at t = " << t_ << " ("
          << (ok ? "error control" : "Newton did not converge") << ")";
        diagnosis_ = s.str();
        return;
      }
      continue;
    }
    // Accept: energies by the trapezoid rule over the step, then the new state.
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
    const double visc1 = s1.v.dot(C_ * s1.v), fric1 = frictionPower(s1.v, s1.fz);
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
        q_[3 * n + 2] = 0;
        v_[3 * n + 2] = 0;  // an inelastic landing
        landed.push_back(3 * n + 2);
      }
      if (open_[i] || fz_[i] < 0) fz_[i] = 0;
    }
    if (switched) {
      ++stats_.contact_switches;
      classify();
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
