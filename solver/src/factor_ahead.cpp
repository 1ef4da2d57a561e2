#include "factor_ahead.hpp"

#include <omp.h>

#include <chrono>

#include "factor_cache.hpp"
#include "wall_clock.hpp"

namespace groove::detail {

FactorAhead::~FactorAhead() { discard(); }

void FactorAhead::start(int rung, Make make) {
  const int threads = omp_get_max_threads();
  if (threads < 2) {
    make_ = std::move(make);
    rung_ = rung;
    return;
  }
  // Its own loops on one thread (they give the same digits on any count), the
  // caller's on the rest, so that the two never ask for more cores than the run has.
  job_ = std::async(std::launch::async, [make = std::move(make)] {
    omp_set_num_threads(1);
    const double t0 = now();
    Made m;
    m.factor = make();
    m.seconds = now() - t0;
    return m;
  });
  rung_ = rung;  // (once its thread runs)
  caller_threads_ = threads;
  omp_set_num_threads(threads - 1);
}

void FactorAhead::restoreThreads() {
  if (caller_threads_ > 0) omp_set_num_threads(caller_threads_);
  caller_threads_ = 0;
}

void FactorAhead::poll() {
  if (caller_threads_ > 0 && job_.valid() && job_.wait_for(std::chrono::seconds(0)) == std::future_status::ready)
    restoreThreads();
}

std::unique_ptr<CachedFactor> FactorAhead::take(double& made_s, double& waited_s) {
  const double t0 = now();
  std::unique_ptr<CachedFactor> f;
  rung_ = kNone;
  if (job_.valid()) {
    restoreThreads();
    Made m = job_.get();  // (rethrows what making it threw)
    f = std::move(m.factor);
    made_s = m.seconds;
  } else {
    const Make make = std::move(make_);
    make_ = nullptr;
    f = make();
    made_s = now() - t0;
  }
  waited_s = now() - t0;
  return f;
}

void FactorAhead::discard() {
  if (job_.valid()) {
    try {
      job_.get();
    } catch (...) {  // (nobody asked for it)
    }
  }
  restoreThreads();
  make_ = nullptr;
  rung_ = kNone;
}

}  // namespace groove::detail
