// groove optimize: grooves for a target mu_M. The reduced model with a
// calibrated alpha proposes (optimize/design_search.hpp); with --verify the FEM
// evaluates the proposal and a closed loop corrects for the discrepancy
// (optimize/verify.hpp), every FEM run through the sweep cache.
#include <unistd.h>

#include <condition_variable>
#include <mutex>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "command.hpp"
#include "common.hpp"
#include "groove/core/parameter.hpp"
#include "groove/geometry/generator.hpp"
#include "groove/geometry/msh_io.hpp"
#include "groove/optimize/verify.hpp"
#include "groove/solver/run.hpp"
#include "case_progress.hpp"
#include "log.hpp"
#include "groove/solver/run_scheduler.hpp"
#include "stop_signals.hpp"
#include "sweep.hpp"
#include "threads.hpp"

#ifndef GROOVE_SOURCE_DIR
#define GROOVE_SOURCE_DIR ""
#endif
#ifndef GROOVE_PLOT_DIR_FROM_BIN
#define GROOVE_PLOT_DIR_FROM_BIN "../share/groove"
#endif

namespace groove::app {
namespace {

namespace fs = std::filesystem;

// studies/fem/plot_trace.py: beside an installed binary (share/groove), else in the
// source tree of a build-tree binary; empty when neither has it.
std::string plotTraceScript() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path() / GROOVE_PLOT_DIR_FROM_BIN / "plot_trace.py";
    if (fs::exists(installed)) return installed.string();
  }
  const fs::path source = fs::path(GROOVE_SOURCE_DIR) / "studies/fem/plot_trace.py";
  return fs::exists(source) ? source.string() : std::string();
}

std::string num(double x) { return shortest(x); }
nlohmann::json orNull(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

// The FEM runs of the closed loop: every run through the cache, a round's runs side
// by side within the thread budget, one progress line per running run, and each
// proposal's error-bar run (the design on the error mesh, Richardson with order 1,
// the convergence study's conservative assumption). In a round of one (corrected,
// likely to land) proposal its error run starts beside it on the otherwise idle
// thread and is stopped if the proposal misses; in a round of several, an error run
// waits for its proposal and runs only if it landed (a run beside the others would
// slow them for a likely miss).
class FemRounds {
 public:
  FemRounds(const std::string& cache_dir, bool quiet, double dx, double error_dx,
            std::function<CaseInputs(const GrooveDesign&)> case_for)
      : cache_(cache_dir), progress_("optimize", quiet), dx_(dx), error_dx_(error_dx),
        case_for_(std::move(case_for)) {}

  std::vector<FemPoint> evaluate(const std::vector<GrooveDesign>& gs, const std::function<bool(double)>& keep) {
    enum class Outcome { Running, Landed, Missed };
    const int n = int(gs.size());
    const bool speculate = n == 1;
    std::vector<FemPoint> pts(gs.size());
    std::vector<std::string> labels, error_labels;
    std::vector<Outcome> outcome(gs.size(), Outcome::Running);
    for (const auto& g : gs) {
      labels.push_back(label(g));
      error_labels.push_back(labels.back() + " (error mesh dx " + num(error_dx_).substr(0, 6) + ")");
    }
    std::vector<CaseResult> errors(gs.size());
    std::mutex decide;  // an outcome and the cancel of its error run, as one step
    std::condition_variable decided;
    scheduler_.run(error_dx_ > 0 ? 2 * n : n, [&](int t) {
      const std::size_t i = std::size_t(t % n);
      CaseProgress::Observer& error_run = progress_.observer(error_labels[i]);
      if (t < n) {
        pts[i] = point(gs[i], runCase(case_for_(gs[i]), labels[i]));
        std::lock_guard<std::mutex> lock(decide);
        outcome[i] = keep(pts[i].mu_fem) ? Outcome::Landed : Outcome::Missed;
        if (outcome[i] == Outcome::Missed) error_run.cancel();
        decided.notify_all();
        return;
      }
      {
        std::unique_lock<std::mutex> lock(decide);
        if (!speculate) decided.wait(lock, [&] { return outcome[i] != Outcome::Running; });
        if (outcome[i] == Outcome::Missed) return;
      }
      errors[i] = runCase(errorMesh(gs[i]), error_labels[i]);
    });
    for (std::size_t i = 0; i < gs.size(); ++i)
      if (outcome[i] == Outcome::Landed && errors[i].status != "interrupted" && !errors[i].run_file.empty())
        setErrorBar(pts[i], errors[i]);
    return pts;
  }

  /// The error bar of a point evaluated without one: a run of its own.
  void errorBar(FemPoint& f) {
    setErrorBar(f, runCase(errorMesh(f.design), "error bar (dx " + num(error_dx_).substr(0, 6) + ")"));
  }

 private:
  std::string label(const GrooveDesign& g) {
    const std::string l = "evaluation " + std::to_string(++proposals_);
    progress_.say(l + ": n_x " + std::to_string(g.nx) + ", l_g " + num(g.grooveWidth()).substr(0, 8) +
                  ", d " + num(g.depth).substr(0, 8) + " ...");
    return l;
  }
  CaseResult runCase(const CaseInputs& c, const std::string& l) {
    const CaseResult r = cache_.run(c, &progress_.observer(l));
    progress_.finish(l);
    progress_.say(l + ": mu_M (FEM) " + num(r.mu_M).substr(0, 8) + " (" + r.status + ", " +
                  num(r.wall_s).substr(0, 6) + " s)");
    return r;
  }
  static FemPoint point(const GrooveDesign& g, const CaseResult& r) {
    FemPoint f;
    f.design = g;
    f.mu_fem = r.periodic || r.cycles > 0 ? r.mu_M : NAN;
    f.periodic = r.periodic;
    f.run_file = r.run_file;
    f.status = r.status + (r.message.empty() ? "" : ": " + r.message);
    return f;
  }
  CaseInputs errorMesh(const GrooveDesign& g) const {
    CaseInputs c = case_for_(g);
    c["dx"] = num(error_dx_);
    return c;
  }
  void setErrorBar(FemPoint& f, const CaseResult& r) const {
    f.mu_second = r.mu_M;
    f.mu_error = richardsonError(dx_, error_dx_, 1.0, f.mu_fem, r.mu_M);
    f.error_run_file = r.run_file;
  }

  RunCache cache_;
  CaseProgress progress_;
  const RunScheduler scheduler_;
  int proposals_ = 0;
  double dx_, error_dx_;
  std::function<CaseInputs(const GrooveDesign&)> case_for_;
};

class OptimizeCommand : public Command {
 public:
  void setup(CLI::App& cmd) override {
    reg_ = std::make_unique<ParamRegistry>(cmd);
    auto& r = *reg_;
    r.addConfigOption();
    r.add("target", "target-mu", &p_.target, "target macroscopic static friction mu_M", "-");
    r.add("target", "tol", &p_.tol, "reduced model: |mu_M - target| allowed", "-");
    r.add("target", "objective", &objective_,
          "secondary objective among the designs that meet the target: contact (most contact "
          "area), shallow, robust (least sensitive to the tolerances), pillars (fewest)");
    r.add("target", "alpha", &p_.alpha, "reduced model's alpha (default: the paper's 0.2)", "-");
    r.add("target", "calibration", &calibration_, "alpha.json from groove calibrate (sets alpha)");
    addLoading(r, p_.loading);
    r.add("design", "L", &p_.block.L, "block length L (driving direction y)", "length");
    r.add("design", "W", &p_.block.W, "block width W (x)", "length");
    r.add("design", "H", &p_.block.H, "block height H (z)", "length");
    addMaterial(r, p_.material);
    addFriction(r, p_.friction);
    auto& b = p_.bounds;
    r.add("bounds", "nx-min", &b.nx_min, "fewest pillars");
    r.add("bounds", "nx-max", &b.nx_max, "most pillars");
    r.add("bounds", "min-pillar", &b.min_pillar, "narrowest pillar W/n_x - l_g (with --verify at least 2 dx)", "length");
    r.add("bounds", "min-groove", &b.min_groove, "narrowest groove l_g", "length");
    r.add("bounds", "min-depth", &b.min_depth, "shallowest groove", "length");
    r.add("bounds", "max-depth", &b.max_depth, "deepest groove (< H)", "length");
    r.add("bounds", "tol-lg", &b.tol_lg, "manufacturing tolerance on l_g (robust objective)", "length");
    r.add("bounds", "tol-d", &b.tol_d, "manufacturing tolerance on d (robust objective)", "length");
    r.addFlag("verify", "verify", &verify_, "evaluate with the FEM and correct until it meets the target");
    r.add("verify", "verify-tol", &vo_.tol, "FEM: |mu_M - target| accepted", "-");
    r.add("verify", "max-evaluations", &vo_.max_evaluations, "FEM runs at most");
    r.add("verify", "dx", &dx_, "FEM mesh size at the contact face (default: the simulate default mesh)",
          "length");
    r.add("verify", "grading", &grading_, "FEM mesh: cell growth ratio away from the contact face (1: uniform)",
          "-");
    r.add("verify", "dx-max", &dx_max_, "FEM mesh: largest graded cell (default H/4)", "length");
    r.add("verify", "error-dx", &error_dx_,
          "FEM error bar: the final design again at this dx (0: none; default 3/4 dx)", "length");
    r.add("verify", "cycles", &cycles_, "FEM: stop after this many bulk slips (periodic stops first)");
    r.add("verify", "cache-dir", &cache_dir_, "where FEM runs are cached (a sweep directory)");
    r.add("output", "out", &out_, "design JSON");
    r.add("output", "mesh-out", &mesh_out_, "mesh of the design (.msh; empty: none)");
    r.add("output", "plot", &plot_, "F_T/F_N trace of the verifying run (PNG; empty: none)");
    r.addFlag("output", "json", &json_, "print the design JSON on stdout");
    addThreadsOption(cmd, threads_);
  }

  int run() override {
    reg_->applyConfig();
    applyThreads(threads_);
    validate();
    if (reg_->writeConfigRequested()) {  // alpha, when it came from the calibration, as a comment
      reg_->writeConfig(calibration_.empty() ? std::set<std::string>{} : std::set<std::string>{"alpha"});
      return 0;
    }
    // The reduced-model design (refuses unreachable targets with the range; with
    // --verify the FEM decides, and the loop starts from the nearest one).
    const auto t0 = std::chrono::steady_clock::now();
    DesignProblem first = p_;
    if (verify_) {
      const auto [lo, hi] = reachable(p_);
      first.target = std::clamp(p_.target, lo, hi);
    }
    Outcome o;
    o.chosen = optimizeDesign(first);
    o.t_reduced = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json j;
    j["target"] = p_.target;
    j["pext"] = p_.loading.pext;
    j["alpha"] = p_.alpha;
    j["objective"] = objective_;
    j["reduced_seconds"] = o.t_reduced;
    if (verify_)
      if (const std::optional<int> stopped = verify(o, j)) return *stopped;
    describe(o, j);
    writeOutputs(o, j);
    if (json_)
      std::cout << j.dump(2) << "\n";
    else
      printSummary(o);
    return verify_ && !o.converged ? kExitFailure : 0;
  }

 private:
  // What the command reports: the chosen design and, with --verify, its FEM evaluation.
  struct Outcome {
    DesignResult chosen;
    double t_reduced = 0;  // s in the reduced-model search
    FemPoint fem;
    std::vector<FemPoint> history;
    bool converged = false;
    std::string message;
  };

  // Everything before any work.
  void validate() {
    p_.objective = parseSecondary(objective_);
    require("L", p_.block.L, positive());  // the block first: the bounds below refer to it
    require("W", p_.block.W, positive());
    require("H", p_.block.H, positive());
    p_.material.validate();
    p_.friction.validate();
    p_.loading.validate();
    require("target-mu", p_.target, openInterval(0.0, 1.0));
    if (!calibration_.empty()) {
      require("calibration", !reg_->given("alpha"), "give either alpha or calibration, not both");
      p_.alpha = readAlpha(calibration_);
    }
    require("alpha", p_.alpha, Range{0.0, 1.0, true, false});
    vo_.validate();
    require("dx", dx_, Range{0.0, p_.block.H / 2, true, false});
    require("error-dx", error_dx_, Range{0.0, p_.block.H / 2, false, false});
    require("grading", grading_, closedInterval(1.0, 1.5));  // 1: uniform, as simulate takes it
    if (!reg_->given("dx-max")) dx_max_ = std::max(p_.block.H / 4, std::max(dx_, error_dx_));
    require("dx-max", dx_max_ == 0 || dx_max_ >= std::max(dx_, error_dx_),
            "must be 0 (no cap) or at least dx and error-dx");
    require("cycles", cycles_ >= 1, "must be >= 1");
    if (verify_) {  // pillars the FEM mesh can resolve
      if (!reg_->given("min-pillar")) p_.bounds.min_pillar = std::max(p_.bounds.min_pillar, 2 * dx_);
      require("min-pillar", p_.bounds.min_pillar >= 2 * dx_ * (1 - 1e-12),
              "must be at least 2 dx = " + num(2 * dx_) + " with --verify");
    }
    p_.bounds.validate(p_.block);
    requireWritable("out", out_);
    if (!mesh_out_.empty()) requireWritable("mesh-out", mesh_out_);
    if (!plot_.empty()) requireWritable("plot", plot_);
    if (!cache_dir_.empty()) requireCreatableDir("cache-dir", cache_dir_);
  }

  // The closed loop; an exit status where the command ends here (interrupted, or no
  // FEM value at all).
  std::optional<int> verify(Outcome& o, nlohmann::json& j) const {
    // SIGINT / SIGTERM: the running FEM cases stop with their checkpoints and the
    // same command continues (finished runs come from the cache, the others resume).
    StopSignals signals;
    const VerifyResult v = verifyWithFem();
    o.chosen = v.design;
    o.fem = v.fem;
    o.history = v.history;
    o.converged = v.converged;
    o.message = v.message;
    j["rounds"] = v.rounds;
    if (StopSignals::received()) {
      std::fprintf(stderr, "groove optimize: interrupted; the same command continues it (FEM runs "
                   "cached or checkpointed in %s)\n", cache_dir_.c_str());
      return 128 + StopSignals::received();
    }
    if (o.history.empty() || !std::isfinite(o.fem.mu_fem)) {
      std::cerr << "groove optimize: " << o.message << "\n";
      return kExitFailure;
    }
    if (std::isfinite(o.fem.mu_error) || !o.fem.error_run_file.empty())
      j["fem_error"] = {{"dx_second", error_dx_}, {"mu_M_second", orNull(o.fem.mu_second)},
                        {"order", 1}, {"run_file", o.fem.error_run_file}};
    return std::nullopt;
  }

  void describe(const Outcome& o, nlohmann::json& j) const {
    const GrooveDesign& g = o.chosen.design;
    j["design"] = {{"nx", g.nx}, {"phi", g.phi}, {"groove_width", g.grooveWidth()},
                   {"depth", g.depth}, {"kappa", o.chosen.kappa}, {"L", g.L}, {"W", g.W}, {"H", g.H}};
    j["mu_M_reduced"] = reducedMuM(p_, g);
    j["sensitivity"] = o.chosen.sensitivity;
    j["reduced_evaluations"] = o.chosen.evaluations;
    j["mu_M_fem"] = verify_ ? orNull(o.fem.mu_fem) : nlohmann::json(nullptr);
    j["mu_M_fem_error"] = verify_ ? orNull(o.fem.mu_error) : nlohmann::json(nullptr);
    j["evaluations"] = verify_ ? int(o.history.size()) : 0;
    if (!verify_) return;
    j["converged"] = o.converged;
    j["message"] = o.message;
    j["fem"] = {{"dx", dx_}, {"grading", grading_}, {"dx_max", dx_max_},
                {"run_file", o.fem.run_file}, {"cache_dir", cache_dir_}, {"periodic", o.fem.periodic}};
    for (const auto& h : o.history)
      j["history"].push_back({{"nx", h.design.nx}, {"phi", h.design.phi}, {"depth", h.design.depth},
                              {"mu_M_reduced", h.mu_red}, {"mu_M_fem", orNull(h.mu_fem)},
                              {"run_file", h.run_file}});
  }

  // The design's mesh, the trace picture, the design JSON (last).
  void writeOutputs(const Outcome& o, nlohmann::json& j) const {
    const GrooveDesign& g = o.chosen.design;
    if (!mesh_out_.empty()) {
      MeshOptions mo;
      mo.dx = verify_ ? dx_ : std::min(dx_, (g.W / g.nx - g.grooveWidth()) / 2);
      mo.grading = grading_;
      mo.dx_max = dx_max_;
      writeMsh(generateMesh(g, mo), mesh_out_);
      j["mesh"] = mesh_out_;
    }
    if (verify_ && !plot_.empty()) {
      const std::string script = plotTraceScript();
      if (!script.empty() && fs::exists("/usr/bin/python3")) {
        const std::string cmd = "/usr/bin/python3 '" + script + "' '" + o.fem.run_file + "' --out '" +
                                plot_ + "' >/dev/null 2>&1";
        if (std::system(cmd.c_str()) == 0)
          j["plot"] = plot_;
        else
          say("warning: the trace plot failed (" + cmd + ")");
      }
    }
    const std::string tmp = out_ + ".tmp";
    std::ofstream(tmp) << j.dump(2) << "\n";
    fs::rename(tmp, out_);
  }

  void printSummary(const Outcome& o) const {
    const GrooveDesign& g = o.chosen.design;
    std::printf("design for mu_M = %.4f at P_ext = %.4g (alpha %.4g, objective %s):\n", p_.target,
                p_.loading.pext, p_.alpha, objective_.c_str());
    std::printf("  n_x %d, groove width l_g %.6f (phi %.6f), depth d %.6f, kappa %.6f\n", g.nx,
                g.grooveWidth(), g.phi, g.depth, o.chosen.kappa);
    std::printf("  reduced model mu_M %.6f (search %.1f ms)\n", reducedMuM(p_, g), 1e3 * o.t_reduced);
    if (verify_) {
      const std::string bar = std::isfinite(o.fem.mu_error)
                                  ? "+- " + num(o.fem.mu_error).substr(0, 6) + " (discretisation)"
                                  : "(no error bar: --error-dx 0)";
      std::printf("  FEM mu_M %.6f %s at dx = %.4g after %zu evaluation(s): %s\n", o.fem.mu_fem, bar.c_str(),
                  dx_, o.history.size(), o.message.c_str());
    }
    std::printf("  written: %s\n", out_.c_str());
  }

  void say(const std::string& s) const {
    if (!json_ || isatty(STDERR_FILENO)) logLine("%s", s.c_str());
  }

  // The FEM side of the closed loop (FemRounds below).
  VerifyResult verifyWithFem() const {
    fs::create_directories(cache_dir_);
    FemRounds rounds(cache_dir_, json_ && !isatty(STDERR_FILENO), dx_, error_dx_,
                     [this](const GrooveDesign& g) { return caseFor(g); });
    FemEvaluator fem;
    fem.evaluate = [&](const std::vector<GrooveDesign>& gs, const std::function<bool(double)>& keep) {
      return rounds.evaluate(gs, keep);
    };
    if (error_dx_ > 0) fem.errorBar = [&](FemPoint& f) { rounds.errorBar(f); };
    return verifyDesign(p_, fem, vo_);
  }

  static double readAlpha(const std::string& path) {
    std::ifstream f(path);
    require("calibration", bool(f), "cannot read '" + path + "'");
    nlohmann::json j;
    try {
      f >> j;
    } catch (const std::exception& e) {
      throw ParameterError("calibration",
                           "parameter 'calibration': '" + path + "' is not JSON: " + e.what());
    }
    require("calibration", j.contains("alpha") && j["alpha"].is_number(),
            "'" + path + "' has no numeric \"alpha\" (write it with groove calibrate)");
    return j["alpha"].get<double>();
  }

  // The simulate case for a design: the same material, friction and loading.
  CaseInputs caseFor(const GrooveDesign& g) const {
    const auto& m = p_.material;
    const auto& f = p_.friction;
    const auto& l = p_.loading;
    return {{"L", num(g.L)},       {"W", num(g.W)},           {"H", num(g.H)},
            {"nx", std::to_string(g.nx)}, {"phi", num(g.phi)}, {"depth", num(g.depth)},
            {"pext", num(l.pext)}, {"V", num(l.V)},           {"E", num(m.E)},
            {"nu", num(m.nu)},     {"rho", num(m.rho)},       {"eta1", num(m.eta1)},
            {"eta2", num(m.eta2)}, {"mu-s", num(f.mu_s)},     {"mu-k", num(f.mu_k)},
            {"vc", num(f.vc)},     {"ve", num(f.ve)},         {"dx", num(dx_)},
            {"grading", num(grading_)}, {"dx-max", num(dx_max_)},
            {"cycles", std::to_string(cycles_)}};
  }

  std::unique_ptr<ParamRegistry> reg_;
  DesignProblem p_ = [] {
    DesignProblem p;
    p.target = 0.27;  // reachable by the FEM at the verification mesh (the main job)
    return p;
  }();
  VerifyOptions vo_;
  std::string objective_ = "contact", calibration_, cache_dir_ = "out/runs-cache";
  std::string out_ = "design.json", mesh_out_, plot_;
  // The simulate default mesh (dx = H/12 graded by 1.2 up to H/4: within 2% of the
  // finest mesh on the flat block) and its error bar from the same family at H/16.
  double dx_ = 1.0 / 12.0, error_dx_ = 1.0 / 16.0, grading_ = 1.2, dx_max_ = 0.25;
  int cycles_ = 8, threads_ = 0;
  bool verify_ = false, json_ = false;
};

}  // namespace

std::unique_ptr<Command> makeOptimizeCommand() { return std::make_unique<OptimizeCommand>(); }

}  // namespace groove::app
