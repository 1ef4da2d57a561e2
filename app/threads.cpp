#include "threads.hpp"

#include <omp.h>

#include <string>

namespace groove::app {

void addThreadsOption(CLI::App& cmd, int& threads) {
  cmd.add_option("--threads", threads,
                 "threads for the FEM runs in all (default: OMP_NUM_THREADS or every core); independent "
                 "runs go side by side, one thread each, and give the same digits on any count")
      ->check(CLI::Range(1, 4096));
}

void applyThreads(int threads) {
  if (threads > 0) omp_set_num_threads(threads);
}

int threadsFromArgs(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    std::string v;
    if (a == "--threads" && i + 1 < argc) v = argv[i + 1];
    else if (a.rfind("--threads=", 0) == 0) v = a.substr(10);
    else continue;
    if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos || v.size() > 4) return 0;
    return std::stoi(v);
  }
  return 0;
}

}  // namespace groove::app
