#include "common.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "groove/core/parameter.hpp"

const char* groove_version_string();  // generated at build time (cmake/version.cmake)

namespace groove::app {

const char* version() { return groove_version_string(); }

std::string shortest(double x) {
  char buf[32];
  for (int p = 6; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

void applyDefaultMesh(const GrooveDesign& g, MeshOptions& m, bool grading_given, bool dx_max_given) {
  m.dx = g.H / 12;
  if (g.phi > 0) m.dx = std::min(m.dx, (g.W / g.nx - g.grooveWidth()) / 2);
  if (!grading_given) m.grading = 1.2;
  if (!dx_max_given) m.dx_max = std::max(g.H / 4, m.dx);
}

GrooveDesign DesignInput::resolve(const ParamRegistry& reg) const {
  GrooveDesign g = design;
  if (reg.given("groove-width")) {
    require("groove-width", !reg.given("phi"), "give either phi or groove-width, not both");
    g = GrooveDesign::fromGrooveWidth(g.L, g.W, g.H, g.nx, groove_width, g.depth);
  }
  g.validate();
  return g;
}

void addMaterial(ParamRegistry& reg, Material& m) {
  reg.add("material", "E", &m.E, "Young's modulus E", "pressure");
  reg.add("material", "nu", &m.nu, "Poisson's ratio nu, -1 < nu < 0.5", "-");
  reg.add("material", "rho", &m.rho, "density rho", "mass/length^3");
  reg.add("material", "eta1", &m.eta1, "shear-like viscosity eta1 (sigma_V = eta1 deps/dt + ...)",
          "pressure*time");
  reg.add("material", "eta2", &m.eta2, "volumetric viscosity eta2 (... + eta2 tr(deps/dt) I)",
          "pressure*time");
}

void addFriction(ParamRegistry& reg, Friction& f) {
  reg.add("friction", "mu-s", &f.mu_s, "local static friction coefficient mu_S", "-");
  reg.add("friction", "mu-k", &f.mu_k, "local kinetic friction coefficient mu_K", "-");
  reg.add("friction", "vc", &f.vc, "velocity-weakening scale v_c", "velocity");
  reg.add("friction", "ve", &f.ve, "regularisation speed v_e (slip when v > v_e)", "velocity");
}

void addLoading(ParamRegistry& reg, Loading& l) {
  reg.add("loading", "pext", &l.pext, "external pressure P_ext on the top face", "pressure");
  reg.add("loading", "V", &l.V, "plate velocity V", "velocity");
}

void addDesign(ParamRegistry& reg, DesignInput& d) {
  auto& g = d.design;
  reg.add("design", "L", &g.L, "block length L (driving direction y)", "length");
  reg.add("design", "W", &g.W, "block width W (x)", "length");
  reg.add("design", "H", &g.H, "block height H (z)", "length");
  reg.add("design", "nx", &g.nx, "number of pillars n_x (>= 1)");
  reg.add("design", "phi", &g.phi, "non-contact fraction phi = l_g n_x / W, 0 <= phi < 1", "-");
  if (auto* o = reg.add("design", "groove-width", &d.groove_width,
                        "groove width l_g (instead of phi); default: from phi", "length"))
    o->default_str("from phi");
  reg.add("design", "depth", &g.depth, "groove depth d, 0 <= d <= H", "length");
}

void addBlockParameters(ParamRegistry& reg, Loading& l, DesignInput& d, Material& m, Friction& f) {
  addLoading(reg, l);
  addDesign(reg, d);
  addMaterial(reg, m);
  addFriction(reg, f);
}

void requireWritable(const std::string& name, const std::string& path) {
  namespace fs = std::filesystem;
  require(name, !path.empty(), "must be a file path");
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  require(name, fs::is_directory(dir), "directory '" + dir.string() + "' does not exist");
  require(name, access(dir.c_str(), W_OK) == 0, "directory '" + dir.string() + "' is not writable");
  require(name, !fs::is_directory(p), "'" + path + "' is a directory");
}

void requireCreatableDir(const std::string& name, const std::string& path) {
  namespace fs = std::filesystem;
  require(name, !path.empty(), "must be a directory path");
  fs::path p(path);
  if (fs::exists(p)) {
    require(name, fs::is_directory(p), "'" + path + "' is not a directory");
    require(name, access(p.c_str(), W_OK) == 0, "directory '" + path + "' is not writable");
    return;
  }
  // created with its parents: the nearest existing ancestor must be a writable directory
  fs::path up = fs::absolute(p).parent_path();
  while (!fs::exists(up)) up = up.parent_path();
  require(name, fs::is_directory(up) && access(up.c_str(), W_OK) == 0,
          "'" + path + "' cannot be created: '" + up.string() + "' is not a writable directory");
}

std::string fileKey(std::string flag) {
  std::replace(flag.begin(), flag.end(), '-', '_');
  return flag;
}

AttributeMap parameterAttributes(const ParamRegistry& reg) {
  AttributeMap m;
  for (const auto& kv : reg.values())  // (no structured binding: clang 14 cannot capture one)
    std::visit([&](const auto& x) { m[fileKey(kv.first)] = x; }, kv.second);
  m["code"] = std::string("groove");
  m["version"] = std::string(version());
  return m;
}

UnitMap parameterUnits(const ParamRegistry& reg) {
  UnitMap m;
  for (const auto& [name, unit] : reg.units()) m[fileKey(name)] = unit;
  return m;
}

nlohmann::json toJson(const AttributeMap& m) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& kv : m) std::visit([&](const auto& x) { j[kv.first] = x; }, kv.second);
  return j;
}

}  // namespace groove::app
