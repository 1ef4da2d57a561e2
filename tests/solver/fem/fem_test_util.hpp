#pragma once
// Shared helpers of the FEM-layer tests: fields on a mesh as dofvals.
#include <Eigen/Core>

#include "groove/geometry/mesh.hpp"

namespace groove::testing {

/// u(x) = A x + b at every node.
inline Eigen::VectorXd affineField(const Mesh& mesh, const Eigen::Matrix3d& A, const Eigen::Vector3d& b) {
  Eigen::VectorXd u(3 * mesh.numNodes());
  for (int n = 0; n < mesh.numNodes(); ++n) u.segment<3>(3 * n) = A * mesh.nodes.row(n).transpose() + b;
  return u;
}

/// The 6 rigid-body motions (3 translations, 3 infinitesimal rotations about the origin).
inline Eigen::MatrixXd rigidModes(const Mesh& mesh) {
  Eigen::MatrixXd R(3 * mesh.numNodes(), 6);
  for (int k = 0; k < 3; ++k) R.col(k) = affineField(mesh, Eigen::Matrix3d::Zero(), Eigen::Vector3d::Unit(k));
  for (int k = 0; k < 3; ++k) {
    Eigen::Matrix3d W = Eigen::Matrix3d::Zero();  // W x = e_k x x
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    W(i, j) = -1.0;
    W(j, i) = 1.0;
    R.col(3 + k) = affineField(mesh, W, Eigen::Vector3d::Zero());
  }
  return R;
}

}  // namespace groove::testing
