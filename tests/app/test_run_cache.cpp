// The run cache sets a case's parameters by name (ParamRegistry::assign), not by
// building a command line. These tests hold it to the command line: the same
// inputs give the same resolved parameters and so the same cache key as
// `groove simulate FLAGS` parsed by CLI11, and a bad value is refused, naming
// its parameter, as the flag would be.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <filesystem>

#include "groove/core/parameter.hpp"
#include "simulate_command.hpp"
#include "sweep.hpp"

namespace groove::app {
namespace {

// The key of `groove simulate ARGS` as the command line resolves it.
std::string commandLineKey(std::vector<std::string> args) {
  CLI::App app;
  SimulateCommand cmd;
  cmd.setup(app);
  std::reverse(args.begin(), args.end());  // CLI11 takes them last first
  app.parse(args);
  return fnv1a64(canonicalInputs(cmd.resolve()));
}

std::string cacheDir() {
  const auto d = std::filesystem::temp_directory_path() / "groove-test-run-cache";
  std::filesystem::create_directories(d);
  return d.string();
}

TEST(RunCache, ACaseKeysAsTheSameCommandLine) {
  const RunCache cache(cacheDir());
  // a real, an integer, a string, a switch, underscore and dash spellings, a label
  const CaseInputs c{{"label", "first"},  {"dx", "0.25"},  {"nx", "1"},
                     {"phi", "0.25"},     {"mu_s", "0.36"}, {"cycles", "2"},
                     {"uniform-y", "true"}, {"full", "false"}, {"integrator", "implicit"},
                     {"pext", "3e-3"}};
  EXPECT_EQ(cache.key(c), commandLineKey({"--dx", "0.25", "--nx", "1", "--phi", "0.25", "--mu-s", "0.36",
                                          "--cycles", "2", "--uniform-y", "--integrator", "implicit",
                                          "--pext", "3e-3"}));
  // defaults resolved from other inputs (the mesh from phi) enter the key too
  EXPECT_EQ(cache.key({{"phi", "0.5"}, {"depth", "0.5"}}), commandLineKey({"--phi", "0.5", "--depth", "0.5"}));
  EXPECT_EQ(cache.key({}), commandLineKey({}));
}

TEST(RunCache, EveryInputChangesTheKeyButTheLabel) {
  const RunCache cache(cacheDir());
  const CaseInputs base{{"dx", "0.25"}, {"nx", "1"}};
  const std::string k = cache.key(base);
  auto with = [&](const std::string& name, const std::string& value) {
    CaseInputs c = base;
    c[name] = value;
    return cache.key(c);
  };
  EXPECT_EQ(with("label", "anything"), k);
  EXPECT_NE(with("phi", "0.25"), k);
  EXPECT_NE(with("mu_k", "0.21"), k);
  EXPECT_NE(with("uniform-y", "true"), k);
  EXPECT_NE(with("cycles", "3"), k);
  EXPECT_EQ(with("full", "false"), k) << "a switch left off is the default";
  EXPECT_EQ(with("dx", "2.5e-1"), k) << "the value counts, not its spelling";
}

// The refusal names the parameter, as its flag's would.
void expectRefused(const CaseInputs& c, const std::string& parameter, const std::string& why) {
  const RunCache cache(cacheDir());
  try {
    cache.key(c);
    ADD_FAILURE() << parameter << " accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), parameter) << e.what();
    EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
  }
}

TEST(RunCache, ABadCaseIsRefusedNamingItsParameter) {
  expectRefused({{"bogus", "1"}}, "bogus", "not a parameter");
  expectRefused({{"cycles", "1.5"}}, "cycles", "not an integer");
  expectRefused({{"cycles", ""}}, "cycles", "not an integer");
  expectRefused({{"cycles", "99999999999"}}, "cycles", "moderate size");
  expectRefused({{"dx", "inf"}}, "dx", "not a finite number");
  expectRefused({{"dx", "nan"}}, "dx", "not a finite number");
  expectRefused({{"dx", "0.1x"}}, "dx", "not a number");
  expectRefused({{"dx", "1e300"}}, "dx", "magnitude");
  expectRefused({{"uniform_y", "yes"}}, "uniform-y", "true or false");
  // validation after assignment: the same checks as the command line
  expectRefused({{"phi", "1.5"}}, "phi", "phi");
  expectRefused({{"integrator", "leapfrog"}}, "integrator", "implicit");
}

TEST(ParamRegistry, AssignSetsTheValueAndCountsAsGiven) {
  ParamRegistry r;
  double x = 1;
  int n = 2;
  bool b = false;
  std::string s = "a";
  r.add("g", "x-value", &x, "x", "-");
  r.add("g", "n", &n, "n");
  r.addFlag("g", "switch", &b, "b");
  r.add("g", "s", &s, "s");
  EXPECT_FALSE(r.given("x-value"));
  r.assign("x_value", "0.125");
  r.assign("n", "-7");
  r.assign("s", "text with spaces");
  r.assign("switch", "false");
  EXPECT_EQ(x, 0.125);
  EXPECT_EQ(n, -7);
  EXPECT_EQ(s, "text with spaces");
  EXPECT_TRUE(r.given("x-value") && r.given("n") && r.given("s"));
  EXPECT_FALSE(r.given("switch")) << "a switch set false is left off";
  r.assign("switch", "true");
  EXPECT_TRUE(b && r.given("switch"));
}

}  // namespace
}  // namespace groove::app
