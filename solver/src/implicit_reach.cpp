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
// its iterations since it was last factorized number --reach-budget (default 30,
// about one factorization on coarse meshes), then it is factorized (in the cache, the
// rung farthest away goes). With more rungs in the cycle than in the cache, every
// rung bought evicts one the cycle needs again, so buying does not reduce the rungs
// that must be reached, it only moves them, and on fine meshes a budget far above a
// factorization's price pays. Measured on z-graded H/16, cache 12, the relaxation and
// 2 bulk slips (hodlr; a factorization 50-80 stage solves): budget 30: 718
// factorizations, 25,586 stages; 80: 440, 27,443; 240: 247, 31,014; 720: 125, 36,127;
// never: 51, 38,832 (so 720 costs 31-44% less than 30, and 2-7% more than never). On
// a coarse block, where a factorization costs about 10 stage solves (L = 1, H/8,
// cache 3, tol 1e-4, one bulk slip), 720 costs more: 127 factorizations and 10,622
// stages against 208 and 6,332, 4.5 s against 3.6 s. So the default stays at 30; a
// default from the factor's structure (its flops against a stage's) is not built.
// Only a run whose cache is full reaches; every other run factorizes every rung.
//
// Once a rung has spent three quarters of its budget its factorization is started
// ahead (FactorCache::makeAhead): on two threads it is made beside the reached stages
// that finish the budget, so that the serial CHOLMOD factorization, half of a
// factorization's time at H/32, leaves the integrator's path. It joins the cache when
// the rung's budget is spent or its reach stalls, when another rung is factorized or
// started ahead, or at the next checkpoint boundary: all points the run's own counts
// fix, so that one and two threads take the same steps.
#include <cmath>

#include "anderson.hpp"
#include "face_dofs.hpp"
#include "factor_cache.hpp"
#include "groove/solver/implicit_integrator.hpp"

namespace groove {

namespace {
constexpr int kAndersonDepth = 6;
// Passes one reached stage may take before it counts as stalled and its rung is
// factorized: a reach from a neighbour converges in about 4 (z-graded H/16: 3.7;
// the coarse test block from two rungs away, a ratio 4 in A's stiff part: 4.7).
constexpr long kStagePasses = 30;
// The share of the budget left when the rung's factorization is started ahead: at
// z-graded H/32 a factorization on one thread costs as much as about 150 passes, a
// quarter of a budget of 720 (what fine_meshes.sh gives such meshes).
constexpr long kAheadShare = 4;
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
  cache_->poll();
  detail::CachedFactor* F = cache_->find(rung);
  if (!F && opt_.reach > 0 && cache_->full() && reachSpent(rung) < opt_.reach_budget) {
    // (Before reachFrom: starting it ahead evicts a rung.)
    if (cache_->aheadRung() != rung &&
        reachSpent(rung) >= opt_.reach_budget - opt_.reach_budget / kAheadShare)
      cache_->makeAhead(rung, d);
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
  for (long pass = 0; pass < kStagePasses && spent < opt_.reach_budget; ++pass) {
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
