#pragma once
// The closed loop that verifies a reduced-model design with the FEM and corrects
// for their discrepancy. The FEM mu_M of the design family is modelled as an
// affine function of the reduced model's mu_M, mu_fem = a + b mu_red, through the
// FEM points nearest the target on either side of it (a secant); the next design is the reduced-model optimum for the
// target that this model maps onto the requested one, limited to a trust region
// of +-max_step in mu_red. The loop goes in rounds of independent runs, so that
// they can run side by side:
//   round 1   the designs for the target lowered by each of first_offsets: the
//             FEM mu_M has sat 0.007-0.062 above the reduced model's (alpha = 0.2)
//             at every design measured, so the pair brackets the corrected target
//             and the first correction interpolates a slope instead of assuming one;
//   round k   the corrected proposal.
// Each proposal's error-bar run (the design on the error mesh) goes with it and is
// kept only if the proposal lands in the band; the evaluator decides when it starts
// (beside a corrected proposal on an idle thread, after the proposals of round 1),
// so that it costs nothing where the proposal misses. The loop stops when a FEM
// mu_M is within tol of the target, or after max_evaluations proposals with the
// best design found; what it finds depends only on the FEM values, not on how
// many runs went side by side.
#include <functional>
#include <string>
#include <vector>

#include "groove/optimize/design_search.hpp"

namespace groove {

struct FemPoint {
  GrooveDesign design;
  double mu_red = NAN;    ///< reduced-model mu_M of the design (the calibrated alpha)
  double mu_fem = NAN;    ///< FEM mu_M (NaN when the run did not reach a bulk slip)
  double mu_error = NAN;  ///< its discretisation error estimate (NaN: none)
  double mu_second = NAN; ///< the error mesh's mu_M behind mu_error
  bool periodic = false;  ///< the run reached periodic stick-slip (else mu_M is a mean of the last cycles)
  std::string run_file, status;
  std::string error_run_file;  ///< the error mesh's run file
};

/// How the loop reaches the FEM (the design layer never includes the solver).
struct FemEvaluator {
  /// One round: the FEM value of each design, the runs side by side. With error
  /// bars, each design's error-mesh run goes with it and is kept (mu_error set) only
  /// where keep(mu_fem) holds; it is not run, or stopped, where it does not.
  std::function<std::vector<FemPoint>(const std::vector<GrooveDesign>&, const std::function<bool(double)>& keep)>
      evaluate;
  /// The error bar of a point evaluated without one (sets mu_error). Empty: none.
  std::function<void(FemPoint&)> errorBar;
};

struct VerifyOptions {
  double tol = 0.005;       ///< |mu_fem - target| accepted
  int max_evaluations = 5;  ///< FEM proposals at most (error-bar runs not counted)
  double max_step = 0.06;   ///< trust region on the corrected reduced target
  /// Round 1: the designs for the target lowered by these (the midpoint and the top of
  /// the offsets measured; a single 0 starts from the reduced model's own design).
  std::vector<double> first_offsets{0.03, 0.06};
  void validate() const;
};

struct VerifyResult {
  DesignResult design;          ///< the best design found (closest FEM mu_M)
  FemPoint fem;                 ///< its FEM evaluation (with its error bar when one was asked for)
  std::vector<FemPoint> history;
  int rounds = 0;               ///< rounds of side-by-side runs
  bool converged = false;
  std::string message;
};

VerifyResult verifyDesign(const DesignProblem& p, const FemEvaluator& fem, const VerifyOptions& o);

/// The affine model mu_fem = a + b mu_red through the nearest finite points on either
/// side of the target, or the two nearest where all lie on one side (a secant; b
/// clamped to [0.2, 5]; b = 1, a pure shift, for a single point).
std::pair<double, double> fitDiscrepancy(const std::vector<FemPoint>& points, double target);

}  // namespace groove
