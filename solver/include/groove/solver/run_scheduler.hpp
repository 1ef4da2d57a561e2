#pragma once
// RunScheduler: independent runs side by side within a thread budget. A single
// run on a mesh of a few thousand nodes does not get faster on a second core (its
// kernels are 0.1-1 ms and each waits for the last), but independent runs do: the
// two meshes of an error estimate, the cases of a sweep, the designs of a round of
// the design loop. The scheduler runs up to `jobs` tasks at once, each on
// budget / jobs OpenMP threads, so that runs x threads per run <= budget.
//
// The jobs are the threads of one OpenMP team, and every parallel region of a
// task is nested in it: with one thread per task those regions run on the
// task's thread alone (CHOLMOD's supernodal factorization asks for 4 threads
// whatever OMP_NUM_THREADS says), and with several the process-wide
// OMP_THREAD_LIMIT (which `groove` sets to its budget) bounds the whole team.
// A run's digits do not depend on its thread count, so they do not depend on
// the scheduling either.
#include <functional>

namespace groove {

class RunScheduler {
 public:
  /// budget: the threads to use in all (0: the caller's OpenMP thread count).
  explicit RunScheduler(int budget = 0);
  int budget() const { return budget_; }
  /// The jobs run(n, ..., jobs) would use: jobs (0: one per thread of the budget),
  /// at most n and at most the budget.
  int jobsFor(int n, int jobs = 0) const;

  /// Calls task(i) for i = 0 .. n-1, at most `jobs` at once (0: as many as the
  /// budget allows, one thread each), in order of i as threads become free. Each
  /// task runs on budget / jobs OpenMP threads. Returns when all have returned;
  /// the exception of the lowest i that threw is then rethrown.
  void run(int n, const std::function<void(int)>& task, int jobs = 0) const;

 private:
  int budget_;
};

}  // namespace groove
