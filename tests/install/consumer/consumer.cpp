// Built against the installed package only: a short 3D run of the flat block (the
// coarse H/4 half mesh, two bulk slips) written to a run file, its result against the
// reduced model, and an NLopt design search, so that every library and dependency
// (gmsh, CHOLMOD, LAPACK, HDF5, Ceres, NLopt, OpenMP) is linked and called.
//   consumer RUN.h5
#include <cmath>
#include <cstdio>

#include <groove/groove.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer RUN.h5\n");
    return 2;
  }
  groove::RunSpec spec;
  spec.design.phi = 0;
  spec.design.depth = 0;
  spec.mesh.dx = 0.25;
  spec.mesh.half = true;
  spec.sim.cycles = 2;
  spec.sim.analysis.v_rapid = 5 * spec.loading.V;
  spec.out = argv[1];
  const groove::RunResult r = groove::simulate(spec);
  const groove::MeshRunResult& m = r.first;
  std::printf("groove %s: %ld nodes, %d bulk slips, mu_M %.6f, S_c %.4f\n", GROOVE_VERSION, m.nodes,
              m.cycles, m.mu_M.value_or(NAN), m.S_c.value_or(NAN));

  const groove::ReducedModel flat(spec.material, spec.friction, spec.loading, spec.design, 0.2);
  groove::DesignProblem p;
  p.target = 0.25;
  const groove::DesignResult d = groove::optimizeDesign(p);
  std::printf("reduced model: flat mu_M %.6f; design for 0.25: n_x %d, phi %.4f, depth %.4f, mu_M %.9f\n",
              flat.muM(), d.design.nx, d.design.phi, d.design.depth, d.mu_M);

  // The coarse FEM overestimates mu_M, but it stays between mu_K and mu_S and above the
  // reduced model's flat block (DESIGN.md section 3).
  const bool ok = m.cycles == 2 && m.mu_M && *m.mu_M > flat.muM() && *m.mu_M < spec.friction.mu_s &&
                  std::abs(d.mu_M - p.target) < 1e-6;
  if (!ok) std::fprintf(stderr, "consumer: unexpected result\n");
  return ok ? 0 : 1;
}
