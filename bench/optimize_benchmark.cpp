// Benchmark: the reduced-model design search (optimizeDesign), median of 21 runs
// per target and secondary objective, P_ext = 0.003 and 0.006.
//   ./build/bench/optimize_benchmark
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "groove/optimize/design_search.hpp"

using namespace groove;

int main() {
  std::printf("%6s %7s %-8s %10s %8s %s\n", "pext", "target", "objective", "median ms", "evals",
              "design (n_x, l_g, d)");
  for (double pext : {0.003, 0.006})
    for (double target : pext == 0.003 ? std::vector<double>{0.20, 0.22, 0.24, 0.26, 0.27}
                                       : std::vector<double>{0.16, 0.18, 0.19, 0.20, 0.21})
      for (Secondary s : {Secondary::Contact, Secondary::Shallow, Secondary::Robust, Secondary::Pillars}) {
        DesignProblem p;
        p.loading.pext = pext;
        p.target = target;
        p.objective = s;
        std::vector<double> t;
        DesignResult r;
        for (int k = 0; k < 21; ++k) {
          const auto t0 = std::chrono::steady_clock::now();
          r = optimizeDesign(p);
          t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
        std::sort(t.begin(), t.end());
        std::printf("%6.3f %7.3f %-8s %10.2f %8d (%d, %.4f, %.4f)\n", pext, target, toString(s),
                    1e3 * t[10], r.evaluations, r.design.nx, r.design.grooveWidth(), r.design.depth);
      }
}
