#pragma once
// GmshSession: scoped, serialised use of gmsh. gmsh keeps global state and is not
// thread-safe, so every gmsh call in groove runs while one of these is alive: it takes
// a process-wide lock, initialises gmsh quietly (no config files, no terminal output
// unless verbose) and finalises it on exit, also when an exception unwinds.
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
};

}  // namespace groove::detail
