// Benchmark: the kernels of an implicit step one at a time, at the thread count
// of the process (run it with OMP_NUM_THREADS=1, then 2; OMP_THREAD_LIMIT set as
// groove sets it): the condense + expand sweeps with the cached factor in single
// precision, the face LU, and the K, C products. Flat block, half model; the
// iteration matrix of a sticking-phase step (d = 0.05 eta_t / E1).
//   OMP_THREAD_LIMIT=2 OMP_NUM_THREADS=2 ./build/bench/threads_benchmark [H/dx ...]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <vector>

#include "../solver/src/dense_lapack.hpp"
#include "../solver/src/sparse_util.hpp"
#include "groove/geometry/generator.hpp"
#include "groove/solver/block.hpp"
#include "groove/solver/schur_factor.hpp"
#include "iteration_matrix.hpp"

using namespace groove;
using SpMat = Eigen::SparseMatrix<double>;

namespace {
// Median of 5 batches, per repetition.
double seconds(const std::function<void()>& f, int reps) {
  std::vector<double> t;
  for (int b = 0; b < 5; ++b) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r) f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps);
  }
  std::sort(t.begin(), t.end());
  return t[2];
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<int> divs;
  for (int i = 1; i < argc; ++i) divs.push_back(std::atoi(argv[i]));
  if (divs.empty()) divs = {8, 12};
  std::printf("threads %d; milliseconds per call, median of 5 batches\n", omp_get_max_threads());
  std::printf("%5s %7s %5s | %9s %9s %9s\n", "H/dx", "n", "n_t", "sweeps", "face LU", "K,C prod");
  for (int div : divs) {
    GrooveDesign g;
    g.phi = 0;
    MeshOptions mo;
    mo.dx = 1.0 / div;
    mo.half = true;
    const BlockModel b(generateMesh(g, mo), g, Material{}, Friction{}, Loading{});
    const int n = b.numDofs();
    const SpMat A = iterationMatrix(b);
    int nb = 0, nt = 0;
    const std::vector<int> map = faceLastOrder(b, nb, nt);
    detail::SchurFactor sf;
    sf.compute(detail::submatrix(A, map, nb + nt, map, nb + nt), nb);
    sf.setSinglePrecision(true);
    const Eigen::VectorXd r = Eigen::VectorXd::Random(nb + nt), xt = Eigen::VectorXd::Random(nt);
    Eigen::VectorXd y;
    const double t_sweep = seconds([&] {
      sf.condense(r, y);
      sf.expand(y, xt);
    }, 200);
    detail::DenseLU lu;
    const Eigen::MatrixXd S = sf.schur();
    const double t_lu = seconds([&] { lu.compute(S); }, 20);
    SpMat K = b.bulk().stiffness(), C = b.bulk().viscosity();
    K.makeCompressed();
    C.makeCompressed();
    const Eigen::VectorXd v = Eigen::VectorXd::Random(n);
    Eigen::VectorXd Kv, Cv;
    const double t_prod = seconds([&] { detail::symmetricProducts(K, C, v, Kv, Cv); }, 200);
    std::printf("%5d %7d %5d | %9.3f %9.3f %9.3f\n", div, nb + nt, nt, 1e3 * t_sweep, 1e3 * t_lu, 1e3 * t_prod);
  }
}
