// Benchmark: the 1D reduced dynamics to five bulk slips with 200 elements
// (meant to stay under 2 s). Prints the median wall time of five runs and the
// step counts, for the flat block and kappa = 0.5 at P_ext = 0.003.
//   ./build/bench/reduced_1d_benchmark
#include <algorithm>
#include <cstdio>
#include <vector>

#include "groove/reduced/reduced_dynamics.hpp"

int main() {
  using namespace groove;
  for (double phi : {0.0, 0.5}) {
    GrooveDesign g;
    g.phi = phi;
    g.depth = 0.5;
    const ReducedModel m(Material{}, Friction{}, Loading{}, g, 0.2);
    std::vector<double> wall;
    ReducedDynamicsResult res;
    double mu = 0;
    for (int rep = 0; rep < 5; ++rep) {
      ReducedDynamicsOptions o;
      o.elements = 200;
      o.cycles = 5;
      ReducedDynamics dyn(m, o);
      res = dyn.run();
      wall.push_back(res.wall_s);
      mu = dyn.analysis().muM().value_or(0);
    }
    std::sort(wall.begin(), wall.end());
    std::printf("kappa = %.2f: 5 bulk slips, 200 elements: median wall %.3f s (min %.3f, max %.3f), "
                "%ld steps (%ld rejected), %ld Newton iterations, mu_M %.5f\n",
                m.kappa(), wall[2], wall[0], wall[4], res.steps, res.rejected,
                res.newton_iterations, mu);
  }
}
