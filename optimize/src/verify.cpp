#include "groove/optimize/verify.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "groove/core/parameter.hpp"

namespace groove {

void VerifyOptions::validate() const {
  require("verify-tol", tol, openInterval(0.0, 0.1));
  require("max-evaluations", max_evaluations >= 1 && max_evaluations <= 50, "must be in [1, 50]");
  require("max-step", max_step, openInterval(0.0, 1.0));
  require("first-offsets", !first_offsets.empty() && first_offsets.size() <= 4, "must hold 1 to 4 offsets");
  for (double d : first_offsets) require("first-offsets", d, closedInterval(-0.2, 0.2));
}

std::pair<double, double> fitDiscrepancy(const std::vector<FemPoint>& points, double target) {
  std::vector<const FemPoint*> pts;
  for (const auto& x : points)
    if (std::isfinite(x.mu_fem)) pts.push_back(&x);
  if (pts.empty()) return {0.0, 1.0};
  // A secant through the nearest points on either side of the target where both
  // exist (interpolation, robust where the design family's FEM value jumps, as when
  // the design search changes n_x), else through the two nearest (extrapolation).
  std::sort(pts.begin(), pts.end(), [&](const FemPoint* a, const FemPoint* b) {
    return std::abs(a->mu_fem - target) < std::abs(b->mu_fem - target);
  });
  const FemPoint* p0 = pts[0];
  const FemPoint* p1 = pts.size() > 1 ? pts[1] : nullptr;
  for (const FemPoint* x : pts)
    if ((x->mu_fem > target) != (p0->mu_fem > target)) {
      p1 = x;
      break;
    }
  if (!p1 || std::abs(p1->mu_red - p0->mu_red) < 1e-12) return {p0->mu_fem - p0->mu_red, 1.0};
  const double b = std::clamp((p1->mu_fem - p0->mu_fem) / (p1->mu_red - p0->mu_red), 0.2, 5.0);
  return {p0->mu_fem - b * p0->mu_red, b};
}

namespace {

// The loop's state: the points so far, the best one, and the reduced targets tried.
class Loop {
 public:
  Loop(const DesignProblem& p, const VerifyOptions& o) : p_(p), o_(o) {}

  DesignResult propose(double reduced_target) {
    DesignProblem q = p_;
    q.target = reduced_target;
    tried_.push_back(reduced_target);
    return optimizeDesign(q);
  }
  bool tried(double reduced_target) const {
    return std::any_of(tried_.begin(), tried_.end(), [&](double t) { return std::abs(t - reduced_target) < 1e-9; });
  }
  bool lands(double mu) const { return std::isfinite(mu) && std::abs(mu - p_.target) <= o_.tol; }

  /// Records a point; false when the FEM gave no mu_M for it.
  bool add(FemPoint f, const DesignResult& d, double reduced_target) {
    f.mu_red = reducedMuM(p_, d.design);
    out.history.push_back(f);
    if (!std::isfinite(f.mu_fem)) {
      out.message = "the FEM run of evaluation " + std::to_string(out.history.size()) + " gave no mu_M (" +
                    f.status + ")";
      return false;
    }
    const double gap = std::abs(f.mu_fem - p_.target);
    if (gap < best_gap) {
      best_gap = gap;
      best_target = reduced_target;
      out.design = d;
      out.fem = f;
    }
    if (lands(f.mu_fem)) out.converged = true;
    return true;
  }

  VerifyResult out;
  double best_gap = INFINITY, best_target = NAN;

 private:
  const DesignProblem& p_;
  const VerifyOptions& o_;
  std::vector<double> tried_;
};

}  // namespace

VerifyResult verifyDesign(const DesignProblem& p, const FemEvaluator& fem, const VerifyOptions& o) {
  o.validate();
  const auto [lo, hi] = reachable(p);
  Loop loop(p, o);
  VerifyResult& out = loop.out;
  const auto keep = [&](double mu) { return loop.lands(mu); };
  // Round 1: the designs for the target lowered by the expected offsets (from the
  // nearest reachable target: the FEM's offset is unknown yet).
  const double t0 = std::clamp(p.target, lo, hi);
  std::vector<double> targets;
  std::vector<DesignResult> designs;
  std::vector<GrooveDesign> geometry;
  for (double d : o.first_offsets) {
    const double t = std::clamp(t0 - d, lo, hi);
    if (int(targets.size()) >= o.max_evaluations || loop.tried(t)) continue;
    targets.push_back(t);
    designs.push_back(loop.propose(t));
    geometry.push_back(designs.back().design);
  }
  const std::vector<FemPoint> first = fem.evaluate(geometry, keep);
  out.rounds = 1;
  bool ok = true;
  for (std::size_t i = 0; i < first.size() && ok; ++i) ok = loop.add(first[i], designs[i], targets[i]);

  // Rounds 2, ...: the corrected proposal.
  while (ok && !out.converged && int(out.history.size()) < o.max_evaluations) {
    const auto [a, b] = fitDiscrepancy(out.history, p.target);
    double next = (p.target - a) / b;
    next = std::clamp(next, loop.best_target - o.max_step, loop.best_target + o.max_step);
    next = std::clamp(next, lo, hi);
    if (loop.tried(next)) {
      out.message = "the corrected target left the reachable range of the reduced model";
      break;
    }
    const DesignResult d = loop.propose(next);
    ++out.rounds;
    ok = loop.add(fem.evaluate({d.design}, keep).front(), d, next);
  }
  // The error bar of a design that landed without one (its error run failed): a run of its own.
  if (out.converged && !std::isfinite(out.fem.mu_error) && fem.errorBar) {
    fem.errorBar(out.fem);
    ++out.rounds;
  }
  if (!out.converged && out.message.empty()) {
    std::ostringstream s;
    s << "no FEM evaluation within " << o.tol << " of the target after " << out.history.size()
      << " evaluations; the best design found is off by " << loop.best_gap;
    out.message = s.str();
  }
  if (out.converged) out.message = "converged";
  return out;
}

}  // namespace groove
