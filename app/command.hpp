#pragma once
// A subcommand of `groove`: it declares its flags on its CLI11 sub-app and runs
// once parsing succeeded. ParameterError thrown from run() becomes exit status 2.
#include <CLI/CLI.hpp>
#include <memory>
#include <vector>

#include "params.hpp"

namespace groove::app {

class Command {
 public:
  virtual ~Command() = default;
  /// Declares the flags; `cmd` is the subcommand's CLI11 app.
  virtual void setup(CLI::App& cmd) = 0;
  /// Runs the command; returns the exit status.
  virtual int run() = 0;
};

std::unique_ptr<Command> makeTheoryCommand();
std::unique_ptr<Command> makeMeshCommand();
std::unique_ptr<Command> makeSimulateCommand();

}  // namespace groove::app
