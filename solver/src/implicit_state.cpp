// ImplicitIntegrator's checkpoint state: what save() writes is everything step()
// carries from one step to the next except the face Newton's factorizations, which the
// boundaries drop in every run (simulation.hpp), so a resumed run is exact.
#include <cmath>
#include <stdexcept>
#include <vector>

#include "groove/core/state_archive.hpp"
#include "groove/solver/implicit_integrator.hpp"
#include "face_dofs.hpp"
#include "factor_cache.hpp"

namespace groove {
namespace {

// The wall seconds by phase go with the counts, so that a resumed run reports the whole
// run's (checkpoints written before they were kept have none: the resumed part only).
std::vector<double> secondsOf(const ImplicitStats& s) {
  return {s.t_factor, s.t_factor_wait, s.t_lu, s.t_newton, s.t_solve, s.t_step};
}

void restoreSeconds(ImplicitStats& s, const std::vector<double>& v) {
  if (v.size() != 6) throw std::runtime_error("checkpoint: implicit.stats.seconds has another layout");
  s.t_factor = v[0], s.t_factor_wait = v[1], s.t_lu = v[2], s.t_newton = v[3], s.t_solve = v[4], s.t_step = v[5];
}

}  // namespace

void ImplicitIntegrator::save(StateArchive& ar) const {
  if (cache_->aheadRung() != detail::FactorAhead::kNone)
    throw std::logic_error("checkpoint: off a boundary, with a factorization in the making");
  ar.put("kind", std::string("implicit"));
  ar.put("implicit.t", t_);
  ar.put("implicit.h", h_);
  ar.put("implicit.h_last", h_last_);
  ar.put("implicit.h_ref", h_ref_);
  ar.put("implicit.FT", FT_);
  ar.put("implicit.visc_power", visc_power_);
  ar.put("implicit.fric_power", fric_power_);
  ar.put("implicit.q", q_);
  ar.put("implicit.v", v_);
  ar.put("implicit.a", a_);
  ar.put("implicit.Kq", Kq_);
  ar.put("implicit.Kv", Kv_);
  ar.put("implicit.Cv", Cv_);
  ar.put("implicit.fz", fz_);
  ar.putMatrix("implicit.ft", ft_);
  if (theta_.size() > 0) ar.put("implicit.theta", theta_);
  std::vector<double> open(gap_.size());
  for (std::size_t i = 0; i < gap_.size(); ++i) open[i] = gap_[i] == Gap::Open;
  ar.put("implicit.open", open);
  ar.put("implicit.ctl.err_prev", ctl_.errorBefore());
  ar.put("implicit.ctl.rejected_last", (long long)ctl_.rejectedLast());
  e_.save(ar, "implicit.energy.");
  ar.put("implicit.stats.accepted", (long long)stats_.accepted);
  ar.put("implicit.stats.rejected", (long long)stats_.rejected);
  ar.put("implicit.stats.newton_iterations", (long long)stats_.newton_iterations);
  ar.put("implicit.stats.factorizations", (long long)stats_.factorizations);
  ar.put("implicit.stats.lu", (long long)stats_.lu);
  ar.put("implicit.stats.contact_switches", (long long)stats_.contact_switches);
  ar.put("implicit.stats.stages", (long long)stats_.stages);
  ar.put("implicit.stats.solves", (long long)stats_.solves);
  ar.put("implicit.stats.krylov_iterations", (long long)stats_.krylov_iterations);
  ar.put("implicit.stats.reached_stages", (long long)stats_.reached_stages);
  ar.put("implicit.stats.reach_iterations", (long long)stats_.reach_iterations);
  ar.put("implicit.stats.reach_fallbacks", (long long)stats_.reach_fallbacks);
  ar.put("implicit.stats.factorizations_ahead", (long long)stats_.factorizations_ahead);
  ar.put("implicit.stats.seconds", secondsOf(stats_));
  std::vector<double> reached, spent;  // the reach budgets spent, so that it decides as before
  for (const auto& [k, n] : reach_spent_)
    if (n > 0) {
      reached.push_back(k);
      spent.push_back(double(n));
    }
  ar.put("implicit.reach.rungs", reached);
  ar.put("implicit.reach.spent", spent);
  // The cached factorizations (which rungs, and their last use): the resumed run
  // evicts the same ones as the run that went on.
  std::vector<double> rungs, used;
  for (const auto& [k, f] : cache_->entries()) {
    rungs.push_back(k);
    used.push_back(double(f->used));
  }
  ar.put("implicit.cache.rungs", rungs);
  ar.put("implicit.cache.used", used);
  ar.put("implicit.cache.clock", (long long)cache_->clock());
}

void ImplicitIntegrator::load(const StateArchive& ar) {
  if (ar.text("kind") != "implicit")
    throw std::runtime_error("checkpoint: written by the " + ar.text("kind") + " integrator");
  if (ar.real("implicit.h_ref") != h_ref_)
    throw std::runtime_error("checkpoint: its first step (dt-initial) differs from this run's");
  t_ = ar.real("implicit.t");
  h_ = ar.real("implicit.h");
  h_last_ = ar.real("implicit.h_last");
  FT_ = ar.real("implicit.FT");
  visc_power_ = ar.real("implicit.visc_power");
  fric_power_ = ar.real("implicit.fric_power");
  q_ = ar.vector("implicit.q", q_.size());
  v_ = ar.vector("implicit.v", v_.size());
  a_ = ar.vector("implicit.a", a_.size());
  Kq_ = ar.vector("implicit.Kq", q_.size());
  Kv_ = ar.vector("implicit.Kv", q_.size());
  Cv_ = ar.vector("implicit.Cv", q_.size());
  fz_ = ar.vector("implicit.fz", fz_.size());
  ar.getMatrix("implicit.ft", ft_);
  if (theta_.size() > 0) theta_ = ar.vector("implicit.theta", theta_.size());
  const auto& open = ar.array("implicit.open");
  if (open.size() != gap_.size()) throw std::runtime_error("checkpoint: another contact face");
  for (std::size_t i = 0; i < open.size(); ++i) gap_[i] = open[i] != 0 ? Gap::Open : Gap::Closed;
  ctl_.restore(ar.real("implicit.ctl.err_prev"), ar.integer("implicit.ctl.rejected_last") != 0);
  e_.load(ar, "implicit.energy.");
  stats_.accepted = ar.integer("implicit.stats.accepted");
  stats_.rejected = ar.integer("implicit.stats.rejected");
  stats_.newton_iterations = ar.integer("implicit.stats.newton_iterations");
  stats_.factorizations = ar.integer("implicit.stats.factorizations");
  stats_.lu = ar.integer("implicit.stats.lu");
  stats_.contact_switches = ar.integer("implicit.stats.contact_switches");
  stats_.stages = ar.integer("implicit.stats.stages");
  stats_.solves = ar.integer("implicit.stats.solves");
  stats_.krylov_iterations = ar.integer("implicit.stats.krylov_iterations");
  reach_spent_.clear();
  if (ar.has("implicit.reach.rungs")) {  // (checkpoints of runs before the reach have none)
    stats_.reached_stages = ar.integer("implicit.stats.reached_stages");
    stats_.reach_iterations = ar.integer("implicit.stats.reach_iterations");
    stats_.reach_fallbacks = ar.integer("implicit.stats.reach_fallbacks");
    if (ar.has("implicit.stats.factorizations_ahead"))
      stats_.factorizations_ahead = ar.integer("implicit.stats.factorizations_ahead");
    const auto& reached = ar.array("implicit.reach.rungs");
    const auto& spent = ar.array("implicit.reach.spent");
    for (std::size_t i = 0; i < reached.size() && i < spent.size(); ++i) reach_spent_[int(reached[i])] = long(spent[i]);
  }
  if (ar.has("implicit.stats.seconds")) restoreSeconds(stats_, ar.array("implicit.stats.seconds"));
  dofs_->classify(gap_);
  cache_->clear();
  const auto& rungs = ar.array("implicit.cache.rungs");
  const auto& used = ar.array("implicit.cache.used");
  for (std::size_t i = 0; i < rungs.size(); ++i) {
    // The step of that rung exactly as quantize() makes it, so A is the same bits.
    const double h = h_ref_ * std::exp2(rungs[i] / double(opt_.rungs));
    factor(trbdf2::d_over_h * h).used = long(used[i]);
  }
  cache_->restoreClock(long(ar.integer("implicit.cache.clock")));
  checkpointBoundary();
}

// A factor made ahead joins the cache here, so that a checkpoint holds none in the making.
void ImplicitIntegrator::checkpointBoundary() {
  cache_->settle();
  cache_->dropLinearizations();
}

}  // namespace groove
