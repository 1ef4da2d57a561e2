// Example 3: a run on a mesh of the user's, made in gmsh.
//
// Sample run:   gmsh -3 ex3_block.geo -o block.msh      (examples/ex3_block.geo)
//               ex3_user_mesh block.msh                 2 bulk slips (seconds)
//
// Any tetrahedral .msh file (gmsh format 2.2 or 4.1) with the physical groups of
// docs/meshes.md (volume; contact on z = 0, top, plate, and symmetry for a half model)
// is a block groove can push: the geometry (L, W, H, the pillars) is measured from the
// mesh, the material, friction and loading are groove's defaults (the paper's), and
// groove::simulate() runs it, as `groove simulate --mesh block.msh` does. ex3_block.geo
// is an unstructured (Delaunay) half block with one pillar, phi = d = 0.5.
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <groove/groove.hpp>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: ex3_user_mesh MESH.msh [CYCLES]\n");
    return 2;
  }
  const int cycles = argc > 2 ? std::atoi(argv[2]) : 2;
  groove::RunSpec spec;
  try {
    // 1. The mesh: read, its groups and faces checked (ParameterError "mesh" names
    //    what is missing), and the design it fixes measured from it.
    auto mesh = std::make_shared<groove::Mesh>(groove::readBlockMesh(argv[1]));
    spec.design = groove::measureDesign(*mesh);
    spec.given_mesh = mesh;
  } catch (const groove::ParameterError& e) {
    std::fprintf(stderr, "ex3_user_mesh: %s\n", e.what());
    return 2;
  }
  const groove::GrooveDesign& g = spec.design;
  std::printf("mesh %s: %d nodes, %d tetrahedra, %s model\n", argv[1], spec.given_mesh->numNodes(),
              spec.given_mesh->numTets(), spec.given_mesh->half ? "half" : "full");
  std::printf("measured design: L %g, W %g, H %g, nx %d, phi %.6f, depth %.6f\n", g.L, g.W, g.H, g.nx, g.phi,
              g.depth);

  // 2. The run, as in example 1: implicit TR-BDF2, `cycles` bulk slips.
  spec.sim.cycles = cycles;
  spec.sim.analysis.v_rapid = 5 * spec.loading.V;
  const groove::RunResult result = groove::simulate(spec, nullptr);
  const groove::MeshRunResult& run = result.first;
  if (result.diverged || !run.mu_M) {
    std::fprintf(stderr, "ex3_user_mesh: no mu_M (%s)\n", run.sim.stop_reason.c_str());
    return 1;
  }
  for (const groove::BulkSlip& e : run.events)
    std::printf("  bulk slip at U/L = %.4e: mu_peak %.5f, S_c %.4f\n", e.U / g.L, e.mu_peak, e.S_c);
  std::printf("mu_M %.15g\n", *run.mu_M);
  std::printf("S_c %.15g\n", run.S_c.value_or(0));
  return 0;
}
