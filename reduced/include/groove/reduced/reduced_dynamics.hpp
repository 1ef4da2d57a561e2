#pragma once
// ReducedDynamics: the 1D dynamic reduced model, paper eq. (eom_ldl_continuum)
// divided by (1 - kappa):
//   rho q_tt = E1 q_yy + eta_t q_t,yy - mu(q_t) P_ext / ((1 - kappa) alpha H),
//   q(0, t) = U = V t,   q_y(L, t) = 0,
// with the regularised friction law (eq. mu_v). Linear elements with lumped
// mass; TR-BDF2 in time with a semismooth Newton (line search) on the friction
// and an embedded error estimate driving a PI controller (or a fixed dt). It
// feeds the generic StickSlipAnalysis, and its samples the run file of DESIGN.md.
#include <Eigen/Core>
#include <functional>
#include <string>

#include "groove/core/plate_drive.hpp"
#include "groove/core/stick_slip.hpp"
#include "groove/core/velocity_weakening_law.hpp"
#include "groove/reduced/reduced_model.hpp"

namespace groove {

struct ReducedDynamicsOptions {
  int elements = 200;
  enum class Start { Rest, PostSlip } start = Start::PostSlip;  ///< q = 0, or q = q_0
  double t_ramp = -1;   ///< plate acceleration time; < 0: eta_t / E1 (one retardation time)
  double tol = 1e-4;     ///< relative local-error tolerance of the adaptive control
  double dt = 0;         ///< fixed step; 0 selects adaptive stepping
  double dt_max = 0;     ///< 0: L * 1e-4 / V
  double dt_min = 1e-9;  ///< below this an adaptive run fails with a diagnosis
  double u_max = 0;      ///< 0: no bound
  int cycles = 5;        ///< stop after this many bulk slips (0: no bound)
  bool stop_when_periodic = false;
  long max_steps = 10'000'000;
  StickSlipOptions analysis{};  ///< v_rapid 0 means 5 V
  void validate() const;
};

struct ReducedDynamicsResult {
  long steps = 0, rejected = 0, newton_iterations = 0;
  double wall_s = 0;
  bool finished = false;   ///< reached a stop criterion (not max_steps)
  std::string stop_reason;
};

class ReducedDynamics {
 public:
  ReducedDynamics(const ReducedModel& model, ReducedDynamicsOptions opt);

  /// Runs to a stop criterion; every accepted step goes to the analysis and, with
  /// its step size, to `record` (optional: a run file's addSample, say). `progress`
  /// (optional) is called after each accepted step.
  ReducedDynamicsResult run(const std::function<void(const Sample&, double dt)>& record = {},
                            const std::function<void(const Sample&, const StickSlipAnalysis&)>&
                                progress = {});

  const StickSlipAnalysis& analysis() const { return analysis_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& v() const { return v_; }
  const Eigen::VectorXd& y() const { return y_; }
  double t() const { return t_; }
  /// The observables of the current state.
  Sample observe() const;

 private:
  struct Stage {
    Eigen::VectorXd q, v, a;  // a: acceleration (R / m)
  };
  bool solveStage(double d, const Eigen::VectorXd& qbase, const Eigen::VectorXd& vbase,
                  double t_stage, Stage& out, int& iterations) const;
  Eigen::VectorXd force(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const;  // R
  double plateReaction(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const;
  double errorNorm(double h, double d, const Stage& s0, const Stage& sg, const Stage& s1) const;

  ReducedModel model_;
  ReducedDynamicsOptions opt_;
  VelocityWeakeningLaw law_;
  PlateDrive drive_;
  StickSlipAnalysis analysis_;
  int n_;                    // nodes
  double he_, ke_, ce_, f0_;  // element length, E1/he, eta_t/he, friction scale
  Eigen::VectorXd y_, w_, m_;  // node positions, tributary lengths, lumped masses
  Eigen::VectorXd q_, v_, a_;
  double t_ = 0;
};

}  // namespace groove
