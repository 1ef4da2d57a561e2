// Benchmark: the dense and the hierarchical (hodlr) face methods side by side on
// the same factorization of A(d) (d = 0.05 eta_t / E1, a sticking step), z-graded
// flat block (--uniform-y, grading 1.2 up to H/4), half model, every node closed,
// a friction linearization with half the nodes sticking. Per method: making the
// face system (hodlr: the compression), a refresh (linearize), a solve, a product
// S x, and the bytes held; hodlr also its largest rank and the relative difference
// of its solve from the dense one (whose LU is in float). Seconds, medians of 3 (of
// 31 for the solve and the product, which take milliseconds).
//   ./build/bench/face_method_benchmark [--tol RTOL] [H/dx ...]
#include <cstdio>
#include <cstring>
#include <random>

#include "groove/geometry/generator.hpp"
#include "groove/solver/implicit_integrator.hpp"
#include "../solver/src/compressed_schur.hpp"
#include "../solver/src/face_dofs.hpp"
#include "../solver/src/factor_cache.hpp"
#include "bench_util.hpp"
#include "z_graded_block.hpp"

using namespace groove;
using namespace groove::detail;

int main(int argc, char** argv) {
  double rtol = 1e-9;
  if (argc > 2 && std::strcmp(argv[1], "--tol") == 0) {
    rtol = std::atof(argv[2]);
    argv += 2;
    argc -= 2;
  }
  const std::vector<int> divs = divisions(argc, argv, {12, 16, 24});
  std::printf("z-graded flat block, half model, rtol %.0e; seconds (median of 3; solve, product of 31), MiB\n", rtol);
  std::printf("%5s %6s | %-40s | %-52s | %9s\n", "H/dx", "n_x", "dense: make  refresh    solve  product   MiB",
              "hodlr: make  refresh    solve  product   MiB  rank", "rel.diff");
  for (int div : divs) {
    const BlockModel b = zGradedFlatBlock(div);
    fem::SparseMatrix K = b.bulk().stiffness(), C = b.bulk().viscosity();
    const Eigen::VectorXd M = b.mass();
    FaceDofs dofs(b);
    dofs.classify(std::vector<Gap>(dofs.nodes(), Gap::Closed));
    ImplicitOptions opt;
    opt.face_solver = "dense";
    ImplicitStats stats;
    FactorCache cache(K, C, M, dofs, opt, stats);
    const auto& mat = b.bulk().material();
    const double d = 0.05 * mat.etaT() / mat.E1();
    SchurFactor& factor = cache.at(0, d).schur;
    const int nx = dofs.unknowns();

    FrictionLinearization lin;
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    lin.J.resize(dofs.nodes());
    for (int i = 0; i < dofs.nodes(); ++i) {
      const double stiff = u(rng) < 0.5 ? -1e3 : -1.0;
      lin.J[i] << stiff, 0.0, 0.0, stiff;
    }
    lin.w = Eigen::VectorXd::Zero(nx);
    for (int a = 0; a < nx; ++a)
      if (dofs.gz_row[a] >= 0) lin.w[a] = 0.3 * (2 * u(rng) - 1);
    const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(nx, -1.0, 2.0);

    struct Row { double make, refresh, solve, product, mib, model; Eigen::VectorXd x; };
    auto measure = [&](const std::string& method, std::unique_ptr<FaceSystem>& sys) {
      Row row;
      row.make = seconds([&] {
        sys = makeFaceSystem(method, factor, dofs, rtol);
        sys->setContact(dofs);
      });
      row.refresh = seconds([&] { sys->linearize(dofs, lin, d); });
      row.solve = seconds([&] { row.x = sys->solve(r); }, 31);
      Eigen::VectorXd Sx, x = r;
      row.product = seconds([&] {
        x[0] += 1e-3;  // a new x each time (hodlr keeps the last product)
        sys->applyS(x, Sx);
      }, 31);
      row.mib = sys->bytes() / (1 << 20);
      row.model = sys->refreshCost(nx);
      return row;
    };
    std::unique_ptr<FaceSystem> dn, hd;
    const Row a = measure("dense", dn), h = measure("hodlr", hd);
    const CompressedSchur cs(factor.schur(), dofs, rtol);
    std::printf("%5d %6d | %11.4f %8.4f %8.5f %8.5f %6.1f | %11.4f %8.4f %8.5f %8.5f %6.1f %5d | %9.2e\n", div, nx,
                a.make, a.refresh, a.solve, a.product, a.mib, h.make, h.refresh, h.solve, h.product, h.mib,
                cs.maxRank(), (h.x - a.x).norm() / a.x.norm());
    std::printf("      refresh / (solve + product): dense %.1f (model %.1f), hodlr %.1f (model %.1f)\n",
                a.refresh / (a.solve + a.product), a.model, h.refresh / (h.solve + h.product), h.model);
    std::fflush(stdout);
  }
}
