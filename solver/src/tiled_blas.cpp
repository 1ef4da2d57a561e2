#include "tiled_blas.hpp"

#include <dlfcn.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "dense_lapack.hpp"

namespace groove::detail {
namespace {

// Tiles of 256 x 256 keep OpenBLAS's kernels at full speed; calls under about two
// such tiles' work go through whole (a factor's small supernodes make most calls).
constexpr int kTile = 256;
constexpr double kTiledFlops = 2.0 * 2.0 * kTile * kTile * kTile;

thread_local int tiling = 0;
std::atomic<long> tiled_calls{0};

// Without the Fortran string lengths: C callers such as CHOLMOD do not pass them, so a
// definition that declared them would own (and, calling on, write) stack slots of
// its caller's frame. The BLAS does not read them for one-letter options.
using Gemm = void (*)(const char*, const char*, const int*, const int*, const int*, const double*,
                      const double*, const int*, const double*, const int*, const double*, double*,
                      const int*);
using Syrk = void (*)(const char*, const char*, const int*, const int*, const double*, const double*,
                      const int*, const double*, double*, const int*);
using Trsm = void (*)(const char*, const char*, const char*, const char*, const int*, const int*,
                      const double*, const double*, const int*, double*, const int*);
using Potrf = void (*)(const char*, const int*, double*, const int*, int*);

// The BLAS's own definitions, the next after these in the link order.
template <class F>
F next(const char* name) {
  void* f = dlsym(RTLD_NEXT, name);
  if (!f) {
    std::fprintf(stderr, "groove: no BLAS definition of %s after its own\n", name);
    std::abort();
  }
  return reinterpret_cast<F>(f);
}
Gemm gemm() {
  static const Gemm f = next<Gemm>("dgemm_");
  return f;
}
Syrk syrk() {
  static const Syrk f = next<Syrk>("dsyrk_");
  return f;
}
Trsm trsm() {
  static const Trsm f = next<Trsm>("dtrsm_");
  return f;
}
Potrf potrf() {
  static const Potrf f = next<Potrf>("dpotrf_");
  return f;
}

bool transposed(const char* t) { return *t == 'T' || *t == 't' || *t == 'C' || *t == 'c'; }
bool is(const char* c, char x) { return *c == x || *c == x + ('a' - 'A'); }
int tiles(int n) { return (n + kTile - 1) / kTile; }
int extent(int n, int i) { return std::min(kTile, n - i * kTile); }

// Runs task(0 .. count-1) on the caller's threads in the caller's floating-point mode;
// every task writes its own tile, so the result does not depend on who runs which.
template <class Task>
void forTiles(int count, const Task& task) {
  ++tiled_calls;
  const unsigned csr = callerMode();
#pragma omp parallel for schedule(dynamic, 1) if (count > 1)
  for (int t = 0; t < count; ++t) {
    const CallerMode mode(csr);
    task(t);
  }
}

// C (m x n) = alpha op(A) op(B) + beta C in tiles of C, each over the whole inner
// dimension (so each entry sums in the order the BLAS gives a tile).
void tiledGemm(const char* ta, const char* tb, int m, int n, int k, const double* alpha, const double* A,
               int lda, const double* B, int ldb, const double* beta, double* C, int ldc) {
  const int mt = tiles(m);
  forTiles(mt * tiles(n), [&](int t) {
    const int i = t % mt, j = t / mt, mb = extent(m, i), nb = extent(n, j);
    const std::size_t i0 = std::size_t(i) * kTile, j0 = std::size_t(j) * kTile;
    const double* Ai = transposed(ta) ? A + i0 * lda : A + i0;
    const double* Bj = transposed(tb) ? B + j0 : B + j0 * ldb;
    gemm()(ta, tb, &mb, &nb, &k, alpha, Ai, &lda, Bj, &ldb, beta, C + i0 + j0 * ldc, &ldc);
  });
}

// The lower triangle of C (n x n) = alpha op(A) op(A)^T + beta C in tiles of C.
void tiledSyrkLower(const char* trans, int n, int k, const double* alpha, const double* A, int lda,
                    const double* beta, double* C, int ldc) {
  const int nt = tiles(n);
  std::vector<std::pair<int, int>> ij;  // the lower triangle's tiles
  for (int j = 0; j < nt; ++j)
    for (int i = j; i < nt; ++i) ij.emplace_back(i, j);
  const bool tr = transposed(trans);
  const char* ta = tr ? "T" : "N";
  const char* tb = tr ? "N" : "T";
  forTiles(int(ij.size()), [&](int t) {
    const auto [i, j] = ij[t];
    const int mb = extent(n, i), nb = extent(n, j);
    const std::size_t i0 = std::size_t(i) * kTile, j0 = std::size_t(j) * kTile;
    const double* Ai = tr ? A + i0 * lda : A + i0;
    const double* Aj = tr ? A + j0 * lda : A + j0;
    double* Cij = C + i0 + j0 * ldc;
    if (i == j)
      syrk()("L", trans, &nb, &k, alpha, Aj, &lda, beta, Cij, &ldc);
    else
      gemm()(ta, tb, &mb, &nb, &k, alpha, Ai, &lda, Aj, &lda, beta, Cij, &ldc);
  });
}

// op(A) X = alpha B or X op(A) = alpha B (A triangular, m x m or n x n): the columns
// (left) or rows (right) of B are independent, so tiles of them.
void tiledTrsm(const char* side, const char* uplo, const char* ta, const char* diag, int m, int n,
               const double* alpha, const double* A, int lda, double* B, int ldb) {
  const bool left = is(side, 'L');
  forTiles(tiles(left ? n : m), [&](int t) {
    const std::size_t o = std::size_t(t) * kTile;
    const int mb = left ? m : extent(m, t), nb = left ? extent(n, t) : n;
    double* Bt = left ? B + o * ldb : B + o;
    trsm()(side, uplo, ta, diag, &mb, &nb, alpha, A, &lda, Bt, &ldb);
  });
}

// A = L L^T, the lower triangle (n x n), by tile columns: the diagonal tile by the
// BLAS, the panel below it and then the trailing lower triangle in tiles.
void tiledPotrfLower(int n, double* A, int lda, int* info) {
  const double one = 1.0, minus = -1.0;
  *info = 0;
  for (int k0 = 0; k0 < n; k0 += kTile) {
    const int kb = std::min(kTile, n - k0), r0 = k0 + kb, rest = n - r0;
    double* Akk = A + k0 + std::size_t(k0) * lda;
    int local = 0;
    potrf()("L", &kb, Akk, &lda, &local);
    if (local != 0) {
      *info = local > 0 ? k0 + local : local;
      return;
    }
    if (rest == 0) break;
    double* Ark = A + r0 + std::size_t(k0) * lda;
    tiledTrsm("R", "L", "T", "N", rest, kb, &one, Akk, lda, Ark, lda);
    tiledSyrkLower("N", rest, kb, &minus, Ark, lda, &one, A + r0 + std::size_t(r0) * lda, lda);
  }
}

double flops(double m, double n, double k) { return 2.0 * m * n * k; }

}  // namespace

TiledBlas::TiledBlas() {
  singleThreadedBlas();  // (each tile on one thread: the OpenMP loop shares them)
  ++tiling;
}
TiledBlas::~TiledBlas() { --tiling; }
bool TiledBlas::on() { return tiling > 0; }
long TiledBlas::tiledCalls() { return tiled_calls.load(); }

}  // namespace groove::detail

// The BLAS's names: tiled on a thread with a live TiledBlas (and when worth it), else
// the BLAS's own. No Fortran string lengths (see Gemm above).
using groove::detail::TiledBlas;
extern "C" {

void dgemm_(const char* ta, const char* tb, const int* m, const int* n, const int* k, const double* alpha,
            const double* A, const int* lda, const double* B, const int* ldb, const double* beta, double* C,
            const int* ldc) {
  using namespace groove::detail;
  if (TiledBlas::on() && (*m > kTile || *n > kTile) && flops(*m, *n, *k) >= kTiledFlops)
    tiledGemm(ta, tb, *m, *n, *k, alpha, A, *lda, B, *ldb, beta, C, *ldc);
  else
    gemm()(ta, tb, m, n, k, alpha, A, lda, B, ldb, beta, C, ldc);
}

void dsyrk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha,
            const double* A, const int* lda, const double* beta, double* C, const int* ldc) {
  using namespace groove::detail;
  if (TiledBlas::on() && is(uplo, 'L') && *n > kTile && flops(*n, *n, *k) / 2 >= kTiledFlops)
    tiledSyrkLower(trans, *n, *k, alpha, A, *lda, beta, C, *ldc);
  else
    syrk()(uplo, trans, n, k, alpha, A, lda, beta, C, ldc);
}

void dtrsm_(const char* side, const char* uplo, const char* ta, const char* diag, const int* m, const int* n,
            const double* alpha, const double* A, const int* lda, double* B, const int* ldb) {
  using namespace groove::detail;
  const bool left = is(side, 'L');
  const int tri = left ? *m : *n, other = left ? *n : *m;
  if (TiledBlas::on() && other > kTile && flops(tri, tri, other) / 2 >= kTiledFlops)
    tiledTrsm(side, uplo, ta, diag, *m, *n, alpha, A, *lda, B, *ldb);
  else
    trsm()(side, uplo, ta, diag, m, n, alpha, A, lda, B, ldb);
}

void dpotrf_(const char* uplo, const int* n, double* A, const int* lda, int* info) {
  using namespace groove::detail;
  if (TiledBlas::on() && is(uplo, 'L') && *n > kTile && flops(*n, *n, *n) / 6 >= kTiledFlops)
    tiledPotrfLower(*n, A, *lda, info);
  else
    potrf()(uplo, n, A, lda, info);
}

}  // extern "C"
