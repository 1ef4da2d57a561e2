// The `groove` command line as a function: main() calls it, and the tests call
// it in-process (the bad-input catalogue makes a thousand calls; a process
// start costs 0.35 s of shared-library loading).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <string>
#include <vector>
#include <map>

#include "command.hpp"
#include "common.hpp"
#include "groove/core/parameter.hpp"
#include "log.hpp"

namespace groove::app {

namespace {
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

// The nearest of `names` to `word`, if it is near enough to be a typo of it.
std::string nearest(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  std::size_t d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& n : names)
    if (const std::size_t e = editDistance(word, n); e < d) {
      d = e;
      best = n;
    }
  return best;
}

// "did you mean ...?" for an unknown option of the command given, or an unknown command.
void suggest(CLI::App& app, int argc, char** argv) {
  CLI::App* sub = nullptr;
  for (CLI::App* s : app.get_subcommands()) sub = s;
  std::vector<std::string> names;
  if (sub) {
    for (const CLI::Option* o : sub->get_options())
      for (const auto& n : o->get_lnames()) names.push_back("--" + n);
  } else {
    for (const CLI::App* s : app.get_subcommands({})) names.push_back(s->get_name());
  }
  for (int i = 1; i < argc; ++i) {
    std::string word = argv[i];
    if (sub && word.rfind("--", 0) != 0) continue;
    if (!sub && (i > 1 || word.rfind("-", 0) == 0)) continue;
    word = word.substr(0, word.find('='));
    if (std::find(names.begin(), names.end(), word) != names.end()) continue;
    if (const std::string n = nearest(word, names); !n.empty())
      std::cerr << "groove: '" << word << "' is not " << (sub ? "an option of groove " + sub->get_name() : "a command")
                << "; did you mean '" << n << "'?\n";
  }
}
}  // namespace

int runGroove(int argc, char** argv) {
  CLI::App app{"groove: design grooves on a friction surface for a target static friction "
               "coefficient mu_M (Iwashita, Matsukawa, Otsuki). Units are consistent and "
               "user-chosen; defaults are the paper's values with E = rho = H = 1."};
  app.set_version_flag("--version", std::string("groove ") + version());
  app.require_subcommand(1);
  // -q / -v anywhere on the line (before or after the command: fallthrough).
  bool quiet = false, verbose = false;
  CLI::Option* q = app.add_flag("-q,--quiet", quiet,
                                "only errors and the final result: no stage, progress or warning lines");
  app.add_flag("-v,--verbose", verbose,
               "more detail: the resolved inputs, progress lines every 10 s in a log, solver counters")
      ->excludes(q);
  app.fallthrough();
  setVerbosity(Verbosity::Normal);  // (the tests call this function many times in one process)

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
    suggest(app, argc, argv);
    return kExitBadInput;
  }
  setVerbosity(quiet ? Verbosity::Quiet : verbose ? Verbosity::Verbose : Verbosity::Normal);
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
