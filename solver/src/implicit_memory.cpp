// ImplicitIntegrator's memory plan: before the first step, from the symbolic
// analysis (the factor's fill is known before any value is computed), what the
// run will hold with a full factor cache; the cache is cut to what fits, and a run
// that cannot keep two factorizations (with one, a run refactorizes at nearly
// every step; only a cache of one asked for is let be) is refused at once, not
// twenty minutes into its first step.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "face_dofs.hpp"
#include "factor_cache.hpp"
#include "groove/core/parameter.hpp"
#include "groove/solver/implicit_integrator.hpp"
#include "groove/solver/memory.hpp"

namespace groove {

void ImplicitIntegrator::planMemory() {
  constexpr double MB = 1024.0 * 1024.0;
  constexpr int least = 2;
  cache_->analyze(trbdf2::d_over_h * h_ref_);
  MemoryPlan& p = memory_;
  p.base_mb = residentMB();
  p.factor_mb = cache_->entryBytes() / MB;
  p.transient_mb = cache_->transientBytes() / MB;
  p.cache_asked = opt_.cache;
  // By default 85% of what the machine has free: the estimate has been a few
  // percent short (3% at z-graded H/24 with a cut cache), and other processes grow too
  // (a run that took all of it was killed by the kernel beside a test suite).
  const double available = availableMB();
  p.limit_mb = opt_.memory_limit_mb > 0 ? opt_.memory_limit_mb
               : available > 0          ? p.base_mb + 0.85 * available
                                        : INFINITY;
  const double room = p.limit_mb - p.base_mb - p.transient_mb;
  const double fits = room > 0 ? std::floor(room / p.factor_mb) : 0.0;
  p.cache = int(std::min<double>(opt_.cache, fits));
  if (p.cache < std::min(least, opt_.cache)) {  // (a cache of one asked for is allowed)
    char msg[640];
    std::snprintf(msg, sizeof msg,
                  "parameter 'memory-limit': this run needs at least %.0f MB (%.0f MB for the mesh and "
                  "model, %.0f MB for each of at least %d cached factorizations, %.0f MB while one is "
                  "made) and may use %.0f MB; %.0f MB with its cache of %d. Use a coarser mesh "
                  "(--dx, --grading, --dx-max), a machine with more memory, or a larger --memory-limit",
                  p.base_mb + least * p.factor_mb + p.transient_mb, p.base_mb, p.factor_mb, least,
                  p.transient_mb, p.limit_mb, p.base_mb + opt_.cache * p.factor_mb + p.transient_mb,
                  opt_.cache);
    throw ParameterError("memory-limit", msg);
  }
  opt_.cache = p.cache;
}

}  // namespace groove
