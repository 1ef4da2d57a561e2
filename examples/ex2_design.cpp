// Example 2: grooves for a target mu_M, from FEM runs through a calibrated reduced model.
//
// Sample runs:  ex2_design             the H/4 half mesh (seconds)
//               ex2_design 0.125       dx = H/8 (minutes)
//
// The design loop of `groove optimize` in four library calls:
//   1. groove::simulate()        3D FEM runs of two grooved designs (n_x = 1, depth 0.5,
//                                phi = 0.25 and 0.5): their mu_M and S_c;
//   2. groove::calibrateAlpha()  the reduced model's alpha (paper Sect. 3.2), fitted by
//                                Ceres so that its closed-form mu_M and S_c match them;
//   3. groove::optimizeDesign()  the NLopt search for the groove width, depth and pillar
//                                count that give a target mu_M (halfway between the two
//                                runs) in the calibrated model, keeping the most contact;
//   4. groove::simulate()        the FEM run of that design: how well the calibrated
//                                reduced model predicted it.
// `groove optimize --verify` goes on from step 4 and corrects the design until the FEM
// meets the target (optimize/verify.hpp).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <groove/groove.hpp>

// One FEM run of a design on the uniform half mesh of side dx, as in example 1.
static groove::MeshRunResult femRun(const groove::GrooveDesign& design, double dx) {
  groove::RunSpec spec;
  spec.design = design;
  spec.mesh.dx = dx;
  spec.mesh.half = true;
  spec.sim.cycles = 6;
  spec.sim.analysis.v_rapid = 5 * spec.loading.V;
  const groove::RunResult r = groove::simulate(spec);
  if (r.diverged || !r.first.mu_M || !r.first.S_c) {
    std::fprintf(stderr, "ex2_design: the run of phi %g gave no mu_M (%s)\n", design.phi,
                 r.first.sim.stop_reason.c_str());
    std::exit(1);
  }
  return r.first;
}

int main(int argc, char** argv) {
  const double dx = argc > 1 ? std::atof(argv[1]) : 0.25;
  const groove::Material material;  // the paper's values, as simulate() uses by default
  const groove::Friction friction;
  const groove::Loading loading;

  // 1. FEM runs of two grooved designs.
  std::vector<groove::CalibrationPoint> points;
  for (double phi : {0.25, 0.5}) {
    groove::GrooveDesign g;
    g.nx = 1;
    g.phi = phi;
    g.depth = 0.5;
    const groove::MeshRunResult run = femRun(g, dx);
    std::printf("FEM phi %g depth %g: mu_M %.17g S_c %.17g (%d cycles%s)\n", phi, g.depth, *run.mu_M,
                *run.S_c, run.cycles, run.periodic ? ", periodic" : "");
    groove::CalibrationPoint p;
    p.pext = loading.pext;
    p.phi = g.phi;
    p.depth = g.depth;
    p.L = g.L;
    p.H = g.H;
    p.mu_M = *run.mu_M;
    p.S_c = *run.S_c;
    points.push_back(p);
  }

  // 2. alpha from both quantities of both runs.
  groove::CalibrationOptions copt;
  copt.fit = groove::FitQuantity::Both;
  const groove::CalibrationResult cal = groove::calibrateAlpha(points, material, friction, copt);
  std::printf("alpha %.17g\n", cal.alpha);
  std::printf("  95%% interval [%.4f, %.4f], rms mu_M residual %.4f, rms S_c residual %.4f\n", cal.ci95_lo,
              cal.ci95_hi, cal.rms_mu_M, cal.rms_S_c);

  // 3. The design for the target; the FEM check's mesh needs two cells across a pillar.
  groove::DesignProblem problem;
  problem.material = material;
  problem.friction = friction;
  problem.loading = loading;
  problem.alpha = cal.alpha;
  problem.target = 0.5 * (points[0].mu_M + points[1].mu_M);
  problem.bounds.min_pillar = 2 * dx;
  const groove::DesignResult d = groove::optimizeDesign(problem);
  std::printf("target %.17g\n", problem.target);
  std::printf("design nx %d phi %.15g depth %.15g kappa %.6f\n", d.design.nx, d.design.phi, d.design.depth,
              d.kappa);
  std::printf("  reduced model mu_M %.6f (%d evaluations)\n", d.mu_M, d.evaluations);

  // 4. The FEM of the design against the target.
  const groove::MeshRunResult check = femRun(d.design, dx);
  std::printf("FEM of the design: mu_M %.6f, %+.4f from the target\n", *check.mu_M, *check.mu_M - problem.target);
  return 0;
}
