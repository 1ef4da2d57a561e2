#pragma once
// The design search: groove width l_g, depth d and pillar count n_x for a target
// mu_M under manufacturing constraints, on the reduced model with a calibrated
// alpha. The reduced model depends on the design only through
// kappa = phi min(d / (alpha H), 1) with phi = n_x l_g / W, so a whole family of
// designs meets the target; a secondary objective picks one:
//   contact   keep the most contact area 1 - phi (default): the deepest-acting
//             groove d >= alpha H, the shallowest such;
//   shallow   the shallowest groove;
//   robust    the smallest worst-case change of mu_M under the manufacturing
//             tolerances dl_g, dd (first-order, |dmu/dl_g| dl_g + |dmu/dd| dd);
//   pillars   the fewest pillars, then the most contact area.
// n_x is enumerated over its range (a tie within round-off goes to the fewest
// pillars) and the continuous problem solved inside
// (NLopt COBYLA with the target as an equality constraint, then polished by
// bisection on one variable so that the target holds to 1e-12).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "groove/reduced/reduced_model.hpp"

namespace groove {

struct DesignBounds {
  int nx_min = 1, nx_max = 6;
  double min_pillar = 0.1;   ///< smallest pillar width W/n_x - l_g
  double min_groove = 0.02;  ///< smallest groove width l_g
  double min_depth = 0.05;   ///< shallowest groove
  double max_depth = 0.9;    ///< deepest groove (< H)
  double tol_lg = 0.005;     ///< manufacturing tolerance on l_g (robust objective)
  double tol_d = 0.01;       ///< manufacturing tolerance on d (robust objective)
  void validate(const GrooveDesign& block) const;
};

enum class Secondary { Contact, Shallow, Robust, Pillars };
Secondary parseSecondary(const std::string& name);  ///< throws ParameterError("objective")
const char* toString(Secondary s);

struct DesignProblem {
  Material material;
  Friction friction;
  Loading loading;
  GrooveDesign block;  ///< L, W, H (phi, depth, nx ignored)
  double alpha = 0.2;
  double target = 0.22;
  double tol = 1e-6;  ///< |mu_M - target| allowed for the reduced model
  DesignBounds bounds;
  Secondary objective = Secondary::Contact;
};

struct DesignResult {
  GrooveDesign design;
  double kappa = 0, mu_M = 0;
  double objective = 0;     ///< value of the secondary objective (smaller is better)
  double sensitivity = 0;   ///< first-order worst-case |d mu_M| under the tolerances
  int evaluations = 0;      ///< reduced-model evaluations
};

/// The value of the secondary objective for a design (smaller is better).
double secondaryObjective(const DesignProblem& p, const GrooveDesign& g);
double sensitivity(const DesignProblem& p, const GrooveDesign& g);
double reducedMuM(const DesignProblem& p, const GrooveDesign& g);

/// mu_M reachable within the bounds: [lowest, highest] over every feasible design.
std::pair<double, double> reachable(const DesignProblem& p);

/// The best design for the target; throws ParameterError("target-mu", ...) with
/// the reachable range when no feasible design meets it.
DesignResult optimizeDesign(const DesignProblem& p);

}  // namespace groove
