// groove simulate: the 3D FEM stick-slip run (relaxation, then the push).
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>

#include "groove/core/parameter.hpp"
#include "huge_pages.hpp"
#include "log.hpp"
#include "mesh_input.hpp"
#include "simulate_command.hpp"
#include "stop_signals.hpp"
#include "threads.hpp"

namespace groove::app {
namespace {

std::vector<double> parseList(const std::string& name, const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t pos;
      v.push_back(std::stod(item, &pos));
      require(name, pos == item.size(), "'" + item + "' is not a number");
    } catch (const std::logic_error&) {
      throw ParameterError(name, "parameter '" + name + "': '" + item + "' is not a number");
    }
    require(name, v.back(), nonNegative());
  }
  std::sort(v.begin(), v.end());
  return v;
}

// The command line's view of a run: the stage lines, a progress line (redrawn every
// second on a terminal, a line a minute in a log, every ten seconds with -v, so a
// batch run shows where it is), warnings, and SIGINT / SIGTERM as the stop request.
class TerminalObserver : public RunObserver {
 public:
  TerminalObserver(bool quiet, bool json, bool signals, double u_max, double L)
      : quiet_(quiet || quietLog()), tty_(isatty(STDERR_FILENO) && !quiet_), json_(json), signals_(signals),
        u_max_(u_max), L_(L), start_(std::chrono::steady_clock::now()) {
    for (auto& p : lanes_) p.last = start_;
  }
  ~TerminalObserver() override {
    if (drew_) std::fprintf(stderr, "\n");
  }
  void message(int mesh, const std::string& line) override {
    if (quiet_ || (json_ && !tty_)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    endLine();
    logLine("%s%s", tag(mesh), line.c_str());
  }
  void warning(int mesh, const std::string& line) override {
    std::lock_guard<std::mutex> lock(mutex_);
    endLine();
    logLine("groove simulate: warning: %s%s", tag(mesh), line.c_str());
  }
  void progress(int mesh, const Sample& s, const StickSlipAnalysis& a, long steps) override {
    if (quiet_ || (tty_ && mesh == 1)) return;  // a terminal shows the run's own mesh
    std::lock_guard<std::mutex> lock(mutex_);
    Lane& p = lanes_[mesh];
    if (p.steps0 < 0) {  // rates from this process's part of the run (a resume starts late)
      p.steps0 = steps;
      p.U0 = s.U;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - p.last < std::chrono::seconds(tty_ ? 1 : verboseLog() ? 10 : 60)) return;
    p.last = now;
    const double el = std::chrono::duration<double>(now - start_).count();
    const double eta = u_max_ > 0 ? el * (u_max_ - s.U) / std::max(s.U - p.U0, 1e-300) : -1;
    const std::string mu = a.muM() ? std::to_string(*a.muM()).substr(0, 6) : "-";
    const std::string left = eta >= 0 ? std::to_string(int(eta)) + " s" : "-";
    const double rate = (steps - p.steps0) / el;  // (fine meshes take seconds a step: one decimal below 10)
    const int decimals = rate < 10 ? 1 : 0;
    if (tty_)
      std::fprintf(stderr, "\r  %sU/L %.3e  cycles %d  mu_M %s  F_T/F_N %.4f  S~ %.3f  %.*f steps/s  ETA %s   ",
                   tag(mesh), s.U / L_, a.cycles(), mu.c_str(), s.FT_FN, s.S_tilde, decimals, rate, left.c_str());
    else
      logLine("groove simulate: %sU/L %.3e, cycles %d, mu_M %s, F_T/F_N %.4f, S~ %.3f, %.*f steps/s, ETA %s",
              tag(mesh), s.U / L_, a.cycles(), mu.c_str(), s.FT_FN, s.S_tilde, decimals, rate, left.c_str());
    drew_ = tty_;
  }
  bool stopRequested() const override { return signals_ && StopSignals::received() != 0; }

 private:
  struct Lane {
    long steps0 = -1;
    double U0 = 0;
    std::chrono::steady_clock::time_point last;
  };
  static const char* tag(int mesh) { return mesh == 1 ? "[error-estimate mesh] " : ""; }
  void endLine() {
    if (drew_) std::fprintf(stderr, "\n");
    drew_ = false;
  }
  bool quiet_, tty_, json_, signals_;
  double u_max_, L_;
  std::chrono::steady_clock::time_point start_;
  Lane lanes_[2];
  bool drew_ = false;
  std::mutex mutex_;
};

nlohmann::json orNull(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
nlohmann::json orNull(const std::optional<double>& x) { return x ? nlohmann::json(*x) : nlohmann::json(nullptr); }

}  // namespace

void SimulateCommand::setup(CLI::App& cmd) {
  reg_ = std::make_unique<ParamRegistry>(cmd);
  addThreadsOption(cmd, threads_);
  reg_->addConfigOption();
  declare(*reg_);
}

void SimulateCommand::declareWithoutCommandLine() {
  reg_ = std::make_unique<ParamRegistry>();
  declare(*reg_);
}

void SimulateCommand::declare(ParamRegistry& r) {
  addBlockParameters(r, loading_, design_, material_, friction_);
  declareMesh(r);
  declareRelaxation(r);
  declareIntegrator(r);
  declareRunAndOutput(r);
}

void SimulateCommand::declareMesh(ParamRegistry& r) {
  r.add("mesh", "dx", &mesh_.dx,
        "cell size at the contact face and plate edge (0: the default mesh: H/12, or finer "
        "where the pillars need two cells, graded by 1.2 up to H/4)", "length");
  r.add("mesh", "grading", &mesh_.grading, "cell growth ratio away from contact and plate edge",
        "-");
  r.add("mesh", "dx-max", &mesh_.dx_max, "largest graded cell (0: no cap)", "length");
  r.addFlag("mesh", "uniform-y", &mesh_.uniform_y,
            "graded meshes: keep y cells dx (grade z only, the whole contact face at dx)");
  r.addFlag("mesh", "full", &full_,
            "solve the full block (default: the half model x in [0, W/2]; every design is "
            "symmetric about x = W/2)");
  if (auto* o = r.add("mesh", "mesh", &mesh_file_,
        "run this tetrahedral gmsh mesh (.msh 2.2 or 4.1) instead of a generated one: physical "
        "groups volume, contact (z = 0), top, plate, symmetry for a half model (docs/meshes.md); "
        "the mesh fixes L, W, H, nx, phi and depth, and a design flag given must agree with it"))
    o->type_name("FILE");
}

void SimulateCommand::declareRelaxation(ParamRegistry& r) {
  r.add("contact", "normal-contact", &normal_contact_,
        "the contact's normal condition: unilateral (u_z >= 0, a node pulled off the substrate "
        "opens) or bilateral (u_z = 0 always; a node in tension carries no friction)");
  r.add("relaxation", "relax-plate", &relax_plate_,
        "the plate while the block relaxes under P_ext: held (in place, u_y = 0: the block "
        "presses on it, F_T > 0 at U = 0) or free (brought to the relaxed block: no preload; "
        "the push moves each plate node by U from where it relaxed)");
  r.add("relaxation", "relax-friction", &relax_friction_,
        "what holds the contact face while the block relaxes: static (Coulomb at mu_S) or none "
        "(no interfacial shear: the state at rest of the regularised law, eq. mu_v)");
  r.add("relaxation", "relax-time", &explicit_.t_hold,
        "after the relaxation, hold the plate still this long while the block evolves under the "
        "friction law, then push (a dynamic relaxation under the regularised law; 0: none)", "time");
}

void SimulateCommand::declareIntegrator(ParamRegistry& r) {
  r.add("integrator", "integrator", &integrator_,
        "time integrator: implicit (TR-BDF2, adaptive) or explicit (the reference)");
  r.add("integrator", "tol", &implicit_.tol, "implicit: relative local-error tolerance", "-");
  r.add("integrator", "dt-initial", &implicit_.dt_initial, "implicit: first step", "time");
  r.add("integrator", "dt-max", &implicit_.dt_max, "implicit: largest step (0: L 1e-4 / V)", "time");
  r.add("integrator", "dt-min", &implicit_.dt_min,
        "implicit: a step rejected below this size fails the run with a diagnosis", "time");
  r.add("integrator", "newton-tol", &implicit_.newton_tol,
        "implicit: Newton stops at a full step below this times (V + max |v|) (0: tol / 1000)", "-");
  r.add("integrator", "refresh-ratio", &implicit_.refresh_ratio,
        "implicit: refresh the chord Newton's LU when its residual contracts by less than this "
        "(0: when the iterations still needed would cost more than a refresh)", "-");
  r.addFlag("integrator", "double-solves", &double_solves_,
            "implicit: sparse triangular solves in double precision (default: single, for the "
            "stage corrections; the check of that choice)");
  r.add("integrator", "rungs", &implicit_.rungs,
        "implicit: step sizes on the ladder 2^(k/rungs) (one factorization per rung)");
  r.add("integrator", "cache", &implicit_.cache,
        "implicit: factorizations kept in memory (fewer where --memory-limit needs it)");
  r.add("integrator", "reach", &implicit_.reach,
        "implicit: with the cache full, a stage whose step size has no factorization is solved "
        "with the cached one at most this many rungs away (a defect correction converged to the "
        "stage's own solution) until it has spent --reach-budget passes (0: always factorize)");
  r.add("integrator", "reach-budget", &implicit_.reach_budget,
        "implicit: reach passes (stage solves) a step size may spend between its "
        "factorizations (30: about one factorization on coarse meshes; fine meshes whose "
        "cache is cut gain from far more, e.g. 720)");
  r.add("integrator", "face-solver", &implicit_.face_solver,
        "implicit: the contact-face method: dense (chord Newton on a dense LU), krylov (Newton "
        "with GMRES, the dense LU its preconditioner), hodlr (S and the LU in hierarchical low-rank "
        "form, for large faces), or auto (hodlr from 4,000 face unknowns, about z-graded H/32; "
        "dense below)");
  r.add("integrator", "face-tol", &implicit_.face_tol,
        "implicit, hodlr: the compression tolerance of S per block, relative to its largest diagonal "
        "entry, in (0, 0.01)", "-");
  r.add("integrator", "memory-limit", &implicit_.memory_limit_mb,
        "implicit: memory the run may use; its factor cache is cut to fit, and a run that cannot "
        "fit is refused before its first step (0: 85% of what the machine has free)", "MB");
  r.add("integrator", "dt", &explicit_.dt, "explicit: fixed time step (0: the stable step)", "time");
  r.add("integrator", "safety", &explicit_.safety, "fraction of the stable step, 0 < safety <= 1",
        "-");
  r.add("integrator", "t-ramp", &explicit_.t_ramp,
        "time over which the plate accelerates to V (-1: eta_t/E1)", "time");
}

void SimulateCommand::declareRunAndOutput(ParamRegistry& r) {
  r.add("run", "slip-threshold", &slip_threshold_,
        "S~ and S_c count a contact node as slipping above this speed (0: v_e, the end of the "
        "law's static branch, as the paper does; a bulk slip is S~ reaching 1)", "velocity");
  r.add("run", "cycles", &sim_.cycles, "stop after this many bulk slips (0: no bound)");
  r.add("run", "u-max", &sim_.u_max, "stop at this plate displacement (0: no bound)", "length");
  r.add("run", "max-steps", &max_steps_, "stop after this many steps (0: no bound)");
  r.add("run", "periodic-tol", &sim_.analysis.periodic_tol,
        "relative spread of successive mu_M peaks that counts as periodic", "-");
  r.addFlag("run", "no-periodic-stop", &no_periodic_stop_, "run on once periodic");
  r.addFlag("error", "error-estimate", &error_estimate_,
            "run a second mesh (dx times error-ratio, or divided by it where the pillars need "
            "it) and report mu_M and S_c with their estimated discretisation error");
  r.add("error", "error-ratio", &error_ratio_, "mesh ratio of the second run (> 1)", "-");
  r.add("error", "error-order", &error_order_,
        "convergence order p assumed by the estimate |mu_h - mu_rh| / (r^p - 1)", "-");
  r.add("output", "out", &out_, "HDF5 run file (an .xdmf for ParaView is written beside it)");
  r.add("output", "checkpoint", &checkpoint_,
        "checkpoint file (default: the run file + .ckpt; removed when the run file is written)");
  r.add("output", "checkpoint-every", &sim_.checkpoint_every_s,
        "wall time between checkpoints (0: only on SIGINT / SIGTERM, which always write one "
        "and stop the run)", "s");
  r.add("output", "resume", &resume_,
        "continue the run of this checkpoint (RUN.h5 or RUN.h5.ckpt); every input not given is "
        "taken from it, and one given must be the checkpoint's");
  r.add("output", "snapshot-u", &snapshots_,
        "field snapshots at these plate displacements U [length], comma separated");
  r.add("output", "snapshot-every", &sim_.snapshot_every,
        "and a field snapshot every this much U (0: none)", "length");
  r.addFlag("output", "mirror-output", &mirror_output_,
            "write the half model's mesh and fields mirrored about x = W/2 (the whole block, for "
            "ParaView; x components of vectors flipped on the image)");
  r.addFlag("output", "json", &json_, "print one JSON summary object on stdout");
  r.addFlag("output", "check", &check_,
            "validate every input and print them resolved (JSON); run nothing, write nothing");
}


AttributeMap SimulateCommand::resolve() {
  if (!resolved_) {
    validateAll();
    if (resume_state_) checkResume(attributes(), resume_state_->parameters, ckpt_path_);
  }
  resolved_ = true;
  return attributes();
}

// The registry's values and the mesh file's hash ("" for a generated mesh), so that
// the run cache and a resume tell a changed file from the one that was run.
AttributeMap SimulateCommand::attributes() const {
  AttributeMap m = parameterAttributes(*reg_);
  m["mesh_hash"] = mesh_input_.hash;
  return m;
}

// A resume continues the same run: every input that changes what is computed
// (the code version included) must be the checkpoint's.
bool SimulateCommand::whereNotWhat(const std::string& k) {
  return k == "out" || k == "json" || k == "resume" || k == "checkpoint" || k == "checkpoint_every" ||
         k == "check";
}

UnitMap SimulateCommand::units() {
  SimulateCommand c;
  c.declareWithoutCommandLine();
  return parameterUnits(*c.reg_);
}

// --resume alone: every input not given comes from the checkpoint (paths and the
// output format are this invocation's; the cadence of checkpoints is the run's).
void SimulateCommand::adoptResumeInputs() {
  ckpt_path_ = resume_.size() > 5 && resume_.substr(resume_.size() - 5) == ".ckpt" ? resume_ : resume_ + ".ckpt";
  resume_state_ = std::make_unique<StateArchive>(readCheckpoint(ckpt_path_, "resume"));
  reg_->adopt(resume_state_->parameters, [](const std::string& key) {
    return whereNotWhat(key) && key != "checkpoint_every";
  });
}

void SimulateCommand::checkResume(const AttributeMap& now, const AttributeMap& then, const std::string& path) {
  auto text = [](const Attribute& a) {
    return std::visit([](const auto& x) {
      std::ostringstream s;
      s.precision(17);
      s << x;
      return s.str();
    }, a);
  };
  for (const auto& [k, v] : now) {
    if (whereNotWhat(k)) continue;
    auto it = then.find(k);
    if (it == then.end() || it->second != v)
      throw ParameterError("resume", "parameter 'resume': the checkpoint '" + path + "' has " + k + " = " +
                                         (it == then.end() ? std::string("(none)") : text(it->second)) +
                                         ", this run " + text(v) + " (resume with the inputs of the run)");
  }
}

void SimulateCommand::validateAll() {
  reg_->applyConfig();
  if (!resume_.empty()) adoptResumeInputs();
  mesh_.half = !full_;
  if (!mesh_file_.empty()) {
    require("error-estimate", !error_estimate_, "needs a generated mesh (a second mesh of the same family); "
                                                "with --mesh give the second mesh as a run of its own");
    mesh_input_ = readMeshInput(mesh_file_, *reg_, design_);
    mesh_.half = mesh_input_.mesh->half;
  }
  const GrooveDesign g = design_.resolve(*reg_);
  material_.validate();
  friction_.validate();
  loading_.validate();
  if (mesh_file_.empty()) {
    if (mesh_.dx == 0) applyDefaultMesh(g, mesh_, reg_->given("grading"), reg_->given("dx-max"));
    validate(g, mesh_);
  }
  require("integrator", integrator_ == "explicit" || integrator_ == "implicit",
          "must be 'implicit' or 'explicit'");
  require("normal-contact", normal_contact_ == "unilateral" || normal_contact_ == "bilateral",
          "must be 'unilateral' or 'bilateral'");
  require("relax-plate", relax_plate_ == "held" || relax_plate_ == "free", "must be 'held' or 'free'");
  require("relax-friction", relax_friction_ == "static" || relax_friction_ == "none",
          "must be 'static' or 'none'");
  implicit_.single_solves = !double_solves_;
  implicit_.t_ramp = explicit_.t_ramp;  // --t-ramp is the drive's, for either integrator
  require("relax-time", explicit_.t_hold, nonNegative());
  implicit_.t_hold = explicit_.t_hold;
  implicit_.validate();
  require("slip-threshold", slip_threshold_ >= 0 && slip_threshold_ < friction_.vc,
          "must be in [0, vc): a bulk slip is every node above it, and nodes reach v_c only in a fast slip");
  require("max-steps", max_steps_ >= 0, "must be >= 0");
  require("cycles", sim_.cycles >= 0, "must be >= 0");
  require("u-max", sim_.u_max, nonNegative());
  require("cycles", sim_.cycles > 0 || sim_.u_max > 0 || max_steps_ > 0 || !no_periodic_stop_,
          "a run needs a bound: cycles, u-max, max-steps or the periodic stop");
  require("safety", explicit_.safety, Range{0.0, 1.0, true, false});
  require("dt", explicit_.dt, nonNegative());
  sim_.snapshot_U = parseList("snapshot-u", snapshots_);
  require("snapshot-every", sim_.snapshot_every, nonNegative());
  sim_.max_steps = max_steps_;
  sim_.stop_when_periodic = !no_periodic_stop_;
  sim_.analysis.v_rapid = 5.0 * loading_.V;
  sim_.analysis.validate();
  require("checkpoint-every", sim_.checkpoint_every_s, nonNegative());
  require("mirror-output", !(mirror_output_ && !mesh_.half),
          "mirrors the half model; with --full or a full --mesh the mesh is the whole block already");
  if (!resume_.empty() && out_.empty()) out_ = ckpt_path_.substr(0, ckpt_path_.size() - 5);
  if (!out_.empty()) requireWritable("out", out_);
  if (checkpoint_.empty() && !out_.empty()) checkpoint_ = resume_.empty() ? out_ + ".ckpt" : ckpt_path_;
  if (!checkpoint_.empty()) requireWritable("checkpoint", checkpoint_);
  require("error-ratio", error_ratio_, Range{1.0, 4.0, true, false});
  require("error-order", error_order_, Range{0.25, 4.0, true, true});
  if (error_estimate_) {
    require("error-estimate", sim_.stop_when_periodic || sim_.cycles > 0,
            "needs bulk slips to compare: the periodic stop or cycles");
    second_ = mesh_;
    second_.dx = mesh_.dx * error_ratio_;
    try {
      validate(g, second_);
      require("error-ratio", second_.dx <= g.H / 2, "coarse mesh too coarse");
    } catch (const ParameterError&) {
      second_.dx = mesh_.dx / error_ratio_;  // the pillars need the finer one
      validate(g, second_);
    }
  }
}

RunSpec SimulateCommand::spec() const {
  RunSpec s;
  s.design = design_.resolve(*reg_);
  s.material = material_;
  s.friction = friction_;
  s.loading = loading_;
  s.mesh = mesh_;
  s.given_mesh = mesh_input_.mesh;
  s.relaxation.plate = relax_plate_ == "free" ? RelaxedPlate::Free : RelaxedPlate::Held;
  s.relaxation.friction = relax_friction_ == "none" ? RelaxedFriction::None : RelaxedFriction::Static;
  s.slip_threshold = slip_threshold_;
  s.normal_contact = normal_contact_ == "bilateral" ? NormalContactKind::Bilateral : NormalContactKind::Unilateral;
  s.integrator = integrator_ == "explicit" ? IntegratorKind::Explicit : IntegratorKind::Implicit;
  s.implicit_options = implicit_;
  s.explicit_options = explicit_;
  s.sim = sim_;
  s.error.enabled = error_estimate_;
  s.error.mesh = second_;
  s.error.order = error_order_;
  s.out = out_;
  s.checkpoint = checkpoint_;
  s.resume = resume_state_.get();
  s.parameters = attributes();
  s.parameter_units = parameterUnits(*reg_);
  s.mirror_output = mirror_output_;
  s.check_resume = [now = s.parameters](const StateArchive& a, const std::string& path) {
    checkResume(now, a.parameters, path);
  };
  return s;
}

int SimulateCommand::run() {
  // 1. Everything validated before any work.
  const AttributeMap resolved = resolve();
  applyThreads(threads_);
  if (reg_->writeConfigRequested()) {
    reg_->writeConfig();
    return 0;
  }
  if (check_) {
    std::cout << toJson(resolved).dump(2) << "\n";
    return 0;
  }
  // 2. The run. With checkpoints, SIGINT / SIGTERM are caught from here on: during
  // the meshing and the relaxation (minutes on fine meshes) a signal ends the run
  // cleanly after them (there is no state to keep yet), later at the next
  // checkpoint boundary.
  std::optional<StopSignals> signals;
  if (!checkpoint_.empty()) signals.emplace();
  const RunSpec s = spec();
  if (resume_state_ && !quiet_ && (!json_ || isatty(STDERR_FILENO)))
    logLine("resuming from %s", ckpt_path_.c_str());
  if (verboseLog())
    for (const auto& [k, v] : resolved) logDetail("input %s = %s", k.c_str(), toJson(AttributeMap{{k, v}})[k].dump().c_str());
  RunResult r;
  {
    TerminalObserver observer(quiet_, json_, signals.has_value(), sim_.u_max, s.design.L);
    r = simulate(s, &observer);
  }
  if (r.stopped_before_push) {
    std::fprintf(stderr, "groove simulate: interrupted before the push started (nothing to resume; "
                 "run it again)\n");
    return 128 + StopSignals::received();
  }
  if (r.interrupted) {
    const std::string why = r.first.sim.interrupted ? r.first.sim.stop_reason : r.second->sim.stop_reason;
    std::fprintf(stderr, "groove simulate: %s%s; continue with --resume %s\n",
                 r.first.sim.interrupted ? "" : "the error estimate's second mesh was ", why.c_str(),
                 checkpoint_.c_str());
    return 128 + StopSignals::received();
  }
  // 3. Report.
  report(r);
  if (r.diverged) {
    std::cerr << "groove simulate: " << r.first.sim.stop_reason << "\n";
    return kExitFailure;
  }
  return 0;
}

void SimulateCommand::report(const RunResult& r) const {
  const nlohmann::json j = summary(r);
  if (j.contains("implicit"))
    logDetail("implicit: %s", j["implicit"].dump().c_str());
  if (json_)
    std::cout << j.dump(2) << "\n";
  else if (!quiet_)
    printSummary(r, j);
}

namespace {

// The implicit integrator's counts and times, and the run's memory.
void implicitSummary(const MeshRunResult& m, nlohmann::json& j) {
  const ImplicitStats& is = m.implicit_stats;
  j["implicit"] = {{"accepted", is.accepted}, {"rejected", is.rejected},
                   {"newton_iterations", is.newton_iterations},
                   {"factorizations", is.factorizations},
                   {"factorizations_ahead", is.factorizations_ahead}, {"lu", is.lu},
                   {"contact_switches", is.contact_switches},
                   {"stages", is.stages}, {"solves", is.solves},
                   {"face_solver", m.face_solver}, {"krylov_iterations", is.krylov_iterations},
                   {"reached_stages", is.reached_stages}, {"reach_iterations", is.reach_iterations},
                   {"reach_fallbacks", is.reach_fallbacks},
                   {"seconds", {{"factor", is.t_factor}, {"factor_wait", is.t_factor_wait},
                                {"lu", is.t_lu}, {"newton", is.t_newton},
                                {"solve", is.t_solve}, {"step", is.t_step}}}};
  j["memory"] = {{"estimate_mb", m.memory.estimateMB()}, {"peak_rss_mb", m.peak_rss_mb},
                 {"limit_mb", m.memory.limit_mb}, {"factor_mb", m.memory.factor_mb},
                 {"cache", m.memory.cache}};
  // What an accepted step costs (rejected tries included), in solves with a cached factor.
  if (is.solves > 0 && is.accepted > 0 && is.t_solve > 0)
    j["implicit"]["step_cost_solves"] = (is.t_step / is.accepted) / (is.t_solve / is.solves);
}

}  // namespace

nlohmann::json SimulateCommand::summary(const RunResult& r) const {
  const MeshRunResult& m = r.first;
  const Energies& e = m.energies;
  nlohmann::json j;
  if (error_estimate_) {
    const MeshRunResult* s2 = r.second ? &*r.second : nullptr;
    j["mu_M_error"] = orNull(r.mu_M_error);
    j["S_c_error"] = orNull(r.S_c_error);
    j["error_estimate"] = {{"dx", mesh_.dx}, {"dx_second", second_.dx},
                           {"mu_M_second", s2 ? orNull(s2->mu_M) : nlohmann::json(nullptr)},
                           {"S_c_second", s2 ? orNull(s2->S_c) : nlohmann::json(nullptr)},
                           {"order", error_order_},
                           {"wall_s_second", s2 && !r.diverged ? orNull(s2->sim.wall_s) : nlohmann::json(nullptr)}};
  }
  j["stop_reason"] = m.sim.stop_reason;
  j["energy_warning"] = m.sim.energy_warning;
  j["finished"] = m.sim.finished;
  j["diverged"] = m.sim.diverged;
  j["steps"] = m.sim.steps;
  j["wall_s"] = m.sim.wall_s;
  // What the solver's loops ran on: the run's OpenMP threads (meshing must not change
  // them) and the cap main() sets on every team.
  j["threads"] = {{"openmp", m.threads}, {"limit", omp_get_thread_limit()}};
  j["huge_pages"] = hugePagesAsked();  // (main() asks unless told not to)
  j["integrator"] = integrator_;
  if (integrator_ == "explicit") {
    j["dt"] = m.dt;
    j["stable_dt"] = {{"bulk", m.stable.bulk}, {"friction", m.stable.friction}};
  } else {
    implicitSummary(m, j);
  }
  j["nodes"] = m.nodes;
  j["tetrahedra"] = m.tetrahedra;
  j["half"] = mesh_.half;
  if (!mesh_file_.empty()) j["mesh"] = {{"file", mesh_file_}, {"hash", mesh_input_.hash}};
  j["relaxation"] = {{"iterations", m.relaxed.iterations}, {"unsettled", m.relaxed.unsettled},
                     {"slipping", m.relaxed.slipping}, {"open", m.relaxed.open},
                     {"FT_FN", m.relaxation_FT_FN}};
  j["cycles"] = m.cycles;
  j["periodic"] = m.periodic;
  j["mu_M"] = orNull(m.mu_M);
  j["S_c"] = orNull(m.S_c);
  j["energy"] = {{"kinetic", e.kinetic}, {"elastic", e.elastic}, {"viscous", e.viscous},
                 {"friction", e.friction}, {"plate_work", e.plate_work},
                 {"pressure_work", e.pressure_work}, {"contact_work", e.contact_work},
                 {"relative_residual", e.relativeResidual()}};
  for (const auto& ev : m.events)
    j["events"].push_back({{"U", ev.U}, {"mu_peak", ev.mu_peak}, {"S_c", ev.S_c},
                           {"S_onset", ev.S_onset}, {"brp_count", ev.brp_count}});
  if (!out_.empty()) j["out"] = out_;
  return j;
}

void SimulateCommand::printSummary(const RunResult& r, const nlohmann::json& j) const {
  const MeshRunResult& m = r.first;
  const double L = design_.design.L;
  std::printf("%s after %ld steps, %.1f s: cycles %d, periodic %s, mu_M %s, S_c %s\n",
              m.sim.stop_reason.c_str(), m.sim.steps, m.sim.wall_s, m.cycles, m.periodic ? "yes" : "no",
              j["mu_M"].dump().c_str(), j["S_c"].dump().c_str());
  for (const auto& ev : m.events)
    std::printf("  bulk slip at U/L = %.4e: mu_peak %.5f, S_c %.4f\n", ev.U / L, ev.mu_peak, ev.S_c);
  std::printf("  energy balance residual %.2e of the plate work\n", m.energies.relativeResidual());
  if (error_estimate_)
    std::printf("  mu_M = %s +- %.2g (discretisation, from dx = %.4g and %.4g, order %.2g)\n",
                j["mu_M"].dump().c_str(), r.mu_M_error, mesh_.dx, second_.dx, error_order_);
}

std::unique_ptr<Command> makeSimulateCommand() { return std::make_unique<SimulateCommand>(); }

}  // namespace groove::app
