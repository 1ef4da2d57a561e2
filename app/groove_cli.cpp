// The `groove` command line as a function: main() calls it, and the tests call
// it in-process (the bad-input catalogue makes a thousand calls; a process
// start costs 0.35 s of shared-library loading).
#include <CLI/CLI.hpp>
#include <iostream>
#include <map>

#include "command.hpp"
#include "common.hpp"
#include "groove/geometry/parameter.hpp"

namespace groove::app {

int runGroove(int argc, char** argv) {
  CLI::App app{"groove: design grooves on a friction surface for a target static friction "
               "coefficient mu_M (Iwashita, Matsukawa, Otsuki). Units are consistent and "
               "user-chosen; defaults are the paper's values with E = rho = H = 1."};
  app.set_version_flag("--version", std::string("groove ") + version());
  app.require_subcommand(1);

  std::map<CLI::App*, std::unique_ptr<Command>> commands;
  auto add = [&](const char* name, const char* help, std::unique_ptr<Command> c) {
    CLI::App* sub = app.add_subcommand(name, help);
    c->setup(*sub);
    commands[sub] = std::move(c);
  };
  add("theory", "reduced model: closed forms (S_c, mu_M, growth rates, profiles) and, with "
                "--simulate, its 1D stick-slip dynamics", makeTheoryCommand());
  add("simulate", "3D FEM stick-slip run: relaxation under P_ext, then the push to periodic "
                  "stick-slip (F_T/F_N, S~, mu_M, S_c)", makeSimulateCommand());
  add("mesh", "parametric gmsh mesh of the grooved block (.msh 4.1 or 2.2)", makeMeshCommand());
  add("calibrate", "fit the reduced model's alpha to FEM mu_M and S_c (run files or a CSV "
                   "table)", makeCalibrateCommand());
  add("sweep", "run a grid, list or Latin hypercube of simulate cases (cached; under mpirun "
               "master-worker), with an index of mu_M and S_c", makeSweepCommand());
  add("optimize", "grooves for a target mu_M: the reduced model proposes, --verify checks and "
                  "corrects with the FEM", makeOptimizeCommand());

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }
  for (auto& [sub, cmd] : commands) {
    if (!sub->parsed()) continue;
    try {
      return cmd->run();
    } catch (const ParameterError& e) {
      std::cerr << "groove " << sub->get_name() << ": error: " << e.what() << "\n";
      return kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "groove " << sub->get_name() << ": failed: " << e.what() << "\n";
      return kExitFailure;
    }
  }
  return kExitBadInput;
}

}  // namespace groove::app
