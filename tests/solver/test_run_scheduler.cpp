// RunScheduler: every task runs once, at most `jobs` at once, each on its share of
// the thread budget (its nested parallel regions included), and a task's exception
// reaches the caller after the others finished.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <tuple>
#include <vector>

#include "groove/solver/run_scheduler.hpp"

using groove::RunScheduler;

namespace {
struct Seen {
  std::mutex m;
  std::vector<int> calls, threads_per_task, team_sizes;
  std::atomic<int> running{0}, most{0};
};

void work(Seen& s, int i) {
  const int now = ++s.running;
  for (int m = s.most; now > m && !s.most.compare_exchange_weak(m, now);) {}
  int team = 0;
#pragma omp parallel
  {
#pragma omp single
    team = omp_get_num_threads();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  {
    std::lock_guard<std::mutex> lock(s.m);
    s.calls.push_back(i);
    s.threads_per_task.push_back(omp_get_max_threads());
    s.team_sizes.push_back(team);
  }
  --s.running;
}
}  // namespace

TEST(RunScheduler, EveryTaskRunsOnceWithinTheJobsAndItsThreadShare) {
  const std::initializer_list<std::tuple<int, int, int>> cases = {{2, 0, 1}, {2, 2, 1}, {1, 0, 1}, {4, 2, 2}, {3, 1, 3}};
  for (const auto& [budget, jobs, per_task] : cases) {
    const RunScheduler scheduler(budget);
    Seen s;
    scheduler.run(7, [&](int i) { work(s, i); }, jobs);
    std::sort(s.calls.begin(), s.calls.end());
    EXPECT_EQ(s.calls, (std::vector<int>{0, 1, 2, 3, 4, 5, 6})) << "budget " << budget << " jobs " << jobs;
    EXPECT_LE(s.most.load(), scheduler.jobsFor(7, jobs));
    EXPECT_EQ(scheduler.jobsFor(7, jobs), jobs == 0 ? budget : jobs);
    for (int t : s.threads_per_task) EXPECT_EQ(t, per_task) << "budget " << budget << " jobs " << jobs;
    // One thread per task: a nested region (CHOLMOD asks for 4) stays on the task's.
    if (per_task == 1) {
      for (int t : s.team_sizes) EXPECT_EQ(t, 1) << "budget " << budget << " jobs " << jobs;
    }
  }
  // Two jobs on a budget of two really overlap.
  const RunScheduler two(2);
  Seen s;
  two.run(4, [&](int i) { work(s, i); });
  EXPECT_EQ(s.most.load(), 2);
}

TEST(RunScheduler, TheCallersThreadCountIsKept) {
  omp_set_num_threads(3);
  RunScheduler(2).run(3, [](int) {});
  EXPECT_EQ(omp_get_max_threads(), 3);
  RunScheduler(1).run(2, [](int) {});
  EXPECT_EQ(omp_get_max_threads(), 3);
}

TEST(RunScheduler, TheLowestFailingTaskIsRethrownAfterAllRan) {
  const RunScheduler scheduler(2);
  std::atomic<int> ran{0};
  try {
    scheduler.run(6, [&](int i) {
      ++ran;
      if (i == 4 || i == 2) throw std::runtime_error("task " + std::to_string(i));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "task 2");
  }
  EXPECT_EQ(ran.load(), 6);
}
