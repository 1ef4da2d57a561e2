// groove simulate: the 3D FEM stick-slip run (relaxation, then the push).
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <tuple>

#include "command.hpp"
#include "common.hpp"
#include "groove/geometry/generator.hpp"
#include "groove/geometry/parameter.hpp"
#include "groove/solver/explicit_integrator.hpp"
#include "groove/solver/implicit_integrator.hpp"
#include "groove/solver/relaxation.hpp"
#include "groove/solver/simulation.hpp"

namespace groove::app {
namespace {

// SIGINT / SIGTERM while a run with checkpoints goes: the step in progress ends,
// a checkpoint is written and the run stops (exit status 128 + the signal).
volatile std::sig_atomic_t g_signal = 0;
extern "C" void onSignal(int sig) { g_signal = sig; }

class SignalGuard {
 public:
  SignalGuard() {
    g_signal = 0;
    old_int_ = std::signal(SIGINT, onSignal);
    old_term_ = std::signal(SIGTERM, onSignal);
  }
  ~SignalGuard() {
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
  }

 private:
  void (*old_int_)(int);
  void (*old_term_)(int);
};

// Inputs that say where a run goes, not what it computes: a resume may differ in them.
bool whereNotWhat(const std::string& k) {
  return k == "out" || k == "json" || k == "resume" || k == "checkpoint" || k == "checkpoint-every" ||
         k == "check";
}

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

class SimulateCommand : public Command {
 public:
  void setup(CLI::App& cmd) override {
    reg_ = std::make_unique<ParamRegistry>(cmd);
    auto& r = *reg_;
    r.addConfigOption();
    addBlockParameters(r, loading_, design_, material_, friction_);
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
    r.add("integrator", "cache", &implicit_.cache, "implicit: factorizations kept in memory");
    r.add("integrator", "dt", &explicit_.dt, "explicit: fixed time step (0: the stable step)", "time");
    r.add("integrator", "safety", &explicit_.safety, "fraction of the stable step, 0 < safety <= 1",
          "-");
    r.add("integrator", "t-ramp", &explicit_.t_ramp,
          "time over which the plate accelerates to V (-1: eta_t/E1)", "time");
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
          "continue the run of this checkpoint (RUN.h5 or RUN.h5.ckpt); every other input must "
          "be the checkpoint's");
    r.add("output", "snapshot-u", &snapshots_,
          "field snapshots at these plate displacements U [length], comma separated");
    r.add("output", "snapshot-every", &sim_.snapshot_every,
          "and a field snapshot every this much U (0: none)", "length");
    r.addFlag("output", "json", &json_, "print one JSON summary object on stdout");
    r.addFlag("output", "check", &check_,
              "validate every input and print them resolved (JSON); run nothing, write nothing");
  }

  void setQuiet(bool q) override { quiet_ = q; }

  AttributeMap resolve() override {
    if (!resolved_) {
      validateAll();
      if (resume_state_) checkResume(parameterAttributes(*reg_), resume_state_->parameters, ckpt_path_);
    }
    resolved_ = true;
    return parameterAttributes(*reg_);
  }

  // A resume continues the same run: every input that changes what is computed
  // (the code version included) must be the checkpoint's.
  static void checkResume(const AttributeMap& now, const AttributeMap& then, const std::string& path) {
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

  void validateAll() {
    reg_->applyConfig();
    mesh_.half = !full_;
    const GrooveDesign g = design_.resolve(*reg_);
    material_.validate();
    friction_.validate();
    loading_.validate();
    if (mesh_.dx == 0) applyDefaultMesh(g, mesh_, reg_->given("grading"), reg_->given("dx-max"));
    validate(g, mesh_);
    require("integrator", integrator_ == "explicit" || integrator_ == "implicit",
            "must be 'implicit' or 'explicit'");
    implicit_.single_solves = !double_solves_;
    implicit_.validate();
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
    if (!resume_.empty()) {
      ckpt_path_ = resume_.size() > 5 && resume_.substr(resume_.size() - 5) == ".ckpt" ? resume_ : resume_ + ".ckpt";
      if (out_.empty()) out_ = ckpt_path_.substr(0, ckpt_path_.size() - 5);
      resume_state_ = std::make_unique<StateArchive>(StateArchive::read(ckpt_path_, "resume"));
    }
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

  // The second mesh of --error-estimate: the same run, nothing written but its own
  // checkpoint (the first's name + ".second"), so that an interrupted estimate resumes
  // where it stopped; the first mesh's finished run waits in its checkpoint meanwhile.
  std::string secondCheckpoint() const { return checkpoint_.empty() ? "" : checkpoint_ + ".second"; }
  SimulationResult secondMesh(const GrooveDesign& g, double& mu, double& sc) const {
    const BlockModel block(generateMesh(g, second_), g, material_, friction_, loading_);
    const RelaxationResult relaxed = relax(block);
    std::unique_ptr<Integrator> in;
    if (integrator_ == "explicit") in = std::make_unique<ExplicitIntegrator>(block, relaxed, explicit_);
    else in = std::make_unique<ImplicitIntegrator>(block, relaxed, implicit_);
    SimulationOptions opt = sim_;
    opt.checkpoint_path = secondCheckpoint();
    opt.checkpoint_at_end = false;
    opt.resume = nullptr;
    std::unique_ptr<StateArchive> state;
    if (resume_state_ && !opt.checkpoint_path.empty() && std::filesystem::exists(opt.checkpoint_path)) {
      state = std::make_unique<StateArchive>(StateArchive::read(opt.checkpoint_path, "resume"));
      checkResume(parameterAttributes(*reg_), state->parameters, opt.checkpoint_path);
      opt.resume = state.get();
    }
    StickSlipAnalysis a(sim_.analysis);
    SimulationResult res;
    try {
      res = runStickSlip(block, *in, opt, a, nullptr, [](const Sample&, const StickSlipAnalysis&, long) {});
    } catch (const CheckpointError& e) {
      throw ParameterError("resume", std::string("parameter 'resume': ") + e.what());
    }
    mu = a.muM().value_or(NAN);
    sc = a.Sc().value_or(NAN);
    return res;
  }

  int run() override {
    // 1. Everything validated before any work.
    const AttributeMap resolved = resolve();
    if (check_) {
      std::cout << toJson(resolved).dump(2) << "\n";
      return 0;
    }
    const GrooveDesign g = design_.resolve(*reg_);

    // 2. Mesh, model, relaxation.
    const bool tty = isatty(STDERR_FILENO) && !quiet_;
    auto say = [&](const std::string& s) {
      if (!quiet_ && (!json_ || tty)) std::fprintf(stderr, "%s\n", s.c_str());
    };
    // With checkpoints, SIGINT / SIGTERM are caught from here on: during the meshing
    // and the relaxation (minutes on fine meshes) a signal ends the run cleanly after
    // them (there is no state to keep yet), later at the next checkpoint boundary.
    std::optional<SignalGuard> signals;
    if (!checkpoint_.empty()) {
      signals.emplace();
      sim_.stop_request = &g_signal;
    }
    const BlockModel block(generateMesh(g, mesh_), g, material_, friction_, loading_);
    say("mesh: " + std::to_string(block.mesh().numNodes()) + " nodes, " +
        std::to_string(block.mesh().numTets()) + " tetrahedra" + (mesh_.half ? " (half model)" : ""));
    const RelaxationResult relaxed = relax(block);
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "relaxation: %d iterations, %d of %zu contact nodes slip, %d open; "
                  "F_T/F_N at U = 0: %.4f", relaxed.iterations, relaxed.slipping,
                  block.contact().nodes.size(), relaxed.open,
                  relaxed.plate_force / block.normalForce());
    say(buf);
    if (g_signal && signals) {
      std::fprintf(stderr, "groove simulate: interrupted before the push started (nothing to resume; "
                   "run it again)\n");
      return 128 + int(g_signal);
    }
    if (relaxed.unsettled)
      std::fprintf(stderr, "groove simulate: warning: the relaxation's stick/slip sets cycled; %d contact "
                   "nodes were still flipping (the push starts from the last equilibrium)\n", relaxed.unsettled);
    std::unique_ptr<Integrator> integrator;
    StableStep st;
    double dt_report = 0;
    if (integrator_ == "explicit") {
      auto ex = std::make_unique<ExplicitIntegrator>(block, relaxed, explicit_);
      st = ex->stable();
      dt_report = ex->dt();
      std::snprintf(buf, sizeof buf,
                    "explicit dt = %.4g (stable: bulk %.4g [omega_max %.4g, damping %.4g], "
                    "friction %.4g; safety %.2f)", ex->dt(), st.bulk, st.omega_max, st.damping,
                    st.friction, explicit_.safety);
      integrator = std::move(ex);
    } else {
      auto im = std::make_unique<ImplicitIntegrator>(block, relaxed, implicit_);
      std::snprintf(buf, sizeof buf, "implicit TR-BDF2, tol %.2g, first dt %.3g", implicit_.tol,
                    implicit_.dt_initial);
      integrator = std::move(im);
    }
    say(buf);
    Integrator& in = *integrator;

    // 3. The push.
    RunFile runfile;
    StickSlipAnalysis analysis(sim_.analysis);
    auto last = std::chrono::steady_clock::now();
    const auto start = last;
    long steps0 = -1;
    double U0 = 0;
    // On a terminal a status line redrawn every second; in a log (stderr not a
    // terminal, --json or not) a line a minute, so a batch run shows where it is.
    auto progress = [&](const Sample& s, const StickSlipAnalysis& a, long steps) {
      if (quiet_ || steps % 64) return;
      if (steps0 < 0) {  // rates from this process's part of the run (a resume starts late)
        steps0 = steps;
        U0 = s.U;
      }
      const auto now = std::chrono::steady_clock::now();
      if (now - last < std::chrono::seconds(tty ? 1 : 60)) return;
      last = now;
      const double el = std::chrono::duration<double>(now - start).count();
      const double eta = sim_.u_max > 0 ? el * (sim_.u_max - s.U) / std::max(s.U - U0, 1e-300) : -1;
      std::fprintf(stderr,
                   tty ? "\r  U/L %.3e  cycles %d  mu_M %s  F_T/F_N %.4f  S~ %.3f  %.0f steps/s  ETA %s   "
                       : "groove simulate: U/L %.3e, cycles %d, mu_M %s, F_T/F_N %.4f, S~ %.3f, %.0f steps/s, ETA %s\n",
                   s.U / g.L, a.cycles(), a.muM() ? std::to_string(*a.muM()).substr(0, 6).c_str() : "-",
                   s.FT_FN, s.S_tilde, (steps - steps0) / el,
                   eta >= 0 ? (std::to_string(int(eta)) + " s").c_str() : "-");
    };
    sim_.checkpoint_path = checkpoint_;
    sim_.checkpoint_parameters = parameterAttributes(*reg_);
    sim_.resume = resume_state_.get();
    sim_.checkpoint_at_end = error_estimate_;
    if (error_estimate_ && !resume_state_ && !checkpoint_.empty()) {  // a fresh run: no old second half
      std::error_code ec;
      std::filesystem::remove(secondCheckpoint(), ec);
    }
    if (resume_state_) say("resuming from " + ckpt_path_);
    SimulationResult res;
    try {
      res = runStickSlip(block, in, sim_, analysis, out_.empty() ? nullptr : &runfile, progress);
    } catch (const CheckpointError& e) {
      throw ParameterError("resume", std::string("parameter 'resume': ") + e.what());
    }
    if (tty) std::fprintf(stderr, "\n");
    if (!res.energy_warning.empty()) std::fprintf(stderr, "groove simulate: warning: %s\n", res.energy_warning.c_str());
    if (integrator_ != "explicit") {
      // A cache smaller than the step-size rungs a run visits refactorizes all the time
      // (measured: graded H/32 with --cache 16, 2,036 factorizations in 4,800 steps,
      // 90% of the run); a run normally needs a few dozen.
      const auto& is = static_cast<const ImplicitIntegrator&>(in).stats();
      if (is.factorizations > 4L * implicit_.cache && is.factorizations * 20L > is.accepted)
        std::fprintf(stderr, "groove simulate: warning: %ld factorizations in %ld steps: the factor cache "
                     "(--cache %d) is smaller than the step sizes this run visits; a larger one would be "
                     "faster (each cached factor holds the sparse factor and the dense face blocks)\n",
                     long(is.factorizations), long(is.accepted), implicit_.cache);
    }
    if (res.interrupted) {
      std::fprintf(stderr, "groove simulate: %s; continue with --resume %s\n", res.stop_reason.c_str(),
                   checkpoint_.c_str());
      return 128 + int(g_signal);
    }

    // 4. The error estimate from the second mesh (Richardson with order p).
    double mu_err = NAN, sc_err = NAN, mu2 = NAN, sc2 = NAN, wall2 = NAN;
    if (error_estimate_ && !res.diverged) {
      say("error estimate: the same run at dx = " + std::to_string(second_.dx));
      const SimulationResult res2 = secondMesh(g, mu2, sc2);
      if (res2.interrupted) {
        std::fprintf(stderr, "groove simulate: the error estimate's second mesh was %s; continue with "
                     "--resume %s\n", res2.stop_reason.c_str(), checkpoint_.c_str());
        return 128 + int(g_signal);
      }
      wall2 = res2.wall_s;
      const double rp = std::pow(error_ratio_, error_order_);
      // The error of this run's value: /(r^p - 1) when the second mesh is the
      // coarser, r^p/(r^p - 1) when it is the finer.
      const double f = second_.dx > mesh_.dx ? 1.0 / (rp - 1.0) : rp / (rp - 1.0);
      if (analysis.muM()) mu_err = f * std::abs(*analysis.muM() - mu2);
      if (analysis.Sc()) sc_err = f * std::abs(*analysis.Sc() - sc2);
    }

    // 5. Report.
    const Energies e = in.energies();
    nlohmann::json j;
    auto orNull = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
    if (error_estimate_) {
      j["mu_M_error"] = orNull(mu_err);
      j["S_c_error"] = orNull(sc_err);
      j["error_estimate"] = {{"dx", mesh_.dx}, {"dx_second", second_.dx}, {"mu_M_second", orNull(mu2)},
                             {"S_c_second", orNull(sc2)}, {"order", error_order_},
                             {"wall_s_second", orNull(wall2)}};
    }
    j["stop_reason"] = res.stop_reason;
    j["energy_warning"] = res.energy_warning;
    j["finished"] = res.finished;
    j["diverged"] = res.diverged;
    j["steps"] = res.steps;
    j["wall_s"] = res.wall_s;
    // What the solver's loops ran on: OMP_NUM_THREADS (meshing must not change it) and
    // the cap main() sets on every team.
    j["threads"] = {{"openmp", omp_get_max_threads()}, {"limit", omp_get_thread_limit()}};
    j["integrator"] = integrator_;
    if (integrator_ == "explicit") {
      j["dt"] = dt_report;
      j["stable_dt"] = {{"bulk", st.bulk}, {"friction", st.friction}};
    } else {
      const auto& is = static_cast<ImplicitIntegrator&>(in).stats();
      j["implicit"] = {{"accepted", is.accepted}, {"rejected", is.rejected},
                       {"newton_iterations", is.newton_iterations},
                       {"factorizations", is.factorizations}, {"lu", is.lu},
                       {"contact_switches", is.contact_switches},
                       {"stages", is.stages}, {"solves", is.solves},
                       {"seconds", {{"factor", is.t_factor}, {"lu", is.t_lu}, {"newton", is.t_newton},
                                    {"solve", is.t_solve}, {"step", is.t_step}}}};
      // What an accepted step costs (rejected tries included), in solves with a cached factor.
      if (is.solves > 0 && is.accepted > 0 && is.t_solve > 0)
        j["implicit"]["step_cost_solves"] = (is.t_step / is.accepted) / (is.t_solve / is.solves);
    }
    j["nodes"] = block.mesh().numNodes();
    j["tetrahedra"] = block.mesh().numTets();
    j["half"] = mesh_.half;
    j["relaxation"] = {{"iterations", relaxed.iterations}, {"unsettled", relaxed.unsettled},
                       {"slipping", relaxed.slipping},
                       {"open", relaxed.open},
                       {"FT_FN", relaxed.plate_force / block.normalForce()}};
    j["cycles"] = analysis.cycles();
    j["periodic"] = analysis.periodic();
    j["mu_M"] = analysis.muM() ? nlohmann::json(*analysis.muM()) : nlohmann::json(nullptr);
    j["S_c"] = analysis.Sc() ? nlohmann::json(*analysis.Sc()) : nlohmann::json(nullptr);
    j["energy"] = {{"kinetic", e.kinetic}, {"elastic", e.elastic}, {"viscous", e.viscous},
                   {"friction", e.friction}, {"plate_work", e.plate_work},
                   {"pressure_work", e.pressure_work}, {"contact_work", e.contact_work},
                   {"relative_residual", e.relativeResidual()}};
    for (const auto& ev : analysis.events())
      j["events"].push_back({{"U", ev.U}, {"mu_peak", ev.mu_peak}, {"S_c", ev.S_c},
                             {"S_onset", ev.S_onset}, {"brp_count", ev.brp_count}});
    if (!out_.empty()) {
      runfile.parameters = parameterAttributes(*reg_);
      runfile.parameters["model"] = std::string("fem-3d");
      runfile.parameters["dt_used"] = dt_report;
      runfile.events = analysis.events();
      runfile.summary = {{"mu_M", analysis.muM().value_or(NAN)},
                         {"S_c", analysis.Sc().value_or(NAN)},
                         {"cycles", (long long)analysis.cycles()},
                         {"periodic", (long long)analysis.periodic()},
                         {"steps", (long long)res.steps},
                         {"wall_s", res.wall_s},
                         {"stop_reason", res.stop_reason},
                         {"energy_residual", e.relativeResidual()},
                         {"energy_warning", res.energy_warning},
                         {"energy_kinetic", e.kinetic},
                         {"energy_elastic", e.elastic},
                         {"energy_viscous", e.viscous},
                         {"energy_friction", e.friction},
                         {"work_plate", e.plate_work},
                         {"work_pressure", e.pressure_work},
                         {"work_contact", e.contact_work},
                         {"dt", dt_report},
                         {"relaxation_FT_FN", relaxed.plate_force / block.normalForce()}};
      if (error_estimate_) {
        runfile.summary["mu_M_error"] = mu_err;
        runfile.summary["S_c_error"] = sc_err;
        runfile.summary["dx_second"] = second_.dx;
        runfile.summary["mu_M_second"] = mu2;
      }
      RowMatrix nodes = block.mesh().nodes;
      IndexMatrix cells = block.mesh().tets.cast<long long>();
      runfile.setMesh(nodes, cells, "Tetrahedron");
      runfile.write(out_);
      j["out"] = out_;
    }
    if (!checkpoint_.empty()) {  // the run file holds everything now
      std::error_code ec;
      std::filesystem::remove(checkpoint_, ec);
      if (error_estimate_) std::filesystem::remove(secondCheckpoint(), ec);
    }
    if (json_) std::cout << j.dump(2) << "\n";
    else if (!quiet_) {
      std::printf("%s after %ld steps, %.1f s: cycles %d, periodic %s, mu_M %s, S_c %s\n",
                  res.stop_reason.c_str(), res.steps, res.wall_s, analysis.cycles(),
                  analysis.periodic() ? "yes" : "no", j["mu_M"].dump().c_str(), j["S_c"].dump().c_str());
      for (const auto& ev : analysis.events())
        std::printf("  bulk slip at U/L = %.4e: mu_peak %.5f, S_c %.4f\n", ev.U / g.L, ev.mu_peak, ev.S_c);
      std::printf("  energy balance residual %.2e of the plate work\n", e.relativeResidual());
      if (error_estimate_)
        std::printf("  mu_M = %s +- %.2g (discretisation, from dx = %.4g and %.4g, order %.2g)\n",
                    j["mu_M"].dump().c_str(), mu_err, mesh_.dx, second_.dx, error_order_);
    }
    if (res.diverged) {
      std::cerr << "groove simulate: " << res.stop_reason << "\n";
      return kExitFailure;
    }
    return 0;
  }

 private:
  std::unique_ptr<ParamRegistry> reg_;
  Material material_;
  Friction friction_;
  Loading loading_;
  DesignInput design_;
  MeshOptions mesh_{0.0};
  ExplicitOptions explicit_;
  ImplicitOptions implicit_;
  SimulationOptions sim_;
  bool full_ = false, quiet_ = false, resolved_ = false, error_estimate_ = false;
  double error_ratio_ = 1.5, error_order_ = 1.0;
  MeshOptions second_;
  bool double_solves_ = false;
  std::string integrator_ = "implicit", out_, snapshots_, checkpoint_, resume_, ckpt_path_;
  std::unique_ptr<StateArchive> resume_state_;
  int max_steps_ = 0;
  bool json_ = false, no_periodic_stop_ = false, check_ = false;
};

}  // namespace

std::unique_ptr<Command> makeSimulateCommand() { return std::make_unique<SimulateCommand>(); }

}  // namespace groove::app
