#pragma once
// TiledBlas (private to solver/src): while a TiledBlas lives on a thread, the dense
// kernels that CHOLMOD's supernodal factorization calls on that thread (dgemm, dsyrk,
// dtrsm, dpotrf; this file's definitions take the BLAS's place) are cut into tiles
// fixed by the operands' sizes, never by the thread count, and the tiles run on the
// caller's OpenMP threads, each through the single-threaded BLAS. So a factorization
// is the same bits on any thread count, and its dense part, which CHOLMOD runs on one
// thread, uses every thread the run has. Everywhere else the calls go straight to
// the BLAS.
namespace groove::detail {

class TiledBlas {
 public:
  TiledBlas();
  ~TiledBlas();
  TiledBlas(const TiledBlas&) = delete;
  TiledBlas& operator=(const TiledBlas&) = delete;
  /// Whether calls on this thread are tiled now.
  static bool on();
  /// Kernel calls tiled since the process started (on any thread): whether the
  /// definitions here do take the BLAS's place.
  static long tiledCalls();
};

}  // namespace groove::detail
