// Benchmark: what ordering the contact face last costs on the z-graded family
// (--uniform-y: the whole face at dx, cells growing in z only), flat block, half
// model, on the iteration matrix of a typical sticking step. Side by side on the
// same A: CHOLMOD supernodal LL^T of the bulk block A_bb alone (its own AMD/METIS
// ordering: what a face method that applies S through bulk solves would hold), and
// SchurFactor's factorization of [bulk, face] with the face last (what the dense
// face method holds, S included). Factor memory from the factors' sizes; one
// factorization each (seconds), solves the median of 3.
//   ./build/bench/face_fill_benchmark [H/dx ...]
#include <Eigen/CholmodSupport>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <vector>

#include "groove/geometry/generator.hpp"
#include "groove/solver/block.hpp"
#include "groove/solver/schur_factor.hpp"
#include "bench_util.hpp"
#include "z_graded_block.hpp"
#include "iteration_matrix.hpp"

using namespace groove;
using SpMat = Eigen::SparseMatrix<double>;

int main(int argc, char** argv) {
  const std::vector<int> divs = divisions(argc, argv, {12, 16, 24});
  std::printf("z-graded flat block (grading 1.2 up to H/4), half model; MiB of factor values\n");
  std::printf("%5s %7s %7s %6s | %-30s | %-36s\n", "H/dx", "nodes", "n_b", "n_t",
              "A_bb alone: factor s  MiB  solve s", "face last: factor s  MiB  (S MiB)  solve s");
  for (int div : divs) {
    const BlockModel b = zGradedFlatBlock(div);
    const int n = b.numDofs();
    const SpMat A = iterationMatrix(b);
    int nb = 0, nt = 0;
    const std::vector<int> tmap = faceLastOrder(b, nb, nt);
    std::vector<int> bmap(n, -1);  // the bulk alone
    for (int i = 0; i < n; ++i)
      if (tmap[i] >= 0 && tmap[i] < nb) bmap[i] = tmap[i];
    const SpMat Abb = sub(A, bmap, nb, bmap, nb), Aall = sub(A, tmap, nb + nt, tmap, nb + nt);
    const Eigen::VectorXd r = Eigen::VectorXd::Random(nb);

    Eigen::CholmodSupernodalLLT<SpMat> chol;
    const double t_chol = seconds([&] { chol.compute(Abb); }, 1);
    const double m_chol = chol.cholmod().lnz * 8.0 / (1 << 20);
    const double s_chol = seconds([&] { Eigen::VectorXd x = chol.solve(r); }, 3);

    detail::SchurFactor sf;
    const double t_sf = seconds([&] { sf.compute(Aall, nb); }, 1);
    const double m_sf = sf.factorNonZeros() * 8.0 / (1 << 20);
    const double m_s = double(nt) * nt * 8.0 / (1 << 20);
    const double s_sf = seconds([&] { Eigen::VectorXd x = sf.solveLeading(r); }, 3);
    std::printf("%5d %7d %7d %6d | %9.2f %8.1f %9.4f   | %9.2f %8.1f %8.1f %9.4f\n", div,
                int(b.mesh().numNodes()), nb, nt, t_chol, m_chol, s_chol, t_sf, m_sf, m_s, s_sf);
    std::fflush(stdout);
  }
}
