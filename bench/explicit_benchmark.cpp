// Benchmark: cost of one explicit step (nanoseconds per node), with and without
// the energy accounting, on 1 and 2 threads side by side (median of 5 runs of
// `steps` steps each), for the flat block at several mesh sizes.
//   ./build/bench/explicit_benchmark [steps]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "groove/geometry/generator.hpp"
#include "groove/solver/explicit_integrator.hpp"
#include "groove/solver/relaxation.hpp"

using namespace groove;

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 2000;
  std::printf("explicit step cost, flat block L=4, median of 5 x %d steps\n", steps);
  std::printf("%6s %8s | %-26s | %-26s\n", "H/dx", "nodes", "ns/node/step energies 1t 2t x",
              "ns/node/step plain 1t 2t x");
  for (int div : {4, 6, 8, 12}) {
    GrooveDesign g;
    g.phi = 0;
    g.depth = 0;
    MeshOptions mo;
    mo.dx = 1.0 / div;
    const BlockModel b(generateMesh(g, mo), g, Material{}, Friction{}, Loading{});
    const RelaxationResult r = relax(b);
    double ns[2][2];
    for (int e = 0; e < 2; ++e)
      for (int th = 1; th <= 2; ++th) {
        omp_set_num_threads(th);
        std::vector<double> t;
        for (int rep = 0; rep < 5; ++rep) {
          ExplicitOptions o;
          o.energies = e == 0;
          ExplicitIntegrator in(b, r, o);
          const auto t0 = std::chrono::steady_clock::now();
          for (int s = 0; s < steps; ++s) in.step();
          t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
        std::sort(t.begin(), t.end());
        ns[e][th - 1] = t[2] / steps / b.mesh().numNodes() * 1e9;
      }
    std::printf("%6d %8d | %7.1f %7.1f %6.2fx      | %7.1f %7.1f %6.2fx\n", div, b.mesh().numNodes(),
                ns[0][0], ns[0][1], ns[0][0] / ns[0][1], ns[1][0], ns[1][1], ns[1][0] / ns[1][1]);
  }
}
