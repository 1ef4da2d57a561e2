#pragma once
// The implicit integrator's cached factorization for one step size (private to
// solver/src: implicit_factor.cpp makes and caches them, implicit_integrator.cpp
// steps with them, implicit_state.cpp saves and restores which ones exist).
#include <Eigen/Dense>
#include <chrono>
#include <string>
#include <vector>

#include "groove/solver/implicit_integrator.hpp"
#include "groove/solver/schur_factor.hpp"
#include "dense_lapack.hpp"

namespace groove {

namespace detail {
inline double now() {  // wall seconds, for the integrator's time statistics
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace detail

struct ImplicitIntegrator::Factor {
  fem::SparseMatrix A;        // M + d C + d^2 K
  detail::SchurFactor schur;  // over [bulk, face], the face last
  // For one set of open contact nodes (rebuilt from the Schur complement when the
  // set changes; the factorization does not depend on it):
  std::string open_key;
  Eigen::MatrixXd S;    // Schur complement on the face unknowns x (tangential; open z)
  Eigen::MatrixXd Gz;   // per contact node: d f_z = Gz x - g_z (zero rows for open nodes)
  std::vector<int> gz_row;  // per unknown: its node's row of Gz (-1 for the z of an open node)
  detail::DenseLU lu;   // of S - d J at the last Newton iterate
  bool lu_valid = false;
  long used = 0;
};

}  // namespace groove
