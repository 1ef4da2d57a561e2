#pragma once
// simulate(): one 3D FEM stick-slip run of a design, the whole of `groove simulate`
// as a library call: the mesh, the block model, the relaxation, the chosen
// integrator, the push until the bounds of SimulationOptions, optionally the same
// run on a second mesh for the discretisation error (side by side when the thread
// budget allows), checkpoints and the run file. The command line, the run cache
// and the design loop all start their runs here; an observer sees the progress
// and can stop the run (it then stops at its next checkpoint boundary, with a
// checkpoint, and a later call with `resume` continues it bit for bit).
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "groove/core/design.hpp"
#include "groove/core/physics.hpp"
#include "groove/geometry/generator.hpp"
#include "groove/solver/explicit_integrator.hpp"
#include "groove/solver/implicit_integrator.hpp"
#include "groove/solver/relaxation.hpp"
#include "groove/solver/simulation.hpp"

namespace groove {

enum class IntegratorKind { Implicit, Explicit };

/// The second mesh of the error estimate and the convergence order assumed for
/// |mu_h - mu_h'| (Richardson).
struct ErrorEstimateSpec {
  bool enabled = false;
  MeshOptions mesh;   ///< the second mesh (dx: the first's times or divided by the ratio)
  double order = 1.0; ///< convergence order p
};

struct RunSpec {
  GrooveDesign design;
  Material material;
  Friction friction;
  Loading loading;
  MeshOptions mesh;
  /// A mesh to run instead of generating one from `mesh` (simulate --mesh FILE.msh,
  /// read by readBlockMesh); `design` must then be the one it fixes (measureDesign).
  /// No error estimate: a second mesh of the same family cannot be made from it.
  std::shared_ptr<const Mesh> given_mesh;
  RelaxationOptions relaxation;  ///< the plate and the friction during the relaxation
  double slip_threshold = 0;     ///< S~ counts nodes faster than this (0: the law's v_e)
  NormalContactKind normal_contact = NormalContactKind::Unilateral;
  IntegratorKind integrator = IntegratorKind::Implicit;
  ImplicitOptions implicit_options;
  ExplicitOptions explicit_options;
  /// Bounds, analysis, checkpoint cadence and snapshots; its checkpoint path,
  /// parameters, resume and stop request are set by simulate() from the fields below.
  SimulationOptions sim;
  ErrorEstimateSpec error;
  std::string out;         ///< run file (empty: none; the XDMF is written beside it)
  std::string checkpoint;  ///< checkpoint file (empty: none); the second mesh's is this + ".second"
  /// Continue the first mesh's run from this checkpoint (the caller checks that it fits
  /// the inputs); the second mesh then resumes from its own checkpoint where one exists,
  /// checked by check_resume (which throws ParameterError when it does not fit).
  const StateArchive* resume = nullptr;
  std::function<void(const StateArchive&, const std::string& path)> check_resume;
  AttributeMap parameters; ///< the resolved inputs, recorded in /parameters and every checkpoint
  UnitMap parameter_units; ///< /parameters/units of the run file
  bool mirror_output = false; ///< a half model's run file holds the mirrored whole block
  int threads = 0;         ///< OpenMP threads for the run (0: the caller's count)
};

/// Receives a run's progress; called from the threads that run the meshes, so
/// an implementation shared by concurrent runs must be thread-safe. `mesh` is 0 for
/// the run's own mesh, 1 for the error estimate's second mesh.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /// A mesh's run begins (its bounds are spec.sim's; `mesh` 1 runs spec.error.mesh).
  virtual void start(int /*mesh*/, const RunSpec& /*spec*/) {}
  /// One line on a finished stage ("mesh: ...", "relaxation: ...", warnings).
  virtual void message(int /*mesh*/, const std::string& /*line*/) {}
  /// Something the user should know although the run went on (relaxation not settled,
  /// energy balance missed, factor cache thrashing).
  virtual void warning(int /*mesh*/, const std::string& /*line*/) {}
  /// Every 64 accepted steps: the last sample, the analysis so far, the steps taken.
  virtual void progress(int /*mesh*/, const Sample&, const StickSlipAnalysis&, long /*steps*/) {}
  /// Polled between steps: true stops the run at its next checkpoint boundary.
  virtual bool stopRequested() const { return false; }
};

/// What one mesh's run gave.
struct MeshRunResult {
  SimulationResult sim;
  double dx = 0;
  long nodes = 0, tetrahedra = 0, contact_nodes = 0;
  RelaxationResult relaxed;   ///< its displacement is the push's start
  double relaxation_FT_FN = 0;
  std::optional<double> mu_M, S_c;
  int cycles = 0;
  bool periodic = false;
  std::vector<BulkSlip> events;
  Energies energies;
  ImplicitStats implicit_stats;  ///< the implicit integrator's counters (zero for explicit)
  MemoryPlan memory;             ///< the implicit integrator's memory plan (zero for explicit)
  std::string face_solver;       ///< the implicit integrator's face method (auto resolved)
  double peak_rss_mb = 0;        ///< the process's peak resident memory when this mesh finished
  StableStep stable;             ///< the explicit integrator's stable step (zero for implicit)
  double dt = 0;                 ///< the explicit step (0 for implicit)
  int threads = 0;               ///< OpenMP threads it ran on
  bool stopped_before_push = false;  ///< a stop request came before its push began
};

struct RunResult {
  MeshRunResult first;
  std::optional<MeshRunResult> second;  ///< the error estimate's mesh, when asked for
  double mu_M_error = NAN, S_c_error = NAN;  ///< discretisation error estimates (NaN: none)
  bool interrupted = false;  ///< stopped on request; the checkpoints hold the state
  bool diverged = false;
  /// Set when the run stopped before its push (a stop request during the meshing or
  /// the relaxation): nothing to resume, nothing written.
  bool stopped_before_push = false;
};

/// The discretisation error of mu_h (Richardson with order p) from the same run on a
/// second mesh: |mu_h - mu_h'| / (r^p - 1) when that mesh is the coarser (dx' = r dx),
/// r^p / (r^p - 1) times the difference when it is the finer. NaN when either is missing.
double richardsonError(double dx, double dx_second, double order, std::optional<double> mu,
                       std::optional<double> mu_second);

/// Runs the spec. Throws ParameterError for inputs that do not fit (a checkpoint of
/// another run: "resume"), CheckpointError never (it becomes ParameterError("resume")).
RunResult simulate(const RunSpec& spec, RunObserver* observer = nullptr);

}  // namespace groove
