#pragma once
// FaceNewton (private to solver/src): the friction solve of one implicit stage on
// the contact face, S x - d F(x) = g with f_z = f_z0 + G_z x / d (face_system.hpp),
// by a semismooth chord Newton with a line search: the Newton matrix's
// factorization is kept across iterations, stages and steps, and refreshed when
// it stops paying (a failed line search, or a contraction too slow for the
// iterations still to go). For a piecewise linear law (velocity_weakening_law.hpp),
// with a fresh factorization and the right branches one iteration is exact, and in
// sticking phases one factorization serves many steps.
#include <Eigen/Core>

#include "face_system.hpp"
#include "groove/core/friction_law.hpp"
#include "groove/solver/implicit_integrator.hpp"

namespace groove::detail {

struct FaceNewtonOptions {
  double tol;            ///< converged at a full step below tol (V + max|x|)
  double refresh_ratio;  ///< chord: refresh when the residual contracts by less (0: by cost)
  double V;              ///< the driving speed, the velocity scale
  /// false: chord steps with the last factorization. true: Newton steps with the
  /// exact Jacobian by GMRES, the last factorization its preconditioner, refreshed
  /// only when GMRES does not reach krylov_rtol within about as many iterations as
  /// a refresh costs: n / 30, at least 20 (measured at n = 1170: a refresh, blocked
  /// and in float, costs 36 iterations, which are matrix-vector products).
  bool krylov = false;
  double krylov_rtol = 1e-4;
};

class FaceNewton {
 public:
  /// `theta`: the contact nodes' friction state (law.stateSize() per node), held by
  /// the integrator and fixed over a step.
  FaceNewton(const FaceDofs& dofs, const FrictionLaw& law, const Eigen::VectorXd& theta, FaceNewtonOptions opt,
             ImplicitStats& stats)
      : dofs_(dofs), law_(law), theta_(theta), opt_(opt), stats_(stats) {}

  /// Solves for x from the guess in x; false when it does not converge (then
  /// worst() is the unknown whose balance is worst, or -1).
  bool solve(FaceSystem& sys, double d, const Eigen::VectorXd& g, const Eigen::VectorXd& fz0,
             Eigen::VectorXd& x);
  /// (Newton matrix)^-1 r at the last solution, for the step's error filter: the last
  /// factorization (chord), or GMRES on the exact Jacobian there (krylov).
  Eigen::VectorXd applyInverse(const FaceSystem& sys, double d, const Eigen::VectorXd& r);
  /// The normal forces at the last solution, clipped at 0 (open nodes: 0).
  const Eigen::VectorXd& normalForces() const { return fz_; }
  int worst() const { return worst_; }

 private:
  void normalForces(const FaceSystem& sys, double d, const Eigen::VectorXd& x);
  double residual(const FaceSystem& sys, double d, const Eigen::VectorXd& x, Eigen::VectorXd& res,
                  FrictionLinearization& lin);
  bool slowChord(double ratio2, double togo, double refresh_cost) const;
  bool krylovStep(const FaceSystem& sys, double d, const FrictionLinearization& lin,
                  const Eigen::VectorXd& res, Eigen::VectorXd& dx);

  const FaceDofs& dofs_;
  const FrictionLaw& law_;
  const Eigen::VectorXd& theta_;
  FaceNewtonOptions opt_;
  ImplicitStats& stats_;
  const Eigen::VectorXd* g_ = nullptr;    // this stage's right-hand side
  const Eigen::VectorXd* fz0_ = nullptr;  // and the normal forces at x = 0
  Eigen::VectorXd fz_;
  FrictionLinearization lin_;  // at the last solution
  int worst_ = -1;
};

}  // namespace groove::detail
