#pragma once
// groove simulate: the parameters of a 3D FEM run and their validation; the run
// itself is the library's simulate() (solver/run.hpp). The run cache sets a case's
// parameters by name on the same table (no command line), so a case validates
// exactly as the command line does.
#include <memory>
#include <string>

#include "command.hpp"
#include "common.hpp"
#include "groove/runfile/checkpoint.hpp"
#include "groove/solver/run.hpp"
#include "mesh_input.hpp"

namespace groove::app {

class SimulateCommand : public Command {
 public:
  void setup(CLI::App& cmd) override;
  /// The parameters without a command line, for a program to assign() by name.
  void declareWithoutCommandLine();
  int run() override;
  void setQuiet(bool q) override { quiet_ = q; }
  AttributeMap resolve() override;
  /// The library run of the resolved inputs (call resolve() first).
  RunSpec spec() const;
  /// A resume continues the same run: every input that changes what is computed
  /// (the code version included) must be the checkpoint's.
  static void checkResume(const AttributeMap& now, const AttributeMap& then, const std::string& path);
  /// Inputs that say where a run goes, not what it computes (out, checkpoint, json, ...):
  /// a resume may differ in them, and the run cache's key leaves them out.
  static bool whereNotWhat(const std::string& key);
  /// /parameters/units of a simulate run (the sweep index's columns).
  static UnitMap units();
  const ParamRegistry& registry() const { return *reg_; }
  ParamRegistry& registry() { return *reg_; }

 private:
  void declare(ParamRegistry& r);  // the groups below, in the order of --help
  void declareMesh(ParamRegistry& r);
  void declareRelaxation(ParamRegistry& r);
  void declareIntegrator(ParamRegistry& r);
  void declareRunAndOutput(ParamRegistry& r);
  void validateAll();
  AttributeMap attributes() const;
  void adoptResumeInputs();
  void report(const RunResult& r) const;
  nlohmann::json summary(const RunResult& r) const;
  void printSummary(const RunResult& r, const nlohmann::json& j) const;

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
  double error_ratio_ = 1.5, error_order_ = 1.0, slip_threshold_ = 0;
  MeshOptions second_;
  bool double_solves_ = false;
  std::string mesh_file_;
  MeshInput mesh_input_;
  std::string relax_plate_ = "held", relax_friction_ = "static", normal_contact_ = "unilateral";
  std::string integrator_ = "implicit", out_, snapshots_, checkpoint_, resume_, ckpt_path_;
  std::unique_ptr<StateArchive> resume_state_;
  int max_steps_ = 0, threads_ = 0;
  bool json_ = false, no_periodic_stop_ = false, check_ = false, mirror_output_ = false;
};

}  // namespace groove::app
