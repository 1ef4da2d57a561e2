#pragma once
// --threads: the thread budget of a command that runs the FEM.
#include <CLI/CLI.hpp>

namespace groove::app {

/// --threads N on a command that runs the FEM: the threads all its runs use together
/// (default: OMP_NUM_THREADS or the cores). main() reads it before the OpenMP runtime
/// starts (so that OMP_THREAD_LIMIT caps every team at it); the command sets it too.
/// It is not an input of the runs: their results do not depend on it.
void addThreadsOption(CLI::App& cmd, int& threads);
/// Sets the OpenMP thread count to the --threads value (0: leaves it).
void applyThreads(int threads);
/// The thread count as `--threads` in argv gives it (0: not given or not a count).
int threadsFromArgs(int argc, char** argv);

}  // namespace groove::app
