// groove mesh: the parametric gmsh mesh of the grooved block, on its own.
#include <chrono>
#include <cstdio>
#include <iostream>

#include "command.hpp"
#include "common.hpp"
#include "groove/core/parameter.hpp"
#include "groove/geometry/generator.hpp"
#include "groove/geometry/mesh_stats.hpp"
#include "groove/geometry/msh_io.hpp"

namespace groove::app {
namespace {

class MeshCommand : public Command {
 public:
  void setup(CLI::App& cmd) override {
    reg_ = std::make_unique<ParamRegistry>(cmd);
    auto& r = *reg_;
    r.addConfigOption();
    addDesign(r, design_);
    r.add("mesh", "dx", &opt_.dx, "cell size at the contact face and plate edge (H/48: the paper)",
          "length");
    r.add("mesh", "grading", &opt_.grading,
          "cell growth ratio away from the contact face and the plate edge, 1 <= grading <= 1.5",
          "-");
    r.add("mesh", "dx-max", &opt_.dx_max, "largest graded cell (0: no cap)", "length");
    r.addFlag("mesh", "uniform-y", &opt_.uniform_y,
              "graded meshes: keep y cells dx (grade z only, the whole contact face at dx)");
    r.addFlag("mesh", "half", &opt_.half, "mesh x in [0, W/2] with a symmetry face at x = W/2");
    r.add("mesh", "msh-version", &version_, "gmsh file format: 4.1 or 2.2");
    r.add("output", "out", &out_, "output .msh file")->required();
    r.addFlag("output", "json", &json_, "print one JSON object on stdout");
  }

  int run() override {
    reg_->applyConfig();
    const GrooveDesign g = design_.resolve(*reg_);
    validate(g, opt_);
    const MshVersion v = parseMshVersion(version_);
    if (reg_->writeConfigRequested()) {
      reg_->writeConfig();
      return 0;
    }
    checkOutputPath(out_);

    const auto t0 = std::chrono::steady_clock::now();
    const Mesh mesh = generateMesh(g, opt_);
    const double t_mesh = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    writeMsh(mesh, out_, v);
    const MeshStats s = meshStats(mesh);

    nlohmann::json j = {{"out", out_},
                        {"nodes", s.nodes},
                        {"tetrahedra", s.tets},
                        {"volume", s.volume},
                        {"contact_area", s.contact_area},
                        {"min_quality", s.min_quality},
                        {"quality_measure", "normalized radius ratio 3 r_in / r_circ"},
                        {"h_min", s.h_min},
                        {"h_max", s.h_max},
                        {"half", s.half},
                        {"faces", s.faces},
                        {"phi", g.phi},
                        {"groove_width", g.grooveWidth()},
                        {"mesh_s", t_mesh}};
    if (json_) {
      std::cout << j.dump(2) << "\n";
    } else {
      std::printf("%s: %d nodes, %d tetrahedra (%.2f s)\n", out_.c_str(), s.nodes, s.tets, t_mesh);
      std::printf("  volume %.10g, contact area %.10g%s\n", s.volume, s.contact_area,
                  s.half ? " (half model)" : "");
      std::printf("  worst radius ratio %.3f, edges %.4g .. %.4g\n", s.min_quality, s.h_min,
                  s.h_max);
      for (const auto& [name, n] : s.faces) std::printf("  group %-9s %d triangles\n", name.c_str(), n);
    }
    return 0;
  }

 private:
  std::unique_ptr<ParamRegistry> reg_;
  DesignInput design_;
  MeshOptions opt_{1.0 / 16.0};
  std::string version_ = "4.1";
  std::string out_;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> makeMeshCommand() { return std::make_unique<MeshCommand>(); }

}  // namespace groove::app
