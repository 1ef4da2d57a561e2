#pragma once
// ImplicitIntegrator: TR-BDF2 (solver/time_control.hpp) for the block with the
// viscosity, the friction and the contact implicit, adaptive dt from the
// embedded error estimate and a PI controller with step rejection.
//
// Every stage solves M (v - v_base) = d R(q_base + d v, v), R = f_p - K q - C v
// + f_contact, for the stage velocity v. The plate, symmetry and closed-contact
// normal dofs are known velocities; the iteration matrix A = M + d C + d^2 K is
// constant for a given d, so it is factorized once per step size (step sizes are
// quantized to a ladder 2^(k/rungs) and the factorizations cached: FactorCache)
// with the whole contact face ordered last (FaceDofs). A stage condenses onto the
// face, solves the friction there (FaceNewton on the step size's FaceSystem: the
// face method), and expands back into the bulk: one forward and one back solve.
// The normal contact forces that scale the friction are implicit too: they are
// affine in the face unknowns (lagging them one step made the friction jump at
// every step boundary, and the error control then held dt near 0.01). A node
// whose normal force turns negative opens (its u_z joins the face unknowns) and
// closes again when it comes back to z = 0; only the face system is cut anew,
// the factorization (cached by step size) stays.
#include <Eigen/Core>
#include <Eigen/Dense>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "groove/core/plate_drive.hpp"
#include "groove/core/time_control.hpp"
#include "groove/solver/block.hpp"
#include "groove/solver/energies.hpp"
#include "groove/solver/integrator.hpp"
#include "groove/solver/relaxation.hpp"

namespace groove {

namespace detail {
class FaceDofs;
class FaceNewton;
class FactorCache;
struct CachedFactor;
}  // namespace detail

struct ImplicitOptions {
  double tol = 1e-3;      ///< relative local-error tolerance (measured: mu_M within 0.02% of explicit)
  double dt_initial = 1e-3;
  double dt_min = 1e-10;  ///< below this the run fails with a diagnosis
  double dt_max = 0;      ///< 0: L 1e-4 / V
  double t_ramp = -1;     ///< plate acceleration time; < 0: eta_t / E1
  double t_hold = 0;      ///< the plate rests this long before it starts (a dynamic relaxation)
  /// > 0: every step exactly this long, the error estimate ignored (a Newton failure
  /// fails the run): for measuring the time order, not for runs. 0: adaptive.
  double fixed_dt = 0;
  int cache = 48;         ///< factorizations kept (one per step size)
  int rungs = 2;          ///< step-size ladder 2^(k/rungs): rungs per doubling
  /// With the cache full, a stage whose rung has no factorization is solved with the
  /// cached one at most this many rungs away, by an accelerated defect correction
  /// that converges to the stage's own solution, until its iterations number
  /// reach_budget; then its rung is factorized. 0: always factorize.
  int reach = 2;
  /// Reach iterations (each a stage solve) a rung may spend between its
  /// factorizations; about one factorization's cost on coarse meshes. On fine ones,
  /// where a bought rung evicts one the cycle needs again, far more pays
  /// (implicit_reach.cpp). In the last quarter of its budget the rung's factorization
  /// is started ahead, on a second thread where the run has two.
  int reach_budget = 30;
  /// Newton stops at a full step below this x (V + max|v|); 0: tol / 1000, so that
  /// its error stays a thousandth of the local error the step controller allows.
  double newton_tol = 0;
  double refresh_ratio = 0;   ///< refresh the chord LU when the residual contracts by less (0: by cost)
  /// The sparse triangular solves with a single-precision copy of the factor (each
  /// stage solves for a correction to its guess, so they lose nothing measurable).
  bool single_solves = true;
  /// The contact-face method: dense (chord Newton on a dense LU, refreshed when it
  /// stops paying), krylov (Newton with GMRES on the exact Jacobian, the dense LU
  /// its preconditioner, refreshed when GMRES stalls), hodlr (S and the chord LU in
  /// hierarchical low-rank form: a refresh n^1.9 against n^3, storage n^1.55
  /// against n^2), or auto: hodlr from 4,000 face unknowns (z-graded H/32), dense
  /// below (krylov's memory-bound products cost more than the refreshes it saves).
  std::string face_solver = "auto";
  /// hodlr: the compression's 2-norm tolerance per block, relative to the largest
  /// diagonal entry of S (|S - S~|_2 <= (levels - 1) face_tol max S_ii).
  double face_tol = 1e-9;
  double memory_limit_mb = 0;  ///< what the run may hold; 0: 85% of what the machine has free
  void validate() const;
};

/// What the implicit integrator will hold, planned before its first step from the
/// symbolic analysis of its factorization: the factor cache is cut to fit the
/// limit, and a run that cannot fit two factorizations is refused.
struct MemoryPlan {
  double base_mb = 0;       ///< the process when the integrator starts (mesh, model, vectors)
  double factor_mb = 0;     ///< one cached factorization with its face system
  double transient_mb = 0;  ///< what a factorization needs while it runs
  double limit_mb = 0;      ///< --memory-limit, or the process plus 85% of what is free
  int cache = 0;            ///< factorizations it keeps: the option's, or fewer to fit
  int cache_asked = 0;      ///< the option's
  double estimateMB() const { return base_mb + cache * factor_mb + transient_mb; }
};

struct ImplicitStats {
  long accepted = 0, rejected = 0, newton_iterations = 0, factorizations = 0, lu = 0;
  long contact_switches = 0;
  long stages = 0;  ///< face Newton solves (each pass of a reached stage counts)
  long krylov_iterations = 0;  ///< GMRES iterations of the krylov face method
  long reached_stages = 0;     ///< stages solved with another rung's factorization
  long reach_iterations = 0;   ///< their defect-correction iterations (each one stage solve)
  long reach_fallbacks = 0;    ///< reaches that did not converge (the rung was factorized)
  long solves = 0;  ///< forward + back solve pairs with a cached factor (stages, error estimates)
  long factorizations_ahead = 0;  ///< of the factorizations, those made ahead of their use
  /// Wall seconds by phase (t_newton includes t_lu). t_factor counts every
  /// factorization, also one made on a second thread while the run went on.
  double t_factor = 0, t_lu = 0, t_newton = 0;
  /// Wall seconds the run spent on factorizations made ahead: waiting for them, or
  /// making them when it has one thread.
  double t_factor_wait = 0;
  double t_solve = 0;  ///< wall seconds in the solves
  double t_step = 0;   ///< wall seconds in step(), rejected tries included
};

class ImplicitIntegrator : public Integrator {
 public:
  ImplicitIntegrator(const BlockModel& block, const RelaxationResult& relaxed, ImplicitOptions opt);
  ~ImplicitIntegrator() override;

  void step() override;  ///< one accepted step (rejected tries inside)
  double t() const override { return t_; }
  long steps() const override { return stats_.accepted; }
  double lastDt() const override { return h_last_; }
  Sample observe() const override;
  Energies energies() const override;
  std::string diagnose() const override { return diagnosis_; }
  bool failed() const override { return !diagnosis_.empty(); }
  const Eigen::VectorXd& u() const override { return q_; }
  const Eigen::VectorXd& v() const override { return v_; }
  const Eigen::VectorXd& a() const override { return a_; }
  const Eigen::VectorXd& contactNormalForce() const override { return fz_; }
  const Eigen::MatrixX2d& contactFriction() const override { return ft_; }
  const ImplicitStats& stats() const { return stats_; }
  const MemoryPlan& memoryPlan() const { return memory_; }
  /// The face method that runs (auto resolved).
  const std::string& faceSolver() const { return opt_.face_solver; }
  void save(StateArchive& a) const override;
  /// The cached factorizations are rebuilt (the same rungs), their LUs dropped.
  void load(const StateArchive& a) override;
  /// Every 100 steps the chord Newton's LUs are dropped (an LU refresh per rung in
  /// use: under 1% of the run time).
  long boundarySteps() const override { return 100; }
  void checkpointBoundary() override;

 private:
  struct Stage {
    Eigen::VectorXd q, v, a, f_sub;  // f_sub: substrate/plate reaction forces on known dofs
    Eigen::VectorXd fz;              // normal contact force per contact node (implicit)
    Eigen::VectorXd Kq, Kv, Cv;      // K q, K v, C v: carried from stage to stage
  };
  int rungOf(double d) const;
  /// The factorization of A(d) and its face system (made if missing).
  detail::CachedFactor& factor(double d);
  /// One stage at d: with its rung's factorization, or reached from a neighbour's
  /// (implicit_reach.cpp). out.v (with out.Kv, out.Cv) is the guess; Kqbase = K qbase.
  bool stage(double d, const Eigen::VectorXd& qbase, const Eigen::VectorXd& vbase,
             const Eigen::VectorXd& Kqbase, double ts, Stage& out);
  /// One solve of the stage equations at d (its residual, known dofs and forces)
  /// with the factorization F: exact when F is A(d)'s, else one defect correction.
  bool solveStage(detail::CachedFactor& F, double d, const Eigen::VectorXd& qbase,
                  const Eigen::VectorXd& vbase, const Eigen::VectorXd& Kqbase, double ts, Stage& out);
  enum class Reach { Converged, Stalled };
  Reach reachStage(detail::CachedFactor& F, int rung, double d, const Eigen::VectorXd& qbase,
                   const Eigen::VectorXd& vbase, const Eigen::VectorXd& Kqbase, double ts, Stage& out);
  long reachSpent(int rung) const;  // passes since the rung was last factorized
  /// The cached rung nearest to `rung` within opt_.reach (below first), or null.
  detail::CachedFactor* reachFrom(int rung);
  void products(const Eigen::VectorXd& x, Eigen::VectorXd& Kx, Eigen::VectorXd& Cx) const;
  void reactions(Stage& s) const;  // s.f_sub from s.q, s.v, s.a
  double errorNorm(double h, double d, const Stage& sg, const Stage& s1);  // s0: the members
  double quantize(double h) const;
  /// After an accepted step: nodes open where the substrate would pull and close
  /// on their return to z = 0; returns the u_z dofs that landed.
  std::vector<int> switchContacts();
  double accountEnergies(double h, const Stage& s1);  // returns F_T at the step's end
  std::string stepSizeFailure(bool newton_failed) const;
  void planMemory();  // memory_, and opt_.cache cut to fit; throws ParameterError

  const BlockModel& block_;
  ImplicitOptions opt_;
  PlateDrive drive_;
  fem::SparseMatrix K_, C_;
  Eigen::VectorXd M_;
  std::vector<Gap> gap_;  // per contact node
  std::unique_ptr<detail::FaceDofs> dofs_;
  std::unique_ptr<detail::FactorCache> cache_;
  std::unique_ptr<detail::FaceNewton> newton_;
  StepController ctl_;
  double t_ = 0, h_ = 0, h_last_ = 0, h_ref_ = 0;
  Eigen::VectorXd q_, v_, a_, fz_;
  Eigen::VectorXd plate_u0_;  // the plate dofs' relaxed u_y: the plate moves them by U
  // K q_, K v_, C v_, updated with each step from the stages' products (two sparse
  // products a step instead of six); saved in checkpoints, so a resume is exact.
  Eigen::VectorXd Kq_, Kv_, Cv_;
  bool same_pattern_ = false;  // K and C share their sparsity pattern (one pass for both)
  Eigen::MatrixX2d ft_;
  Eigen::VectorXd theta_;  // the friction law's state per contact node (fixed over a step)
  double FT_ = 0;
  Energies e_;
  double visc_power_ = 0, fric_power_ = 0;  // v C v and friction power at t_n (v = 0 at start)
  ImplicitStats stats_;
  MemoryPlan memory_;
  std::string diagnosis_;
  int worst_dof_ = -1;  // where the last rejected step was worst, for the diagnosis
  detail::CachedFactor* stage_factor_ = nullptr;  // the last stage's (its error filter's too)
  std::map<int, long> reach_spent_;  // per rung not cached: reach iterations since it was last factorized
};

}  // namespace groove
