// libFuzzer target: the --config TOML reader of every physics subcommand (the
// ParamRegistry with the block, mesh and run parameters of `groove simulate`).
// Every input must either be accepted and validate, or be refused with a
// ParameterError whose message names its parameter. Anything else is a finding:
// another exception, a crash, or a sanitizer report (address, undefined).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "common.hpp"
#include "groove/core/parameter.hpp"

// The fuzz target has no generated version file.
const char* groove_version_string() { return "fuzz"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace groove;
  static const std::string path = "/tmp/groove_fuzz_" + std::to_string(::getpid()) + ".toml";
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  CLI::App app;
  app::ParamRegistry reg(app);
  reg.addConfigOption();
  Loading loading;
  app::DesignInput design;
  Material material;
  Friction friction;
  app::addBlockParameters(reg, loading, design, material, friction);
  double dx = 0, u_max = 0;
  int cycles = 0;
  std::string integrator = "implicit";
  bool full = false;
  reg.add("mesh", "dx", &dx, "cell size", "length");
  reg.addFlag("mesh", "full", &full, "full block");
  reg.add("run", "cycles", &cycles, "bulk slips");
  reg.add("run", "u-max", &u_max, "largest U", "length");
  reg.add("integrator", "integrator", &integrator, "implicit or explicit");
  try {
    app.parse(std::vector<std::string>{path, "--config"});
    reg.applyConfig();
    const GrooveDesign g = design.resolve(reg);
    material.validate();
    friction.validate();
    loading.validate();
    require("dx", dx, nonNegative());
    (void)app::parameterAttributes(reg);
    (void)g;
  } catch (const ParameterError& e) {
    const std::string what = e.what();
    if (e.parameter().empty() || what.find(e.parameter()) == std::string::npos) {
      std::fprintf(stderr, "ParameterError does not name its parameter '%s': %s\n",
                   e.parameter().c_str(), what.c_str());
      std::abort();
    }
  }
  return 0;
}
