#include "groove/optimize/design_search.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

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

DesignResult optimizeDesign(const DesignProblem& p) {
  p.bounds.validate(p.block);
  require("alpha", p.alpha, Range{0.0, 1.0, true, false});
  require("tol", p.tol, openInterval(0.0, 0.1));
  const auto [lo, hi] = reachable(p);
  if (!(p.target >= lo && p.target <= hi)) {
    std::ostringstream s;
    s.precision(6);
    s << "parameter 'target-mu' = " << p.target << " is not reachable within the bounds; allowed: "
      << lo << " <= target-mu <= " << hi << " (n_x " << p.bounds.nx_min << ".." << p.bounds.nx_max
      << ", l_g >= " << p.bounds.min_groove << ", pillars >= " << p.bounds.min_pillar << ", d in ["
      << p.bounds.min_depth << ", " << p.bounds.max_depth << "])";
    throw ParameterError("target-mu", s.str());
  }
  // The target fixes kappa exactly (target.hpp); designs meet it on the curve
  // phi min(d / (alpha H), 1) = kappa*.
  GrooveDesign flat = p.block;
  flat.phi = 0;
  const double ks = kappaForTarget(ReducedModel(p.material, p.friction, p.loading, flat, p.alpha),
                                   p.target, 1.0 - 1e-12);
  const double aH = p.alpha * p.block.H, W = p.block.W;
  const auto& b = p.bounds;
  DesignResult best;
  best.objective = INFINITY;
  int evaluations = 0;
  for (int nx = b.nx_min; nx <= b.nx_max; ++nx) {
    const double lmax = lgMax(p, nx);
    if (lmax < b.min_groove) continue;
    // Project (l_g, d) onto the curve: d from kappa* where the groove acts by
    // its depth, else the groove width at phi = kappa*.
    auto project = [&](double lg, double d) -> std::optional<GrooveDesign> {
      const double phi = nx * lg / W;
      if (phi < ks) lg = ks * W / nx;
      else if (d < aH || phi > ks * (1 + 1e-9)) d = ks * aH / phi;
      if (d >= aH && nx * lg / W > ks) lg = ks * W / nx;
      if (lg < b.min_groove * (1 - 1e-12) || lg > lmax * (1 + 1e-12) || d < b.min_depth * (1 - 1e-12) ||
          d > b.max_depth * (1 + 1e-12))
        return std::nullopt;
      return make(p, nx, std::clamp(lg, b.min_groove, lmax), std::clamp(d, b.min_depth, b.max_depth));
    };
    // NLopt COBYLA over (l_g, d) scaled to [0, 1]^2: the secondary objective with
    // mu_M = target as an equality constraint, from a few starts on the curve.
    auto unscale = [&](const std::vector<double>& x) {
      return std::pair{b.min_groove + x[0] * (lmax - b.min_groove),
                       b.min_depth + x[1] * (b.max_depth - b.min_depth)};
    };
    struct Ctx { const DesignProblem* p; int nx; decltype(unscale)* u; int* evals; };
    Ctx ctx{&p, nx, &unscale, &evaluations};
    for (double start : {0.1, 0.5, 0.9}) {
      nlopt::opt opt(nlopt::LN_COBYLA, 2);
      opt.set_lower_bounds({0.0, 0.0});
      opt.set_upper_bounds({1.0, 1.0});
      opt.set_min_objective(
          [](const std::vector<double>& x, std::vector<double>&, void* data) {
            auto* c = static_cast<Ctx*>(data);
            const auto [lg, d] = (*c->u)(x);
            ++*c->evals;
            return secondaryObjective(*c->p, make(*c->p, c->nx, lg, d));
          },
          &ctx);
      opt.add_equality_constraint(
          [](const std::vector<double>& x, std::vector<double>&, void* data) {
            auto* c = static_cast<Ctx*>(data);
            const auto [lg, d] = (*c->u)(x);
            ++*c->evals;
            return reducedMuM(*c->p, make(*c->p, c->nx, lg, d)) - c->p->target;
          },
          &ctx, 1e-9);
      opt.set_xtol_rel(1e-8);
      opt.set_maxeval(400);
      std::vector<double> x{start, start};
      double f = 0;
      try {
        opt.optimize(x, f);
      } catch (const std::exception&) {
        // COBYLA's roundoff limit: x still holds its best point
      }
      const auto [lg, d] = unscale(x);
      auto g = project(lg, d);
      if (!g) continue;
      const double obj = secondaryObjective(p, *g), mu = reducedMuM(p, *g);
      if (std::abs(mu - p.target) > p.tol) continue;
      // A design with more pillars wins only by more than round-off: where the reduced
      // model cannot tell pillar counts apart (kappa fixes mu_M, the contact objective
      // phi), the fewest pillars, not the last digit, decide (the FEM can tell them
      // apart, and the closed loop needs one design family, not a flip between n_x).
      if (!std::isfinite(best.objective) || obj < best.objective - 1e-9 * std::max(1.0, std::abs(best.objective))) {
        best.design = *g;
        best.objective = obj;
        best.mu_M = mu;
      }
    }
  }
  require("target-mu", std::isfinite(best.objective),
          "no design within the bounds meets the target (the search found none)");
  best.kappa = ReducedModel(p.material, p.friction, p.loading, best.design, p.alpha).kappa();
  best.sensitivity = sensitivity(p, best.design);
  best.evaluations = evaluations;
  return best;
}

}  // namespace groove
