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

SimulationResult runStickSlip(const BlockModel& block, Integrator& in,
                              const SimulationOptions& opt, StickSlipAnalysis& analysis,
                              RunFile* run, const ProgressFn& progress) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  SimulationResult res;
  const double dU = opt.sample_dU > 0 ? opt.sample_dU : block.design().L * 1e-5;
  Sample last;
  std::size_t next_snapshot = 0;
  double next_periodic = opt.snapshot_every > 0 ? 0.0 : INFINITY;
  double wall_before = 0;  // of the parts of the run before a resume
  std::string first_break;  // where the energy balance first broke energy_check_tol
  auto last_checkpoint = t0;
  bool finished_before = false;  // resumed from a checkpoint written at the end

  // A checkpoint holds everything the loop below carries from one step to the next.
  auto checkpoint = [&] {
    StateArchive a;
    a.parameters = opt.checkpoint_parameters;
    in.save(a);
    analysis.save(a);
    if (run) run->save(a);
    a.put("loop.steps", (long long)res.steps);
    a.put("loop.last", std::vector<double>{last.t, last.U, last.FT_FN, last.S_tilde, last.v_max});
    a.put("loop.next_snapshot", (long long)next_snapshot);
    a.put("loop.next_periodic", next_periodic);
    a.put("loop.wall_s", wall_before + std::chrono::duration<double>(clock::now() - t0).count());
    a.put("loop.first_break", first_break);
    a.put("loop.done", (long long)res.finished);
    a.put("loop.stop_reason", res.stop_reason);
    writeCheckpoint(a, opt.checkpoint_path);
    ++res.checkpoints;
  };
  if (opt.resume) {
    try {
      const StateArchive& a = *opt.resume;
      in.load(a);
      analysis.load(a);
      if (run) run->load(a);
      res.steps = long(a.integer("loop.steps"));
      const auto& l = a.array("loop.last");
      if (l.size() != 5) throw std::runtime_error("checkpoint: loop.last has another layout");
      last = Sample{l[0], l[1], l[2], l[3], l[4]};
      next_snapshot = std::size_t(a.integer("loop.next_snapshot"));
      next_periodic = a.real("loop.next_periodic");
      wall_before = a.real("loop.wall_s");
      first_break = a.text("loop.first_break");
      res.finished = a.integer("loop.done") != 0;
      if (res.finished) res.stop_reason = a.text("loop.stop_reason");
      finished_before = res.finished;
    } catch (const std::runtime_error& e) {
      throw CheckpointError(e.what());
    }
  } else {
    last = in.observe();
    analysis.add(last);
    if (run) run->addSample(last, 0.0);
  }
  auto snapshotsDue = [&](double U) {
    bool due = false;
    while (next_snapshot < opt.snapshot_U.size() && U >= opt.snapshot_U[next_snapshot]) {
      due = true;
      ++next_snapshot;
    }
    while (U >= next_periodic) {
      due = true;
      next_periodic += opt.snapshot_every;
    }
    if (run && due) run->addSnapshot(snapshot(block, in));
  };
  if (!opt.resume) snapshotsDue(last.U);

  while (!res.finished) {
    in.step();
    const Sample s = in.observe();
    const bool event = analysis.add(s);
    ++res.steps;
    // Store when U advanced, when S~ or F_T/F_N moved, and around every bulk slip.
    if (run && (s.U - last.U >= dU || std::abs(s.S_tilde - last.S_tilde) >= 0.005 ||
                std::abs(s.FT_FN - last.FT_FN) >= 1e-3 || event)) {
      run->addSample(s, in.lastDt());
      last = s;
    }
    snapshotsDue(s.U);
    if (progress) progress(s, analysis, in.steps());

    if (res.steps % 1000 == 0) {
      // Energy blow-up: kinetic energy far above everything that flowed in.
      const Energies e = in.energies();
      if (first_break.empty() && opt.energy_check_tol > 0 && std::abs(e.plate_work) > 0 &&
          e.relativeResidual() > opt.energy_check_tol) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "step %ld (t = %.6g, U/L = %.4g, residual %.3g)", in.steps(),
                      in.t(), s.U / block.design().L, e.relativeResidual());
        first_break = buf;
      }
      const double budget = std::abs(e.initial) + std::abs(e.plate_work) + std::abs(e.pressure_work);
      if (e.kinetic > 10.0 * budget) {
        res.diverged = true;
        res.stop_reason = "diverged: kinetic energy " + std::to_string(e.kinetic) +
                          " exceeds 10x the energy supplied (" + std::to_string(budget) +
                          ") at step " + std::to_string(in.steps()) + ", t = " + std::to_string(in.t());
        break;
      }
    }
    if (in.failed() || !std::isfinite(s.FT_FN) || !std::isfinite(s.v_max) || (res.steps % 1000 == 0 &&
                                                               !in.diagnose().empty())) {
      const std::string d = in.diagnose();
      res.diverged = true;
      res.stop_reason = (in.failed() ? "failed: " : "diverged: ") + (d.empty() ? std::string("F_T/F_N or v_max is not finite at step ") +
                                                       std::to_string(in.steps()) + ", t = " +
                                                       std::to_string(in.t())
                                                 : d);
      break;
    }
    res.stop_reason = stopReason(
        {opt.cycles, opt.stop_when_periodic, opt.u_max, opt.steady_slide_L * block.design().L},
        analysis, s);
    if (!res.stop_reason.empty()) {
      res.finished = true;
      break;
    }
    if (opt.max_steps > 0 && res.steps >= opt.max_steps) {
      res.stop_reason = "reached max-steps";
      break;
    }
    // Boundaries come whether or not a file is written, so a run gives the same
    // numbers with and without checkpoints.
    if (res.steps % in.boundarySteps() == 0) {
      in.checkpointBoundary();
      const bool stop = opt.stop_requested && opt.stop_requested();
      const bool keep = !opt.checkpoint_path.empty();
      const auto now = clock::now();
      if (keep && (stop || (opt.checkpoint_every_s > 0 &&
                            std::chrono::duration<double>(now - last_checkpoint).count() >= opt.checkpoint_every_s))) {
        checkpoint();
        last_checkpoint = now;
      }
      if (stop) {
        res.interrupted = true;
        res.stop_reason = "interrupted at step " + std::to_string(res.steps) +
                          (keep ? " (checkpoint written)" : " (no checkpoint file)");
        break;
      }
    }
  }
  if (run && last.t != in.t() && !res.interrupted) {
    last = in.observe();
    run->addSample(last, in.lastDt());
  }
  if (res.finished && !finished_before && opt.checkpoint_at_end && !opt.checkpoint_path.empty()) checkpoint();
  res.t = in.t();
  res.energy_residual = in.energies().relativeResidual();
  // Judged at the end (early in a run the plate work is tiny and the ratio noisy);
  // where it first broke says where to look.
  if (opt.energy_check_tol > 0 && res.energy_residual > opt.energy_check_tol) {
    char buf[320];
    std::snprintf(buf, sizeof buf, "the energy balance residual %.3g of the plate work exceeds %.3g; it "
                  "first did at %s", res.energy_residual, opt.energy_check_tol,
                  first_break.empty() ? "the end" : first_break.c_str());
    res.energy_warning = buf;
  }
  res.wall_s = wall_before + std::chrono::duration<double>(clock::now() - t0).count();
  return res;
}

}  // namespace groove
