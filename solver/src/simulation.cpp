#include "groove/solver/simulation.hpp"

#include <chrono>
#include <cmath>

#include "groove/solver/explicit_integrator.hpp"

namespace groove {

FieldSnapshot snapshot(const BlockModel& block, const Integrator& in) {
  FieldSnapshot s;
  const int n = block.mesh().numNodes();
  s.t = in.t();
  s.U = in.observe().U;
  auto nodal = [&](const Eigen::VectorXd& x) {
    return RowMatrix(Eigen::Map<const RowMatrix>(x.data(), n, 3));
  };
  s.point_data["displacement"] = nodal(in.u());
  s.point_data["velocity"] = nodal(in.v());
  s.point_data["acceleration"] = nodal(in.a());
  RowMatrix slip = RowMatrix::Zero(n, 1), p = RowMatrix::Zero(n, 1), ratio = RowMatrix::Zero(n, 1);
  const auto& c = block.contact();
  for (std::size_t i = 0; i < c.nodes.size(); ++i) {
    const int k = c.nodes[i];
    slip(k, 0) = std::hypot(in.v()[3 * k], in.v()[3 * k + 1]);
    const double fz = in.contactNormalForce()[i];
    p(k, 0) = fz / c.area[i];
    ratio(k, 0) = fz > 0 ? in.contactFriction().row(i).norm() / fz : 0.0;
  }
  s.point_data["slip_velocity"] = slip;
  s.point_data["p"] = p;
  s.point_data["sigma_f_over_p"] = ratio;
  return s;
}

namespace {

// The loop of runStickSlip and everything it carries from one step to the next,
// which is what a checkpoint holds besides the integrator, the analysis and the run file.
class StickSlipLoop {
 public:
  StickSlipLoop(const BlockModel& block, Integrator& in, const SimulationOptions& opt,
                StickSlipAnalysis& analysis, RunFile* run_file)
      : block_(block), in_(in), opt_(opt), analysis_(analysis), run_(run_file),
        dU_(opt.sample_dU > 0 ? opt.sample_dU : block.design().L * 1e-5),
        next_periodic_(opt.snapshot_every > 0 ? 0.0 : INFINITY) {}

  SimulationResult run(const ProgressFn& progress) {
    if (opt_.resume)
      resume(*opt_.resume);
    else
      start();
    while (!res_.finished) {
      in_.step();
      const Sample s = in_.observe();
      const bool event = analysis_.add(s);
      ++res_.steps;
      record(s, event);
      snapshotsDue(s.U);
      if (progress) progress(s, analysis_, in_.steps());
      if (diverged(s)) break;
      res_.stop_reason = stopReason(
          {opt_.cycles, opt_.stop_when_periodic, opt_.u_max, opt_.steady_slide_L * block_.design().L},
          analysis_, s);
      if (!res_.stop_reason.empty()) {
        res_.finished = true;
        break;
      }
      if (opt_.max_steps > 0 && res_.steps >= opt_.max_steps) {
        res_.stop_reason = "reached max-steps";
        break;
      }
      if (res_.steps % in_.boundarySteps() == 0 && boundary()) break;
    }
    return finish();
  }

 private:
  using clock = std::chrono::steady_clock;

  double wall() const { return wall_before_ + std::chrono::duration<double>(clock::now() - t0_).count(); }

  void start() {
    last_ = in_.observe();
    analysis_.add(last_);
    if (run_) run_->addSample(last_, 0.0);
    snapshotsDue(last_.U);
  }

  void checkpoint() {
    StateArchive a;
    a.parameters = opt_.checkpoint_parameters;
    in_.save(a);
    analysis_.save(a);
    if (run_) run_->save(a);
    a.put("loop.steps", (long long)res_.steps);
    a.put("loop.last", std::vector<double>{last_.t, last_.U, last_.FT_FN, last_.S_tilde, last_.v_max});
    a.put("loop.next_snapshot", (long long)next_snapshot_);
    a.put("loop.next_periodic", next_periodic_);
    a.put("loop.wall_s", wall());
    a.put("loop.first_break", first_break_);
    a.put("loop.done", (long long)res_.finished);
    a.put("loop.stop_reason", res_.stop_reason);
    writeCheckpoint(a, opt_.checkpoint_path);
    ++res_.checkpoints;
  }

  void resume(const StateArchive& a) {
    try {
      in_.load(a);
      analysis_.load(a);
      if (run_) run_->load(a);
      res_.steps = long(a.integer("loop.steps"));
      const auto& l = a.array("loop.last");
      if (l.size() != 5) throw std::runtime_error("checkpoint: loop.last has another layout");
      last_ = Sample{l[0], l[1], l[2], l[3], l[4]};
      next_snapshot_ = std::size_t(a.integer("loop.next_snapshot"));
      next_periodic_ = a.real("loop.next_periodic");
      wall_before_ = a.real("loop.wall_s");
      first_break_ = a.text("loop.first_break");
      res_.finished = a.integer("loop.done") != 0;
      if (res_.finished) res_.stop_reason = a.text("loop.stop_reason");
      finished_before_ = res_.finished;
    } catch (const std::runtime_error& e) {
      throw CheckpointError(e.what());
    }
  }

  // A sample goes to the run file when U advanced, when S~ or F_T/F_N moved, and
  // around every bulk slip.
  void record(const Sample& s, bool event) {
    if (run_ && (s.U - last_.U >= dU_ || std::abs(s.S_tilde - last_.S_tilde) >= 0.005 ||
                 std::abs(s.FT_FN - last_.FT_FN) >= 1e-3 || event)) {
      run_->addSample(s, in_.lastDt());
      last_ = s;
    }
  }

  void snapshotsDue(double U) {
    bool due = false;
    while (next_snapshot_ < opt_.snapshot_U.size() && U >= opt_.snapshot_U[next_snapshot_]) {
      due = true;
      ++next_snapshot_;
    }
    while (U >= next_periodic_) {
      due = true;
      next_periodic_ += opt_.snapshot_every;
    }
    if (run_ && due) run_->addSnapshot(snapshot(block_, in_));
  }

  // Every 1,000 steps the energy balance is checked (where it first broke is kept
  // for the report); a kinetic energy far above everything that flowed in, a failed
  // step, or a state that is not finite stops the run as diverged.
  bool diverged(const Sample& s) {
    if (res_.steps % 1000 == 0) {
      const Energies e = in_.energies();
      if (first_break_.empty() && opt_.energy_check_tol > 0 && std::abs(e.plate_work) > 0 &&
          e.relativeResidual() > opt_.energy_check_tol) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "step %ld (t = %.6g, U/L = %.4g, residual %.3g)", in_.steps(), in_.t(),
                      s.U / block_.design().L, e.relativeResidual());
        first_break_ = buf;
      }
      const double budget = std::abs(e.initial) + std::abs(e.plate_work) + std::abs(e.pressure_work);
      if (e.kinetic > 10.0 * budget) {
        res_.diverged = true;
        res_.stop_reason = "diverged: kinetic energy " + std::to_string(e.kinetic) +
                           " exceeds 10x the energy supplied (" + std::to_string(budget) + ") at step " +
                           std::to_string(in_.steps()) + ", t = " + std::to_string(in_.t());
        return true;
      }
    }
    if (!in_.failed() && std::isfinite(s.FT_FN) && std::isfinite(s.v_max) &&
        (res_.steps % 1000 != 0 || in_.diagnose().empty()))
      return false;
    const std::string d = in_.diagnose();
    res_.diverged = true;
    res_.stop_reason = (in_.failed() ? "failed: " : "diverged: ") +
                       (d.empty() ? "F_T/F_N or v_max is not finite at step " + std::to_string(in_.steps()) +
                                        ", t = " + std::to_string(in_.t())
                                  : d);
    return true;
  }

  // Boundaries come whether or not a file is written, so a run gives the same
  // numbers with and without checkpoints. True: the run stops here on request.
  bool boundary() {
    in_.checkpointBoundary();
    const bool stop = opt_.stop_requested && opt_.stop_requested();
    const bool keep = !opt_.checkpoint_path.empty();
    const auto now = clock::now();
    const double since = std::chrono::duration<double>(now - last_checkpoint_).count();
    if (keep && (stop || (opt_.checkpoint_every_s > 0 && since >= opt_.checkpoint_every_s))) {
      checkpoint();
      last_checkpoint_ = now;
    }
    if (!stop) return false;
    res_.interrupted = true;
    res_.stop_reason = "interrupted at step " + std::to_string(res_.steps) +
                       (keep ? " (checkpoint written)" : " (no checkpoint file)");
    return true;
  }

  SimulationResult finish() {
    if (run_ && last_.t != in_.t() && !res_.interrupted) {
      last_ = in_.observe();
      run_->addSample(last_, in_.lastDt());
    }
    if (res_.finished && !finished_before_ && opt_.checkpoint_at_end && !opt_.checkpoint_path.empty())
      checkpoint();
    res_.t = in_.t();
    res_.energy_residual = in_.energies().relativeResidual();
    // Judged at the end (early in a run the plate work is tiny and the ratio noisy);
    // where it first broke says where to look.
    if (opt_.energy_check_tol > 0 && res_.energy_residual > opt_.energy_check_tol) {
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "the energy balance residual %.3g of the plate work exceeds %.3g; it first did at %s",
                    res_.energy_residual, opt_.energy_check_tol,
                    first_break_.empty() ? "the end" : first_break_.c_str());
      res_.energy_warning = buf;
    }
    res_.wall_s = wall();
    return res_;
  }

  const BlockModel& block_;
  Integrator& in_;
  const SimulationOptions& opt_;
  StickSlipAnalysis& analysis_;
  RunFile* run_;
  const double dU_;  // a sample at least every dU_ of U
  const clock::time_point t0_ = clock::now();
  clock::time_point last_checkpoint_ = t0_;
  SimulationResult res_;
  Sample last_;                    // the last sample stored
  std::size_t next_snapshot_ = 0;  // into opt_.snapshot_U
  double next_periodic_;
  double wall_before_ = 0;         // of the parts of the run before a resume
  std::string first_break_;        // where the energy balance first broke energy_check_tol
  bool finished_before_ = false;   // resumed from a checkpoint written at the end
};

}  // namespace

SimulationResult runStickSlip(const BlockModel& block, Integrator& in, const SimulationOptions& opt,
                              StickSlipAnalysis& analysis, RunFile* run, const ProgressFn& progress) {
  return StickSlipLoop(block, in, opt, analysis, run).run(progress);
}

}  // namespace groove
