// ImplicitIntegrator's stages at rungs without a factorization. A stage at d solved
// with the factorization of A(d1) and the residual, known dofs and forces of d is one
// step of a defect correction: its fixed point is the stage's own solution, since the
// correction vanishes exactly where the residual at d balances the contact forces.
// Linearized, the iteration's error goes as I - (A(d1) + J)^-1 (A(d) + J), whose
// eigenvalues lie between 1 - (d/d1)^2 and 0 (A grows with d between M and d^2 K),
// so on its own it contracts only for d1 near d; Anderson acceleration (as GMRES on
// the linear part) converges for any neighbour, at a rate set by (d/d1)^2: one rung
// of the default ladder (2^(1/2) in d) is a ratio of 2, two rungs 4.
//
// The step's error filter (errorNorm) then solves with A(d1) too: from a rung below,
// A(d1) <= A(d), so it filters less and the estimate errs on the large side.
//
// Whether to reach or to factorize is a rent-or-buy choice: a rung is reached until
// its iterations since it was last factorized cost about one factorization, then it
// is factorized (in the cache, the rung farthest away goes), so no rung costs more
// than twice what the better choice in hindsight would have. Only a run whose cache
// is full reaches; every other run factorizes every rung as before.
#include <cmath>

#include "anderson.hpp"
#include "face_dofs.hpp"
#include "factor_cache.hpp"
#include "groove/solver/implicit_integrator.hpp"

namespace groove {

namespace {
// Reach iterations a rung may spend between factorizations, about the cost of one:
// each is a stage solve (a forward and a back solve and the face Newton, warm after
// the first). Measured on one core: z-graded H/16 a factorization 0.9 s, a stage
// 0.016 s; H/24 6.0 s and 0.2 s (its face Newton dense).
constexpr long kReachBudget = 30;
constexpr int kAndersonDepth = 6;
}  // namespace

detail::CachedFactor* ImplicitIntegrator::reachFrom(int rung) {
  const auto& cached = cache_->entries();
  for (int k = 1; k <= opt_.reach; ++k)
    for (int r : {rung - k, rung + k})  // below first: see errorNorm
      if (cached.count(r)) return cache_->find(r);
  return nullptr;
}

bool ImplicitIntegrator::stage(double d, const Eigen::VectorXd& qbase, const Eigen::VectorXd& vbase,
                               const Eigen::VectorXd& Kqbase, double ts, Stage& out) {
  const int rung = rungOf(d);
  detail::CachedFactor* F = cache_->find(rung);
  if (!F && opt_.reach > 0 && cache_->full() && reachSpent(rung) < kReachBudget) {
    if (detail::CachedFactor* R = reachFrom(rung)) {
      stage_factor_ = R;
      if (reachStage(*R, rung, d, qbase, vbase, Kqbase, ts, out) == Reach::Converged) return true;
      ++stats_.reach_fallbacks;
    }
  }
  if (!F) {
    F = &cache_->at(rung, d);
    reach_spent_.erase(rung);
  }
  stage_factor_ = F;
  return solveStage(*F, d, qbase, vbase, Kqbase, ts, out);
}

long ImplicitIntegrator::reachSpent(int rung) const {
  const auto it = reach_spent_.find(rung);
  return it == reach_spent_.end() ? 0 : it->second;
}

// out is the guess and, only if the reach converges, the stage.
ImplicitIntegrator::Reach ImplicitIntegrator::reachStage(detail::CachedFactor& F, int rung, double d,
                                                         const Eigen::VectorXd& qbase,
                                                         const Eigen::VectorXd& vbase,
                                                         const Eigen::VectorXd& Kqbase, double ts,
                                                         Stage& out) {
  long& spent = reach_spent_[rung];
  detail::AndersonMixing mix(kAndersonDepth);
  const double V = block_.loading().V;
  Stage x = out;  // the iterate (v with its products)
  while (spent < kReachBudget) {
    Stage g = x;
    ++spent;
    ++stats_.reach_iterations;
    // (A face Newton that fails on an iterate is no verdict on the stage: the
    // caller then factorizes and solves it exactly.)
    if (!solveStage(F, d, qbase, vbase, Kqbase, ts, g)) return Reach::Stalled;
    // Converged at a correction the face Newton's own tolerance would accept.
    const double change = (g.v - x.v).lpNorm<Eigen::Infinity>();
    if (change <= opt_.newton_tol * (V + g.v.lpNorm<Eigen::Infinity>())) {
      out = std::move(g);
      ++stats_.reached_stages;
      return Reach::Converged;
    }
    Eigen::VectorXd next = mix.next(x.v, g.v);
    x = std::move(g);
    x.v = std::move(next);
    products(x.v, x.Kv, x.Cv);
  }
  return Reach::Stalled;
}

}  // namespace groove
