#include "groove/solver/run.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <tuple>

#include "groove/core/parameter.hpp"
#include "groove/geometry/block_mesh.hpp"
#include "groove/runfile/checkpoint.hpp"
#include "groove/solver/memory.hpp"
#include "groove/solver/relaxation.hpp"
#include "groove/solver/run_scheduler.hpp"

namespace groove {

namespace {

std::string secondCheckpoint(const RunSpec& spec) {
  return spec.checkpoint.empty() ? "" : spec.checkpoint + ".second";
}

std::string format(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

// One mesh's run: everything from the mesh to the end of the push. `run_file`
// gathers the samples (first mesh only); `stop` is polled between steps.
class MeshRun {
 public:
  MeshRun(const RunSpec& spec, int which, RunObserver* observer, std::function<bool()> stop)
      : spec_(spec), which_(which), observer_(observer), stop_(std::move(stop)) {}

  MeshRunResult run(const MeshOptions& mesh_options, SimulationOptions opt, RunFile* run_file) {
    MeshRunResult r;
    r.dx = mesh_options.dx;
    r.threads = omp_get_max_threads();
    if (stoppedBeforePush(r)) return r;  // before this mesh's turn came
    BlockModel block(spec_.given_mesh ? Mesh(*spec_.given_mesh) : generateMesh(spec_.design, mesh_options),
                     spec_.design, spec_.material, spec_.friction, spec_.loading);
    block.setSlipThreshold(spec_.slip_threshold);
    block.setNormalContact(spec_.normal_contact);
    r.nodes = block.mesh().numNodes();
    r.tetrahedra = block.mesh().numTets();
    r.contact_nodes = long(block.contact().nodes.size());
    say(format("mesh: %ld nodes, %ld tetrahedra%s%s", r.nodes, r.tetrahedra,
               block.mesh().half ? " (half model)" : "", spec_.given_mesh ? " from the mesh file" : ""));
    r.relaxed = relax(block, spec_.relaxation);
    r.relaxation_FT_FN = r.relaxed.plate_force / block.normalForce();
    say(format("relaxation: %d iterations, %d of %ld contact nodes slip, %d open; F_T/F_N at U = 0: %.4f",
               r.relaxed.iterations, r.relaxed.slipping, r.contact_nodes, r.relaxed.open,
               r.relaxation_FT_FN));
    if (stoppedBeforePush(r)) return r;
    if (r.relaxed.unsettled)
      warn(format("the relaxation's stick/slip sets cycled; %d contact nodes were still flipping (the "
                  "push starts from the last equilibrium)", r.relaxed.unsettled));
    std::unique_ptr<Integrator> in = integrator(block, r);
    if (run_file) run_file->setMesh(block.mesh().nodes, block.mesh().tets.cast<long long>(), "Tetrahedron");
    if (run_file && spec_.mirror_output && block.mesh().half) run_file->mirrorAbout(spec_.design.W / 2);

    StickSlipAnalysis analysis(opt.analysis);
    opt.stop_requested = stop_;
    try {
      r.sim = runStickSlip(block, *in, opt, analysis, run_file,
                           [&](const Sample& s, const StickSlipAnalysis& a, long steps) {
                             if (observer_ && steps % 64 == 0) observer_->progress(which_, s, a, steps);
                           });
    } catch (const CheckpointError& e) {
      throw ParameterError("resume", std::string("parameter 'resume': ") + e.what());
    }
    if (!r.sim.energy_warning.empty()) warn(r.sim.energy_warning);
    r.mu_M = analysis.muM();
    r.S_c = analysis.Sc();
    r.cycles = analysis.cycles();
    r.periodic = analysis.periodic();
    r.events = analysis.events();
    r.energies = in->energies();
    if (spec_.integrator == IntegratorKind::Implicit) {
      r.implicit_stats = static_cast<const ImplicitIntegrator&>(*in).stats();
      warnThrashingCache(r.implicit_stats, r.memory.cache);
    }
    r.peak_rss_mb = peakResidentMB();
    return r;
  }

 private:
  bool stoppedBeforePush(MeshRunResult& r) const {
    if (!stop_ || !stop_()) return false;
    r.stopped_before_push = r.sim.interrupted = true;
    r.sim.stop_reason = "interrupted before the push started";
    return true;
  }

  std::unique_ptr<Integrator> integrator(const BlockModel& block, MeshRunResult& r) const {
    if (spec_.integrator == IntegratorKind::Explicit) {
      auto ex = std::make_unique<ExplicitIntegrator>(block, r.relaxed, spec_.explicit_options);
      r.stable = ex->stable();
      r.dt = ex->dt();
      say(format("explicit dt = %.4g (stable: bulk %.4g [omega_max %.4g, damping %.4g], friction %.4g; "
                 "safety %.2f)", ex->dt(), r.stable.bulk, r.stable.omega_max, r.stable.damping,
                 r.stable.friction, spec_.explicit_options.safety));
      return ex;
    }
    say(format("implicit TR-BDF2, tol %.2g, first dt %.3g", spec_.implicit_options.tol,
               spec_.implicit_options.dt_initial));
    auto im = std::make_unique<ImplicitIntegrator>(block, r.relaxed, spec_.implicit_options);
    const MemoryPlan& p = im->memoryPlan();
    r.memory = p;
    r.face_solver = im->faceSolver();
    say(format("memory: about %.0f MB (%.0f MB now, %d cached factorizations of %.0f MB); limit %.0f MB; "
               "face solver %s", p.estimateMB(), p.base_mb, p.cache, p.factor_mb, p.limit_mb,
               im->faceSolver().c_str()));
    if (p.cache < p.cache_asked)
      warn(format("the factor cache is cut from %d to %d factorizations to fit %.0f MB (--memory-limit, or "
                  "what the machine has free); the run refactorizes more often",
                  p.cache_asked, p.cache, p.limit_mb));
    return im;
  }

  // A cache smaller than the step-size rungs a run visits refactorizes all the time
  // (measured: graded H/32 with --cache 16, 2,036 factorizations in 4,800 steps,
  // 90% of the run); a run normally needs a few dozen.
  void warnThrashingCache(const ImplicitStats& is, int cache) const {
    if (is.factorizations > 4L * cache && is.factorizations * 20L > is.accepted)
      warn(format("%ld factorizations in %ld steps: the factor cache (--cache %d) is smaller than the "
                  "step sizes this run visits; a larger one would be faster (each cached factor holds "
                  "the sparse factor and the dense face blocks)", long(is.factorizations),
                  long(is.accepted), cache));
  }

  void say(const std::string& s) const {
    if (observer_) observer_->message(which_, s);
  }
  void warn(const std::string& s) const {
    if (observer_) observer_->warning(which_, s);
  }

  const RunSpec& spec_;
  int which_;
  RunObserver* observer_;
  std::function<bool()> stop_;
};

// F_N = P_ext L W and the reports take L and W from the design: a given mesh must be
// the block the design describes (measureDesign), to the tolerance of checkBlockMesh.
void checkGivenMesh(const RunSpec& spec) {
  const GrooveDesign m = measureDesign(*spec.given_mesh);
  const double tol = 1e-6 * std::max({m.L, m.W, m.H});
  for (const auto& [name, mine, theirs] : {std::tuple{"L", spec.design.L, m.L}, std::tuple{"W", spec.design.W, m.W},
                                           std::tuple{"H", spec.design.H, m.H}})
    if (!(std::abs(mine - theirs) <= tol))
      throw ParameterError(name, std::string("parameter '") + name + "' = " + std::to_string(mine) +
                                     " is not the given mesh's (" + std::to_string(theirs) +
                                     "): set the design to measureDesign(mesh)");
}

void writeRunFile(const RunSpec& spec, const RunResult& res, RunFile& file) {
  const MeshRunResult& m = res.first;
  const Energies& e = m.energies;
  file.parameters = spec.parameters;
  file.parameters["model"] = std::string("fem-3d");
  file.parameters["dt_used"] = m.dt;
  file.parameter_units = spec.parameter_units;
  file.parameter_units["dt_used"] = "time";
  file.events = m.events;
  file.summary = {{"mu_M", m.mu_M.value_or(NAN)},
                  {"S_c", m.S_c.value_or(NAN)},
                  {"cycles", (long long)m.cycles},
                  {"periodic", (long long)m.periodic},
                  {"steps", (long long)m.sim.steps},
                  {"wall_s", m.sim.wall_s},
                  {"stop_reason", m.sim.stop_reason},
                  {"energy_residual", e.relativeResidual()},
                  {"energy_warning", m.sim.energy_warning},
                  {"energy_kinetic", e.kinetic},
                  {"energy_elastic", e.elastic},
                  {"energy_viscous", e.viscous},
                  {"energy_friction", e.friction},
                  {"work_plate", e.plate_work},
                  {"work_pressure", e.pressure_work},
                  {"work_contact", e.contact_work},
                  {"dt", m.dt},
                  {"relaxation_FT_FN", m.relaxation_FT_FN}};
  if (spec.error.enabled) {
    file.summary["mu_M_error"] = res.mu_M_error;
    file.summary["S_c_error"] = res.S_c_error;
    file.summary["dx_second"] = spec.error.mesh.dx;
    file.summary["mu_M_second"] = res.second ? res.second->mu_M.value_or(NAN) : NAN;
  }
  file.write(spec.out);
}

}  // namespace

double richardsonError(double dx, double dx_second, double order, std::optional<double> mu,
                       std::optional<double> mu_second) {
  if (!mu || !mu_second) return NAN;
  const double r = std::max(dx, dx_second) / std::min(dx, dx_second);
  const double rp = std::pow(r, order);
  const double f = dx_second > dx ? 1.0 / (rp - 1.0) : rp / (rp - 1.0);
  return f * std::abs(*mu - *mu_second);
}

RunResult simulate(const RunSpec& spec, RunObserver* observer) {
  const bool estimate = spec.error.enabled;
  if (estimate && spec.given_mesh)
    throw ParameterError("error-estimate", "parameter 'error-estimate': needs a generated mesh (a second "
                                           "mesh of the same family); a given mesh has none");
  if (spec.given_mesh) checkGivenMesh(spec);
  const RunScheduler scheduler(spec.threads);
  // A diverged first mesh has no error to estimate: its partner stops too.
  std::atomic<bool> abandon{false};
  auto stopFor = [&](int which) -> std::function<bool()> {
    return [observer, &abandon, which] {
      return (observer && observer->stopRequested()) || (which == 1 && abandon.load());
    };
  };
  if (estimate && !spec.resume && !spec.checkpoint.empty()) {  // a fresh run: no old second half
    std::error_code ec;
    std::filesystem::remove(secondCheckpoint(spec), ec);
  }
  std::unique_ptr<StateArchive> second_state;
  if (estimate && spec.resume && !spec.checkpoint.empty() && std::filesystem::exists(secondCheckpoint(spec)))
    second_state = std::make_unique<StateArchive>(readCheckpoint(secondCheckpoint(spec), "resume"));
  if (second_state && spec.check_resume) spec.check_resume(*second_state, secondCheckpoint(spec));

  RunResult res;
  RunFile file;
  if (estimate) res.second.emplace();
  scheduler.run(estimate ? 2 : 1, [&](int which) {
    SimulationOptions opt = spec.sim;
    opt.checkpoint_parameters = spec.parameters;
    // With an estimate each mesh keeps its finished run in its checkpoint until
    // both are done, so an estimate stopped halfway resumes without redoing either.
    opt.checkpoint_at_end = estimate;
    if (observer) observer->start(which, spec);
    MeshRun run(spec, which, observer, stopFor(which));
    if (which == 0) {
      opt.checkpoint_path = spec.checkpoint;
      opt.resume = spec.resume;
      res.first = run.run(spec.mesh, opt, spec.out.empty() ? nullptr : &file);
      if (res.first.sim.diverged) abandon = true;
    } else {
      opt.checkpoint_path = secondCheckpoint(spec);
      opt.resume = second_state.get();
      *res.second = run.run(spec.error.mesh, opt, nullptr);
    }
  }, estimate ? 2 : 1);

  res.diverged = res.first.sim.diverged;
  res.interrupted = res.first.sim.interrupted || (res.second && res.second->sim.interrupted && !res.diverged);
  res.stopped_before_push = res.first.stopped_before_push && (!res.second || res.second->stopped_before_push);
  if (res.interrupted) return res;  // the checkpoints hold the state; nothing is written
  if (res.second && !res.diverged) {
    res.mu_M_error = richardsonError(spec.mesh.dx, spec.error.mesh.dx, spec.error.order, res.first.mu_M,
                                     res.second->mu_M);
    res.S_c_error = richardsonError(spec.mesh.dx, spec.error.mesh.dx, spec.error.order, res.first.S_c,
                                    res.second->S_c);
  }
  if (!spec.out.empty()) writeRunFile(spec, res, file);
  if (!spec.checkpoint.empty()) {  // the run file holds everything now
    std::error_code ec;
    std::filesystem::remove(spec.checkpoint, ec);
    if (estimate) std::filesystem::remove(secondCheckpoint(spec), ec);
  }
  return res;
}

}  // namespace groove
