#include "groove/optimize/design_search.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>

#include "groove/core/parameter.hpp"
#include "groove/optimize/target.hpp"

namespace groove {

void DesignBounds::validate(const GrooveDesign& b) const {
  require("nx-min", nx_min >= 1 && nx_min <= 64, "must be in [1, 64]");
  require("nx-max", nx_max >= nx_min && nx_max <= 64, "must be in [nx-min, 64]");
  require("min-pillar", min_pillar, openInterval(0.0, b.W));
  require("min-groove", min_groove, openInterval(0.0, b.W));
  require("min-depth", min_depth, openInterval(0.0, b.H));
  require("max-depth", max_depth, Range{min_depth, b.H, true, true});
  // A tolerance is a fraction of the feature it applies to.
  require("tol-lg", tol_lg, Range{0.0, b.W / nx_max, false, true});
  require("tol-d", tol_d, Range{0.0, b.H, false, true});
  require("min-groove", min_groove + min_pillar < b.W / nx_min,
          "min-groove + min-pillar must fit in W / nx-min");
}

Secondary parseSecondary(const std::string& s) {
  if (s == "contact") return Secondary::Contact;
  if (s == "shallow") return Secondary::Shallow;
  if (s == "robust") return Secondary::Robust;
  if (s == "pillars") return Secondary::Pillars;
  throw ParameterError("objective", "parameter 'objective' = '" + s +
                                        "'; allowed: contact, shallow, robust, pillars");
}

const char* toString(Secondary s) {
  switch (s) {
    case Secondary::Contact: return "contact";
    case Secondary::Shallow: return "shallow";
    case Secondary::Robust: return "robust";
    case Secondary::Pillars: return "pillars";
  }
  return "?";
}

double reducedMuM(const DesignProblem& p, const GrooveDesign& g) {
  return ReducedModel(p.material, p.friction, p.loading, g, p.alpha).muM();
}

namespace {
GrooveDesign make(const DesignProblem& p, int nx, double lg, double d) {
  GrooveDesign g = p.block;
  g.nx = nx;
  g.phi = nx * lg / g.W;
  g.depth = d;
  return g;
}
double lgMax(const DesignProblem& p, int nx) { return p.block.W / nx - p.bounds.min_pillar; }
}  // namespace

double sensitivity(const DesignProblem& p, const GrooveDesign& g) {
  // mu_M falls with l_g and d, so the worst case over the tolerance box is at a corner.
  const double lg = g.grooveWidth(), mu = reducedMuM(p, g);
  const double dl = p.bounds.tol_lg, dd = p.bounds.tol_d;
  const GrooveDesign lo = make(p, g.nx, std::max(lg - dl, 0.0), std::max(g.depth - dd, 1e-12));
  const GrooveDesign hi = make(p, g.nx, lg + dl, std::min(g.depth + dd, g.H * (1 - 1e-12)));
  return std::max(reducedMuM(p, lo) - mu, mu - reducedMuM(p, hi));
}

double secondaryObjective(const DesignProblem& p, const GrooveDesign& g) {
  // Small tie-breaks pick one design out of a family of equal primary value.
  switch (p.objective) {
    case Secondary::Contact: return g.phi + 1e-3 * g.depth / g.H;
    case Secondary::Shallow: return g.depth / g.H + 1e-3 * g.phi;
    case Secondary::Robust: return sensitivity(p, g) + 1e-6 * g.phi;
    case Secondary::Pillars: return g.nx + g.phi + 1e-3 * g.depth / g.H;
  }
  return 0;
}

std::pair<double, double> reachable(const DesignProblem& p) {
  double lo = INFINITY, hi = -INFINITY;
  const auto& b = p.bounds;
  for (int nx = b.nx_min; nx <= b.nx_max; ++nx) {
    if (lgMax(p, nx) < b.min_groove) continue;
    lo = std::min(lo, reducedMuM(p, make(p, nx, lgMax(p, nx), b.max_depth)));
    hi = std::max(hi, reducedMuM(p, make(p, nx, b.min_groove, b.min_depth)));
  }
  return {lo, hi};
}

namespace {

// The problem's own ranges, and the target within what its bounds can reach.
void checkProblem(const DesignProblem& p) {
  p.bounds.validate(p.block);
  require("alpha", p.alpha, Range{0.0, 1.0, true, false});
  require("tol", p.tol, openInterval(0.0, 0.1));
  const auto [lo, hi] = reachable(p);
  if (p.target >= lo && p.target <= hi) return;
  std::ostringstream s;
  s.precision(6);
  s << "parameter 'target-mu' = " << p.target << " is not reachable within the bounds; allowed: " << lo
    << " <= target-mu <= " << hi << " (n_x " << p.bounds.nx_min << ".." << p.bounds.nx_max
    << ", l_g >= " << p.bounds.min_groove << ", pillars >= " << p.bounds.min_pillar << ", d in ["
    << p.bounds.min_depth << ", " << p.bounds.max_depth << "])";
  throw ParameterError("target-mu", s.str());
}

// The search at one pillar count n_x. The target fixes kappa exactly (target.hpp),
// so the designs that meet it lie on the curve phi min(d / (alpha H), 1) = kappa*.
class PillarSearch {
 public:
  PillarSearch(const DesignProblem& p, int nx, double kappa_star, int& evaluations)
      : p_(p), b_(p.bounds), nx_(nx), ks_(kappa_star), lmax_(lgMax(p, nx)), aH_(p.alpha * p.block.H),
        W_(p.block.W), evaluations_(evaluations) {}

  // NLopt COBYLA over (l_g, d) scaled to [0, 1]^2: the secondary objective with
  // mu_M = target as an equality constraint, from a few starts on the curve; each
  // result projected onto the curve and kept in `best` if it is better.
  void run(DesignResult& best) {
    for (double start : {0.1, 0.5, 0.9}) {
      const auto [lg, d] = unscale(cobyla(start));
      const auto g = project(lg, d);
      if (!g) continue;
      const double obj = secondaryObjective(p_, *g), mu = reducedMuM(p_, *g);
      if (std::abs(mu - p_.target) > p_.tol) continue;
      // A design with more pillars wins only by more than round-off: where the reduced
      // model cannot tell pillar counts apart (kappa fixes mu_M, the contact objective
      // phi), the fewest pillars, not the last digit, decide (the FEM can tell them
      // apart, and the closed loop needs one design family, not a flip between n_x).
      if (!std::isfinite(best.objective) ||
          obj < best.objective - 1e-9 * std::max(1.0, std::abs(best.objective))) {
        best.design = *g;
        best.objective = obj;
        best.mu_M = mu;
      }
    }
  }

 private:
  std::pair<double, double> unscale(const std::vector<double>& x) const {
    return {b_.min_groove + x[0] * (lmax_ - b_.min_groove),
            b_.min_depth + x[1] * (b_.max_depth - b_.min_depth)};
  }

  GrooveDesign at(const std::vector<double>& x) const {
    const auto [lg, d] = unscale(x);
    return make(p_, nx_, lg, d);
  }

  std::vector<double> cobyla(double start) {
    nlopt::opt opt(nlopt::LN_COBYLA, 2);
    opt.set_lower_bounds({0.0, 0.0});
    opt.set_upper_bounds({1.0, 1.0});
    opt.set_min_objective(
        [](const std::vector<double>& x, std::vector<double>&, void* data) {
          auto* s = static_cast<PillarSearch*>(data);
          ++s->evaluations_;
          return secondaryObjective(s->p_, s->at(x));
        },
        this);
    opt.add_equality_constraint(
        [](const std::vector<double>& x, std::vector<double>&, void* data) {
          auto* s = static_cast<PillarSearch*>(data);
          ++s->evaluations_;
          return reducedMuM(s->p_, s->at(x)) - s->p_.target;
        },
        this, 1e-9);
    opt.set_xtol_rel(1e-8);
    opt.set_maxeval(400);
    std::vector<double> x{start, start};
    double f = 0;
    try {
      opt.optimize(x, f);
    } catch (const std::exception&) {
      // COBYLA's roundoff limit: x still holds its best point
    }
    return x;
  }

  // (l_g, d) onto the curve: d from kappa* where the groove acts by its depth, else
  // the groove width at phi = kappa*; none where that leaves the bounds.
  std::optional<GrooveDesign> project(double lg, double d) const {
    const double phi = nx_ * lg / W_;
    if (phi < ks_)
      lg = ks_ * W_ / nx_;
    else if (d < aH_ || phi > ks_ * (1 + 1e-9))
      d = ks_ * aH_ / phi;
    if (d >= aH_ && nx_ * lg / W_ > ks_) lg = ks_ * W_ / nx_;
    if (lg < b_.min_groove * (1 - 1e-12) || lg > lmax_ * (1 + 1e-12) || d < b_.min_depth * (1 - 1e-12) ||
        d > b_.max_depth * (1 + 1e-12))
      return std::nullopt;
    return make(p_, nx_, std::clamp(lg, b_.min_groove, lmax_), std::clamp(d, b_.min_depth, b_.max_depth));
  }

  const DesignProblem& p_;
  const DesignBounds& b_;
  const int nx_;
  const double ks_, lmax_, aH_, W_;
  int& evaluations_;
};

}  // namespace

DesignResult optimizeDesign(const DesignProblem& p) {
  checkProblem(p);
  GrooveDesign flat = p.block;
  flat.phi = 0;
  const double ks = kappaForTarget(ReducedModel(p.material, p.friction, p.loading, flat, p.alpha),
                                   p.target, 1.0 - 1e-12);
  DesignResult best;
  best.objective = INFINITY;
  int evaluations = 0;
  for (int nx = p.bounds.nx_min; nx <= p.bounds.nx_max; ++nx)
    if (lgMax(p, nx) >= p.bounds.min_groove) PillarSearch(p, nx, ks, evaluations).run(best);
  require("target-mu", std::isfinite(best.objective),
          "no design within the bounds meets the target (the search found none)");
  best.kappa = ReducedModel(p.material, p.friction, p.loading, best.design, p.alpha).kappa();
  best.sensitivity = sensitivity(p, best.design);
  best.evaluations = evaluations;
  return best;
}

}  // namespace groove
