// Example 1: the flat block's static friction coefficient mu_M.
//
// Sample runs:  ex1_flat_block              the H/4 half mesh, 6 bulk slips (seconds)
//               ex1_flat_block 0.125 8      dx = H/8, 8 bulk slips (about a minute)
//
// The paper's block (L = 4, W = H = 1, its Kelvin-Voigt material and friction law,
// P_ext = 0.003; groove's defaults) without grooves, pressed onto the substrate and
// pushed at V by the plate, as one 3D FEM stick-slip run: groove::simulate(), the call
// `groove simulate` makes. It prints the stage lines, every bulk slip's peak F_T/F_N,
// the periodic mu_M, and the reduced model's closed form for the same block (paper
// Sect. 3.2, eqs. sc_ver1 and muM_Sc). A coarse mesh overestimates mu_M: the difference
// shrinks as dx does (docs/accuracy.md).
#include <cstdio>
#include <cstdlib>

#include <groove/groove.hpp>

// The run's stage lines (mesh, relaxation, integrator, memory plan) and its warnings.
class PrintStages : public groove::RunObserver {
 public:
  void message(int, const std::string& line) override { std::printf("  %s\n", line.c_str()); }
  void warning(int, const std::string& line) override { std::printf("  warning: %s\n", line.c_str()); }
};

int main(int argc, char** argv) {
  const double dx = argc > 1 ? std::atof(argv[1]) : 0.25;
  const int cycles = argc > 2 ? std::atoi(argv[2]) : 6;

  // 1. The design: the paper's block, no grooves (phi = 0). Material, friction and
  //    loading keep their defaults, the paper's values in units E = rho = H = 1.
  groove::RunSpec spec;
  spec.design.phi = 0;
  spec.design.depth = 0;

  // 2. The mesh: uniform tetrahedra of side dx, the half model x in [0, W/2] (the block
  //    is symmetric about x = W/2; results are for the whole block).
  spec.mesh.dx = dx;
  spec.mesh.half = true;

  // 3. The run: implicit TR-BDF2 (the default integrator) until the peaks of F_T/F_N
  //    repeat within 0.5% over three cycles, or after `cycles` bulk slips. The analysis
  //    takes a peak only while the contact face is slower than v_rapid.
  spec.sim.cycles = cycles;
  spec.sim.stop_when_periodic = true;
  spec.sim.analysis.v_rapid = 5 * spec.loading.V;

  // 4. Run it.
  std::printf("flat block, dx = %g, up to %d bulk slips\n", dx, cycles);
  PrintStages stages;
  const groove::RunResult result = groove::simulate(spec, &stages);
  const groove::MeshRunResult& run = result.first;
  if (result.diverged || !run.mu_M) {
    std::fprintf(stderr, "ex1_flat_block: no mu_M (%s)\n", run.sim.stop_reason.c_str());
    return 1;
  }

  // 5. Every cycle's peak, then the periodic value.
  for (const groove::BulkSlip& e : run.events)
    std::printf("  bulk slip at U/L = %.4e: mu_peak %.5f, S_c %.4f\n", e.U / spec.design.L, e.mu_peak, e.S_c);
  std::printf("%s after %ld steps, %d cycles\n", run.sim.stop_reason.c_str(), run.sim.steps, run.cycles);
  std::printf("mu_M %.15g\n", *run.mu_M);
  std::printf("S_c %.6f\n", run.S_c.value_or(0));
  std::printf("periodic %s\n", run.periodic ? "yes" : "no");

  // 6. The reduced model's closed form at the paper's alpha = 0.2.
  const groove::ReducedModel reduced(spec.material, spec.friction, spec.loading, spec.design, 0.2);
  std::printf("reduced model mu_M %.6f (S_c %.6f); FEM - reduced %+.4f\n", reduced.muM(), reduced.Sc(),
              *run.mu_M - reduced.muM());
  return 0;
}
