#pragma once
// runStickSlip: the time loop of `groove simulate`, the same for every integrator.
// Each accepted step feeds the StickSlipAnalysis; samples go to the run file when
// something changed (so a million quiet explicit steps do not fill the disk);
// the run stops on the first of: the requested bulk slips, periodic stick-slip,
// u-max, max-steps, divergence (with a diagnosis), or a stop request.
#include <functional>
#include <string>
#include <vector>

#include "groove/core/stick_slip.hpp"
#include "groove/runfile/checkpoint.hpp"
#include "groove/runfile/run_file.hpp"
#include "groove/solver/block.hpp"
#include "groove/solver/energies.hpp"
#include "groove/solver/integrator.hpp"

namespace groove {

struct SimulationOptions {
  int cycles = 0;                 ///< stop after this many bulk slips (0: no bound)
  bool stop_when_periodic = true;
  double u_max = 0;               ///< 0: no bound
  double steady_slide_L = 0.02;   ///< steady-sliding stop after this U / L in one slip (0: off)
  long max_steps = 0;             ///< 0: no bound
  double sample_dU = 0;           ///< store a sample at least every sample_dU of U (0: L 1e-5)
  std::vector<double> snapshot_U;  ///< field snapshots at these plate displacements
  double snapshot_every = 0;       ///< and every this much U (0: none)
  double energy_check_tol = 0.01;  ///< reported, and a run whose balance breaks 100x stops
  StickSlipOptions analysis{};     ///< v_rapid 0 means 5 V
  // Checkpoints: the whole state, at the integrator's boundaries (every
  // boundarySteps() steps, counted from the start) once checkpoint_every_s of wall
  // time passed since the last, and at the first boundary after stop_requested()
  // returned true (a signal, a cancelled speculative run; the run then stops). A resumed run
  // is bit for bit the run that went on: the boundaries do not depend on files.
  std::string checkpoint_path;          ///< empty: none
  double checkpoint_every_s = 60;       ///< 0: only on a stop request
  AttributeMap checkpoint_parameters;   ///< stored in each checkpoint
  std::function<bool()> stop_requested;  ///< empty: never
  const StateArchive* resume = nullptr; ///< continue from this checkpoint
  /// Also write a checkpoint when the run finishes: a command with more to do after
  /// it (--error-estimate's second mesh) resumes from there without redoing it; a
  /// resume from that checkpoint takes no step and returns the finished run.
  bool checkpoint_at_end = false;
};

struct SimulationResult {
  std::string stop_reason;
  bool finished = false, diverged = false, interrupted = false;
  long checkpoints = 0;  ///< written by this process
  long steps = 0;
  double wall_s = 0, t = 0;  ///< wall_s: of the whole run, resumed parts included
  double energy_residual = 0;  ///< relative, at the end
  /// When the energy balance misses by more than energy_check_tol at the end: by
  /// how much, and the step, time and plate displacement where it first did (empty
  /// when it held).
  std::string energy_warning;
};

using ProgressFn = std::function<void(const Sample&, const StickSlipAnalysis&, long steps)>;

SimulationResult runStickSlip(const BlockModel& block, Integrator& integrator,
                              const SimulationOptions& opt, StickSlipAnalysis& analysis,
                              RunFile* run, const ProgressFn& progress = {});

/// Nodal fields of the current state for a snapshot: displacement, velocity,
/// acceleration (volume) and slip_velocity, p, sigma_f_over_p (contact nodes).
FieldSnapshot snapshot(const BlockModel& block, const Integrator& integrator);

}  // namespace groove
