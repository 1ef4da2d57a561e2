#include "groove/optimize/verify.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "groove/geometry/parameter.hpp"

namespace groove {

void VerifyOptions::validate() const {
  require("verify-tol", tol, openInterval(0.0, 0.1));
  require("max-evaluations", max_evaluations >= 1 && max_evaluations <= 50, "must be in [1, 50]");
  require("max-step", max_step, openInterval(0.0, 1.0));
}

VerifyResult verifyDesign(const DesignProblem& p, const FemEvaluator& fem, const VerifyOptions& o) {
  o.validate();
  const auto [lo, hi] = reachable(p);
  VerifyResult out;
  // The FEM's offset from the reduced model is unknown before the first run: a
  // target the reduced model cannot reach starts from the nearest one it can.
  double reduced_target = std::clamp(p.target, lo, hi);
  double best_gap = INFINITY;
  for (int k = 0; k < o.max_evaluations; ++k) {
    DesignProblem q = p;
    q.target = reduced_target;
    const DesignResult d = optimizeDesign(q);
    FemPoint f = fem(d.design);
    f.mu_red = reducedMuM(p, d.design);
    out.history.push_back(f);
    if (!std::isfinite(f.mu_fem)) {
      out.message = "the FEM run of evaluation " + std::to_string(k + 1) + " gave no mu_M (" + f.status + ")";
      break;
    }
    const double gap = std::abs(f.mu_fem - p.target);
    if (gap < best_gap) {
      best_gap = gap;
      out.design = d;
      out.fem = f;
    }
    if (gap <= o.tol) {
      out.converged = true;
      break;
    }
    // mu_fem = a + b mu_red over the points so far (least squares; b = 1 for one).
    double a = 0, b = 1;
    const auto& h = out.history;
    std::vector<const FemPoint*> pts;
    for (const auto& x : h)
      if (std::isfinite(x.mu_fem)) pts.push_back(&x);
    if (pts.size() >= 2) {
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (auto* x : pts) {
        sx += x->mu_red;
        sy += x->mu_fem;
        sxx += x->mu_red * x->mu_red;
        sxy += x->mu_red * x->mu_fem;
      }
      const double n = double(pts.size()), den = n * sxx - sx * sx;
      if (std::abs(den) > 1e-14) b = std::clamp((n * sxy - sx * sy) / den, 0.2, 5.0);
      a = (sy - b * sx) / n;
    } else {
      a = pts[0]->mu_fem - pts[0]->mu_red;
    }
    double next = (p.target - a) / b;
    next = std::clamp(next, reduced_target - o.max_step, reduced_target + o.max_step);
    next = std::clamp(next, lo, hi);
    if (std::abs(next - reduced_target) < 1e-9) {
      out.message = "the corrected target left the reachable range of the reduced model";
      break;
    }
    reduced_target = next;
  }
  if (!out.converged && out.message.empty()) {
    std::ostringstream s;
    s << "no FEM evaluation within " << o.tol << " of the target after " << out.history.size()
      << " evaluations; the best design found is off by " << best_gap;
    out.message = s.str();
  }
  if (out.converged) out.message = "converged";
  return out;
}

}  // namespace groove
