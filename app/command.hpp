#pragma once
// A subcommand of `groove`: it declares its flags on its CLI11 sub-app and runs
// once parsing succeeded. ParameterError thrown from run() becomes exit status 2.
#include <CLI/CLI.hpp>
#include <memory>
#include <vector>

#include "groove/runfile/run_file.hpp"
#include "params.hpp"

namespace groove::app {

class Command {
 public:
  virtual ~Command() = default;
  /// Declares the flags; `cmd` is the subcommand's CLI11 app.
  virtual void setup(CLI::App& cmd) = 0;
  /// Runs the command; returns the exit status.
  virtual int run() = 0;
  /// Applies the config, validates everything and returns the resolved inputs
  /// (what /parameters records) without running; for sweeps and their cache.
  virtual AttributeMap resolve() { throw std::logic_error("this command cannot be resolved"); }
  /// No progress or report lines (the sweep runs many cases in one process).
  virtual void setQuiet(bool) {}
};

std::unique_ptr<Command> makeTheoryCommand();
std::unique_ptr<Command> makeMeshCommand();
std::unique_ptr<Command> makeSimulateCommand();
std::unique_ptr<Command> makeCalibrateCommand();
std::unique_ptr<Command> makeSweepCommand();
std::unique_ptr<Command> makeOptimizeCommand();

/// The whole command line: parses argv, runs the subcommand, returns the exit
/// status (0 done, 1 failed, 2 bad input).
int runGroove(int argc, char** argv);

}  // namespace groove::app
