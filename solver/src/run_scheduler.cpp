#include "groove/solver/run_scheduler.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <stdexcept>
#include <vector>

namespace groove {

RunScheduler::RunScheduler(int budget) : budget_(budget > 0 ? budget : omp_get_max_threads()) {}

int RunScheduler::jobsFor(int n, int jobs) const {
  if (jobs <= 0) jobs = budget_;
  return std::max(1, std::min({jobs, n, budget_}));
}

void RunScheduler::run(int n, const std::function<void(int)>& task, int jobs) const {
  if (n <= 0) return;
  jobs = jobsFor(n, jobs);
  const int per_task = std::max(1, budget_ / jobs);
  const int caller_threads = omp_get_max_threads();
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(n));
  auto guarded = [&](int i) {
    try {
      task(i);
    } catch (...) {
      errors[std::size_t(i)] = std::current_exception();
    }
  };
  if (jobs == 1) {
    omp_set_num_threads(per_task);
    for (int i = 0; i < n; ++i) guarded(i);
    omp_set_num_threads(caller_threads);
  } else {
    // Nested regions get threads only where a task has more than one; the level
    // limit is process-wide in libgomp, so only the outermost scheduler sets it.
    const bool outermost = omp_get_level() == 0;
    const int levels = omp_get_max_active_levels();
    if (outermost) omp_set_max_active_levels(per_task > 1 ? 2 : 1);
    std::atomic<int> next{0};
#pragma omp parallel num_threads(jobs)
    {
      omp_set_num_threads(per_task);
      for (int i = next++; i < n; i = next++) guarded(i);
    }
    if (outermost) omp_set_max_active_levels(levels);
  }
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace groove
