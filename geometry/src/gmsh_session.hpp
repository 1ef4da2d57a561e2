#pragma once
// GmshSession: scoped, serialised use of gmsh. gmsh keeps global state and is not
// thread-safe, so every gmsh call in groove runs while one of these is alive: it takes
// a process-wide lock, initialises gmsh quietly (no config files, no terminal output
// unless verbose) and finalises it on exit, also when an exception unwinds. gmsh sets
// the OpenMP thread count to its own option (1) when it starts and when it meshes;
// the caller's count is put back on exit (before, every solver loop after a mesh
// ran on one thread whatever OMP_NUM_THREADS said).
#include <mutex>

namespace groove::detail {

class GmshSession {
 public:
  explicit GmshSession(bool verbose = false);
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

 private:
  std::unique_lock<std::mutex> lock_;
  int threads_;  // the caller's OpenMP thread count
};

}  // namespace groove::detail
