// Benchmark: threads inside CHOLMOD's factorization. The iteration matrix of the
// z-graded flat block (half model), ordered as groove orders it (the bulk by AMD, the
// contact face last), factorized by CHOLMOD (supernodal) with OpenBLAS on 1 and on 2
// threads, and with groove's tiles (TiledBlas: single-threaded OpenBLAS, tiles fixed
// by size) on 1 and 2 OpenMP threads, one after the other (medians of 3 on one
// symbolic analysis), and whether the solves agree to the bit. OpenBLAS's own
// threaded kernels round differently on another thread count; the tiles must not.
// ratio* = OpenBLAS on 1 thread against the tiles on 2.
//   OMP_THREAD_LIMIT=2 ./build/bench/cholmod_threads_benchmark [H/dx ...]
#include <dlfcn.h>
#include <omp.h>

#include <cholmod.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>

#include "../solver/src/tiled_blas.hpp"
#include "bench_util.hpp"
#include "iteration_matrix.hpp"
#include "z_graded_block.hpp"

using namespace groove;
using SpMat = Eigen::SparseMatrix<double>;

int main(int argc, char** argv) {
  using SetThreads = void (*)(int);
  auto setThreads = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (!setThreads) {
    std::printf("not OpenBLAS: nothing to measure\n");
    return 0;
  }
  std::printf("%5s %7s %5s | %-44s | %s\n", "", "", "", "OpenBLAS threads", "groove's tiles (TiledBlas) on OpenMP threads");
  std::printf("%5s %7s %5s | %9s %9s %7s %s | %9s %9s %7s %s\n", "H/dx", "n", "n_t", "1 thr s", "2 thr s", "ratio",
              "solves 1 vs 2", "1 thr s", "2 thr s", "ratio*", "solves 1 vs 2");
  for (int div : divisions(argc, argv, {16, 24})) {
    const BlockModel b = zGradedFlatBlock(div);
    const SpMat A = iterationMatrix(b);
    int nb = 0, nt = 0;
    const std::vector<int> map = faceLastOrder(b, nb, nt);
    SpMat lower = sub(A, map, nb + nt, map, nb + nt).triangularView<Eigen::Lower>();
    lower.makeCompressed();
    auto view = [](SpMat& M) {
      cholmod_sparse c{};
      c.nrow = c.ncol = std::size_t(M.rows());
      c.nzmax = std::size_t(M.nonZeros());
      c.p = M.outerIndexPtr();
      c.i = M.innerIndexPtr();
      c.x = M.valuePtr();
      c.stype = -1;
      c.itype = CHOLMOD_INT;
      c.xtype = CHOLMOD_REAL;
      c.dtype = CHOLMOD_DOUBLE;
      c.sorted = c.packed = 1;
      return c;
    };
    // As groove orders it: the bulk block by AMD, the contact face last.
    cholmod_common c;
    cholmod_start(&c);
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_AMD;
    SpMat Abb = lower.topLeftCorner(nb, nb);
    Abb.makeCompressed();
    cholmod_sparse cb = view(Abb);
    cholmod_factor* Lb = cholmod_analyze(&cb, &c);
    std::vector<int> perm(static_cast<int*>(Lb->Perm), static_cast<int*>(Lb->Perm) + nb);
    cholmod_free_factor(&Lb, &c);
    for (int i = nb; i < nb + nt; ++i) perm.push_back(i);
    cholmod_sparse cs = view(lower);
    cholmod_factor* L = cholmod_analyze_p(&cs, perm.data(), nullptr, 0, &c);  // one analysis for all
    cholmod_dense* B = cholmod_allocate_dense(nb + nt, 1, nb + nt, CHOLMOD_REAL, &c);
    const Eigen::VectorXd r = Eigen::VectorXd::Random(nb + nt);
    std::copy(r.data(), r.data() + nb + nt, static_cast<double*>(B->x));
    // (median of 3 factorizations, then a solve with the last) for: OpenBLAS on 1 and
    // on 2 threads, groove's tiles (TiledBlas) on 1 and on 2 OpenMP threads
    auto measure = [&](int blas_threads, int omp_threads, bool tiled, Eigen::VectorXd& x) {
      setThreads(blas_threads);
      omp_set_num_threads(omp_threads);
      std::vector<double> runs;
      for (int rep = 0; rep < 3; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
        std::optional<detail::TiledBlas> scope;
        if (tiled) scope.emplace();
        cholmod_factorize(&cs, L, &c);
        runs.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      std::sort(runs.begin(), runs.end());
      cholmod_dense* X = cholmod_solve(CHOLMOD_A, L, B, &c);
      x = Eigen::Map<Eigen::VectorXd>(static_cast<double*>(X->x), nb + nt);
      cholmod_free_dense(&X, &c);
      return runs[1];
    };
    Eigen::VectorXd x[4];
    const double sec[4] = {measure(1, 1, false, x[0]), measure(2, 1, false, x[1]), measure(1, 1, true, x[2]),
                           measure(1, 2, true, x[3])};
    cholmod_free_dense(&B, &c);
    cholmod_free_factor(&L, &c);
    cholmod_finish(&c);
    setThreads(1);
    auto diff = [&](int a, int b) { return (x[a] - x[b]).lpNorm<Eigen::Infinity>() / x[a].lpNorm<Eigen::Infinity>(); };
    std::printf("%5d %7d %5d | %9.2f %9.2f %7.2f %s (%.1e) | %9.2f %9.2f %7.2f %s, %.1e from OpenBLAS\n", div, nb + nt,
                nt, sec[0], sec[1], sec[0] / sec[1], diff(0, 1) == 0 ? "same" : "DIFFERENT", diff(0, 1), sec[2],
                sec[3], sec[0] / sec[3], diff(2, 3) == 0 ? "same" : "DIFFERENT", diff(0, 2));
  }
}
