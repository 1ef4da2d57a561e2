// groove: design grooves on a friction surface for a target static friction.
//
//   groove theory --pext 0.003 --phi 0.5 --depth 0.5          reduced model, closed form
//   groove theory --simulate --out reduced.h5 --json          1D reduced dynamics
//   groove mesh --nx 3 --phi 0.5 --depth 0.5 --dx 0.0625 --out block.msh
//
// Every subcommand takes --config FILE.toml (flags override it) and --json.
#include <omp.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "command.hpp"
#include "common.hpp"
#include "huge_pages.hpp"
#include "threads.hpp"

namespace {
// The process starts itself again, once, with two settings that can only be given
// before it starts:
// * OMP_THREAD_LIMIT at its thread count. CHOLMOD's supernodal factorization asks
//   OpenMP for 4 threads in its assembly loops whatever OMP_NUM_THREADS says, and only
//   the limit, read once when the OpenMP runtime starts, caps such a request. Workers
//   beyond the cores spin for them and slow every thread (measured, H/8 run on one
//   thread of a 2-core machine: 14.7 s, 13.3 s with the limit; the same digits).
//   --threads N stands for OMP_NUM_THREADS = N (and so for the limit).
// * glibc's malloc asking for transparent huge pages (huge_pages.hpp).
void startAgainWithLimits(int argc, char** argv) {
  const int given = groove::app::threadsFromArgs(argc, argv);
  if (given > 0) setenv("OMP_NUM_THREADS", std::to_string(given).c_str(), 1);
  bool again = groove::app::askForHugePages();
  if (!std::getenv("OMP_THREAD_LIMIT")) {
    const std::string n = std::to_string(given > 0 ? given : omp_get_max_threads());
    setenv("OMP_THREAD_LIMIT", n.c_str(), 1);
    again = true;
  }
  if (again) execv("/proc/self/exe", argv);  // where that fails, run without them
}
}  // namespace

int main(int argc, char** argv) {
  startAgainWithLimits(argc, argv);
  return groove::app::runGroove(argc, argv);
}
