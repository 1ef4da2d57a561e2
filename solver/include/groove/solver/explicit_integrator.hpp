#pragma once
// ExplicitIntegrator: the reference scheme, central differences with the lumped
// mass (velocities at half steps), the viscosity lagged half a step, and the
// contact enforced kinematically:
//   v* = v^{n-1/2} + dt M^-1 (f_p - K u^n - C v^{n-1/2})
//   plate y dofs: v = dU/dt (the reaction is F_T); symmetry x dofs: v = 0;
//   contact z: u_z^{n+1} = 0 while the node would penetrate (the reaction is p A),
//   contact x, y: m (v - v*)/dt = -mu(|v|) p A v/|v|, solved node by node
//   (FrictionLaw::solveNode; in closed form for the paper's law): the friction is
//   implicit in the node's own velocity, which removes the v_e regularisation from
//   the stability limit but keeps the scheme explicit in the bulk.
//   u^{n+1} = u^n + dt v^{n+1/2}.
// The stable dt comes from the mesh (Gershgorin bounds of M^-1 K and M^-1 C) and
// from the friction: the node-local problem has one solution only while
// m / dt > p A times the law's weakening slope ((mu_S - mu_K) / v_c for the paper's).
#include <Eigen/Core>
#include <vector>
#include <string>

#include "groove/core/plate_drive.hpp"
#include "groove/core/stick_slip.hpp"
#include "groove/solver/block.hpp"
#include "groove/solver/energies.hpp"
#include "groove/solver/integrator.hpp"
#include "groove/solver/relaxation.hpp"

namespace groove {

struct StableStep {
  double omega_max = 0;  ///< Gershgorin bound of sqrt(max eig M^-1 K)
  double damping = 0;    ///< Gershgorin bound of max eig M^-1 C
  double bulk = 0;       ///< (sqrt(c^2 + 4 w^2) - c) / w^2
  double friction = 0;   ///< min m / (p A weakening slope), infinite without weakening
  double dt = 0;         ///< safety * min(bulk, friction)
};

struct ExplicitOptions {
  double safety = 0.9;
  double dt = 0;          ///< 0: the stable step
  double t_ramp = -1;     ///< plate acceleration time; < 0: eta_t / E1
  double t_hold = 0;      ///< the plate rests this long before it starts (a dynamic relaxation)
  bool energies = true;   ///< integrate the energy flows (one more element pass a step)
};

class ExplicitIntegrator : public Integrator {
 public:
  ExplicitIntegrator(const BlockModel& block, const RelaxationResult& relaxed,
                     ExplicitOptions opt);

  static StableStep stableStep(const BlockModel& block, const Eigen::VectorXd& f_z,
                               double safety);
  const StableStep& stable() const { return stable_; }
  double dt() const { return dt_; }

  /// Advances one step of dt.
  void step() override;

  double t() const override { return t_; }
  long steps() const override { return steps_; }
  double lastDt() const override { return dt_; }
  /// U, F_T/F_N, S~ and v_max of the last step (velocities at the half step).
  Sample observe() const override;
  /// Energies up to the last step; the elastic energy is evaluated now.
  Energies energies() const override;
  const Eigen::VectorXd& u() const override { return u_; }
  const Eigen::VectorXd& v() const override { return v_; }
  const Eigen::VectorXd& a() const override { return a_; }
  /// Normal force and friction force (on the block) per contact node, last step.
  const Eigen::VectorXd& contactNormalForce() const override { return fz_; }
  const Eigen::MatrixX2d& contactFriction() const override { return ft_; }
  /// Empty while every state value is finite; else which quantity, where, when.
  std::string diagnose() const override;
  void save(StateArchive& a) const override;
  void load(const StateArchive& a) override;

 private:
  const BlockModel& block_;
  ExplicitOptions opt_;
  StableStep stable_;
  PlateDrive drive_;
  double dt_, t_ = 0;
  long steps_ = 0;
  Eigen::VectorXd u_, v_, a_, f_el_, f_v_, vstar_, fz_, zero_;
  std::vector<double> plate_u0_;  // each plate node's relaxed u_y: the plate moves it by U
  Eigen::MatrixX2d ft_;
  Eigen::VectorXd theta_;  // the friction law's state per contact node
  double FT_ = 0;  // plate force of the last step (model, not whole block)
  Energies e_;
};

}  // namespace groove
