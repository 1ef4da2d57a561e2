#pragma once
// The closed loop that verifies a reduced-model design with the FEM and corrects
// for their discrepancy. The FEM mu_M of the design family is modelled as an
// affine function of the reduced model's mu_M, mu_fem = a + b mu_red, fitted to
// the FEM points so far (b = 1 while there is one point: a pure shift); the next
// design is the reduced-model optimum for the target that this model maps onto
// the requested one, limited to a trust region of +-max_step in mu_red. The
// loop stops when the FEM mu_M is within tol of the target (counting its error
// bar), or after max_evaluations with the best design found.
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
  bool periodic = false;  ///< the run reached periodic stick-slip (else mu_M is a mean of the last cycles)
  std::string run_file, status;
};

using FemEvaluator = std::function<FemPoint(const GrooveDesign&)>;

struct VerifyOptions {
  double tol = 0.005;       ///< |mu_fem - target| accepted
  int max_evaluations = 5;  ///< FEM runs at most
  double max_step = 0.06;   ///< trust region on the corrected reduced target
  void validate() const;
};

struct VerifyResult {
  DesignResult design;          ///< the best design found (closest FEM mu_M)
  FemPoint fem;                 ///< its FEM evaluation
  std::vector<FemPoint> history;
  bool converged = false;
  std::string message;
};

VerifyResult verifyDesign(const DesignProblem& p, const FemEvaluator& fem, const VerifyOptions& o);

}  // namespace groove
