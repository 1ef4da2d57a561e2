#include "groove/solver/explicit_integrator.hpp"

#include "groove/core/state_archive.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "groove/core/parameter.hpp"
#include "groove/solver/contact.hpp"

namespace groove {

void ExplicitIntegrator::save(StateArchive& a) const {
  a.put("kind", std::string("explicit"));
  a.put("explicit.t", t_);
  a.put("explicit.dt", dt_);
  a.put("explicit.steps", (long long)steps_);
  a.put("explicit.FT", FT_);
  a.put("explicit.u", u_);
  a.put("explicit.v", v_);
  a.put("explicit.a", a_);
  a.put("explicit.fz", fz_);
  a.putMatrix("explicit.ft", ft_);
  if (theta_.size() > 0) a.put("explicit.theta", theta_);
  e_.save(a, "explicit.energy.");
}

void ExplicitIntegrator::load(const StateArchive& a) {
  if (a.text("kind") != "explicit")
    throw std::runtime_error("checkpoint: written by the " + a.text("kind") + " integrator");
  if (a.real("explicit.dt") != dt_)
    throw std::runtime_error("checkpoint: the explicit step differs from this run's");
  t_ = a.real("explicit.t");
  steps_ = long(a.integer("explicit.steps"));
  FT_ = a.real("explicit.FT");
  u_ = a.vector("explicit.u", u_.size());
  v_ = a.vector("explicit.v", v_.size());
  a_ = a.vector("explicit.a", a_.size());
  fz_ = a.vector("explicit.fz", fz_.size());
  a.getMatrix("explicit.ft", ft_);
  if (theta_.size() > 0) theta_ = a.vector("explicit.theta", theta_.size());
  e_.load(a, "explicit.energy.");
}

StableStep ExplicitIntegrator::stableStep(const BlockModel& block, const Eigen::VectorXd& f_z,
                                          double safety) {
  StableStep s;
  const auto& m = block.mass();
  auto gershgorin = [&](const fem::SparseMatrix& A) {
    Eigen::VectorXd row = Eigen::VectorXd::Zero(A.rows());
    for (int c = 0; c < A.outerSize(); ++c)
      for (fem::SparseMatrix::InnerIterator it(A, c); it; ++it) row[it.row()] += std::abs(it.value());
    return row.cwiseQuotient(m).maxCoeff();
  };
  const double w2 = gershgorin(block.bulk().stiffness());
  s.damping = gershgorin(block.bulk().viscosity());
  s.omega_max = std::sqrt(w2);
  s.bulk = (std::sqrt(s.damping * s.damping + 4.0 * w2) - s.damping) / w2;
  // The node solve is unique while dt f_z / m times the law's weakening slope stays below 1.
  const double slope = block.law().weakeningSlope();
  s.friction = std::numeric_limits<double>::infinity();
  for (int i = 0; i < f_z.size(); ++i)
    if (f_z[i] > 0 && slope > 0)
      s.friction = std::min(s.friction, m[3 * block.contact().nodes[i]] / (slope * f_z[i]));
  s.dt = safety * std::min(s.bulk, s.friction);
  return s;
}

ExplicitIntegrator::ExplicitIntegrator(const BlockModel& block, const RelaxationResult& relaxed,
                                       ExplicitOptions opt)
    : block_(block), opt_(opt) {
  require("safety", opt_.safety, Range{0.0, 1.0, true, false});
  require("dt", opt_.dt, nonNegative());
  stable_ = stableStep(block, relaxed.f_z, opt_.safety);
  dt_ = opt_.dt > 0 ? opt_.dt : stable_.dt;
  const auto& mat = block.bulk().material();
  drive_ = PlateDrive{block.loading().V, opt_.t_ramp < 0 ? mat.etaT() / mat.E1() : opt_.t_ramp, opt_.t_hold};
  u_ = relaxed.u;
  for (int n : block.plateNodes()) plate_u0_.push_back(relaxed.u[3 * n + 1]);  // 0 when held
  v_ = Eigen::VectorXd::Zero(block.numDofs());
  a_ = v_;
  zero_ = v_;
  fz_ = relaxed.f_z;
  ft_ = relaxed.f_t;
  theta_ = block.law().initialStates(int(block.contact().nodes.size()));
  e_.elastic = block.elasticEnergy(u_);
  e_.initial = e_.elastic;
}

void ExplicitIntegrator::step() {
  const auto& m = block_.mass();
  const auto& fp = block_.pressureForce();
  const double dt = dt_;
  // 1. Predictor from the bulk forces (viscosity at the old half step).
  if (opt_.energies) {
    block_.bulk().internalForce(u_, zero_, f_el_);
    block_.bulk().internalForce(zero_, v_, f_v_);
    f_el_ += f_v_;
  } else {
    block_.bulk().internalForce(u_, v_, f_el_);
  }
  vstar_ = v_ + dt * (fp - f_el_).cwiseQuotient(m);
  a_ = v_;  // old half-step velocity, turned into the acceleration below
  Eigen::VectorXd& v = v_;
  v = vstar_;
  // 2. Kinematic constraints.
  for (int n : block_.symmetryNodes()) v[3 * n] = 0.0;
  const double U1 = drive_.displacement(t_ + dt);
  double FT = 0, plate_power = 0;
  for (std::size_t i = 0; i < block_.plateNodes().size(); ++i) {
    const int d = 3 * block_.plateNodes()[i] + 1;
    v[d] = (plate_u0_[i] + U1 - u_[d]) / dt;
    const double R = m[d] * (v[d] - vstar_[d]) / dt;
    FT += R;
    plate_power += R * v[d];
  }
  const auto& c = block_.contact();
  const auto& law = block_.law();
  double friction_power = 0, contact_power = 0;
  const bool opens = block_.contactOpens();
  for (std::size_t i = 0; i < c.nodes.size(); ++i) {
    const int n = c.nodes[i];
    const double mi = m[3 * n];
    // normal: no penetration of z = 0; tangential: friction implicit in the node's velocity
    const NormalContact nc = opens ? normalContact(u_[3 * n + 2], v[3 * n + 2], dt, mi)
                                   : heldContact(u_[3 * n + 2], v[3 * n + 2], dt, mi);
    v[3 * n + 2] = nc.v_z;
    const double fz = std::max(nc.f_z, 0.0);  // (bilateral: a node in tension carries no friction)
    fz_[i] = fz;
    contact_power += nc.f_z * v[3 * n + 2];
    const Eigen::Vector2d vs(v[3 * n], v[3 * n + 1]);
    const double s_star = vs.norm();
    const double s = law.solveNode(s_star, dt * fz / mi, law.nodeState(theta_, int(i)));
    const Eigen::Vector2d vt = s_star > 0 ? Eigen::Vector2d(vs * (s / s_star)) : vs;
    const Eigen::Vector2d F = mi * (vt - vs) / dt;  // friction force on the block
    ft_.row(i) = F.transpose();
    v[3 * n] = vt[0];
    v[3 * n + 1] = vt[1];
    friction_power -= F.dot(vt);
    if (law.stateSize() > 0) law.evolve(law.nodeState(theta_, int(i)), s, dt);
  }
  // 3. Update and account.
  const double r = block_.reportFactor();
  if (opt_.energies) {
    e_.viscous += r * dt * v.dot(f_v_);
    e_.plate_work += r * dt * plate_power;
    e_.pressure_work += r * dt * fp.dot(v);
    e_.contact_work += r * dt * contact_power;
    e_.friction += r * dt * friction_power;
  }
  a_ = (v - a_) / dt;
  u_ += dt * v;
  for (std::size_t i = 0; i < block_.plateNodes().size(); ++i)  // exactly U(t), not a sum of steps
    u_[3 * block_.plateNodes()[i] + 1] = plate_u0_[i] + U1;
  t_ += dt;
  ++steps_;
  FT_ = FT;
}

Sample ExplicitIntegrator::observe() const {
  return block_.observe(t_, drive_.displacement(t_), FT_, v_);
}

Energies ExplicitIntegrator::energies() const {
  Energies e = e_;
  e.elastic = block_.elasticEnergy(u_);
  e.kinetic = block_.kineticEnergy(v_);
  return e;
}

std::string ExplicitIntegrator::diagnose() const {
  for (int d = 0; d < u_.size(); ++d) {
    if (std::isfinite(u_[d]) && std::isfinite(v_[d])) continue;
    const int n = d / 3;
    std::ostringstream s;
    s << (std::isfinite(u_[d]) ? "velocity" : "displacement") << " component " << "xyz"[d % 3]
      << " of node " << n << " at (" << block_.mesh().nodes(n, 0) << ", "
      << block_.mesh().nodes(n, 1) << ", " << block_.mesh().nodes(n, 2) << ") is "
      << (std::isfinite(u_[d]) ? v_[d] : u_[d]) << " at step " << steps_ << ", t = " << t_;
    return s.str();
  }
  return "";
}

}  // namespace groove
