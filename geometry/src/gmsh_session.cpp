#include "gmsh_session.hpp"

#include <gmsh.h>
#include <omp.h>

namespace groove::detail {

namespace {
std::mutex& gmshMutex() {
  static std::mutex m;
  return m;
}
}  // namespace

GmshSession::GmshSession(bool verbose) : lock_(gmshMutex()), threads_(omp_get_max_threads()) {
  gmsh::initialize(0, nullptr, /*readConfigFiles=*/false);
  gmsh::option::setNumber("General.Terminal", verbose ? 1 : 0);
  gmsh::option::setNumber("General.Verbosity", verbose ? 5 : 0);
}

GmshSession::~GmshSession() {
  try {
    gmsh::finalize();
  } catch (...) {
    // A destructor must not throw; gmsh's state is gone either way.
  }
  omp_set_num_threads(threads_);
}

}  // namespace groove::detail
