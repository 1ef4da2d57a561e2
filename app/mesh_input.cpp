#include "mesh_input.hpp"

#include <cmath>
#include <cstdio>

#include "groove/core/parameter.hpp"
#include "groove/geometry/block_mesh.hpp"
#include "hash.hpp"

namespace groove::app {

namespace {

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

// A given flag must be the mesh's value; the mesh's is taken otherwise.
void agree(const ParamRegistry& reg, const std::string& name, double given, double measured, double tol,
           const std::string& path) {
  if (reg.given(name) && !(std::abs(given - measured) <= tol))
    throw ParameterError(name, "parameter '" + name + "' = " + num(given) + " contradicts the mesh '" + path +
                                   "', whose " + name + " is " + num(measured) +
                                   " (leave it out: with --mesh the mesh fixes the geometry)");
}

}  // namespace

MeshInput readMeshInput(const std::string& path, const ParamRegistry& reg, DesignInput& design) {
  for (const char* flag : {"dx", "grading", "dx-max", "uniform-y"})
    require(flag, !reg.given(flag),
            std::string("shapes a generated mesh; with --mesh the mesh is the file's (leave --") + flag + " out)");
  MeshInput in;
  in.hash = fileHash(path, "mesh");
  auto mesh = std::make_shared<Mesh>(readBlockMesh(path));
  require("full", !(mesh->half && reg.given("full")),
          "the mesh '" + path + "' is a half model (it has a 'symmetry' group); give a full mesh or leave --full out");
  const GrooveDesign m = measureDesign(*mesh);
  GrooveDesign& g = design.design;
  const double tol = 1e-6 * std::max({m.L, m.W, m.H});
  agree(reg, "L", g.L, m.L, tol, path);
  agree(reg, "W", g.W, m.W, tol, path);
  agree(reg, "H", g.H, m.H, tol, path);
  agree(reg, "phi", g.phi, m.phi, 1e-6, path);
  agree(reg, "groove-width", design.groove_width, m.grooveWidth(), tol, path);
  const bool flat = m.phi == 0;
  if (!flat) {
    require("nx", !reg.given("nx") || g.nx == m.nx,
            std::to_string(g.nx) + " contradicts the mesh '" + path + "', which has " +
                std::to_string(m.nx) + " pillars (leave it out: with --mesh the mesh fixes the geometry)");
    agree(reg, "depth", g.depth, m.depth, tol, path);
  }
  const GrooveDesign given = g;
  g = m;
  if (flat) {  // n_x and d of a flat block describe nothing: as given, or 1 and 0
    g.nx = reg.given("nx") ? given.nx : 1;
    g.depth = reg.given("depth") ? given.depth : 0;
  }
  if (reg.given("groove-width")) design.groove_width = g.grooveWidth();
  in.mesh = std::move(mesh);
  return in;
}

}  // namespace groove::app
