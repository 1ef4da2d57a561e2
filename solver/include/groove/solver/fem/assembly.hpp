#pragma once
// Global assembly on a linear-tet Mesh: the constant bulk matrices K, C, the lumped
// mass M and consistent pressure loads (DESIGN.md sections 1 and 3).
//
// Vocabulary: a `dofval` is an Eigen::VectorXd of size 3 N (N = mesh.numNodes()),
// dof = 3 node + component (x, y, z). Matrices are Eigen::SparseMatrix<double>
// (column-major) on the same dofs. Element matrices come from fem/tet4.hpp.
//
// Assembly runs under OpenMP without atomics and without triplet lists (which would cost
// 144 triplets, 2.3 kB, per tet): the sparsity pattern comes from the node graph, and
// each node's columns are summed over its incident elements by one thread, in element
// order, so the result is bitwise the same for any thread count.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>
#include <vector>

#include "groove/core/physics.hpp"
#include "groove/geometry/mesh.hpp"
#include "groove/solver/fem/tet4.hpp"

namespace groove::fem {

using SparseMatrix = Eigen::SparseMatrix<double>;

/// Element coordinates of tet e.
Tet4Coords elementCoords(const Mesh& mesh, int e);

/// What every bulk operator needs from a mesh, computed once: shape-function gradients
/// and volumes per tet, and the node -> (element, local node) incidence in element order.
class Tet4Mesh {
 public:
  /// Throws std::invalid_argument if a tet is degenerate or inverted.
  explicit Tet4Mesh(const Mesh& mesh);

  int numNodes() const { return num_nodes_; }
  int numElements() const { return static_cast<int>(volume_.size()); }
  int numDofs() const { return 3 * num_nodes_; }
  const TetArray& tets() const { return tets_; }
  const Tet4Grad& grad(int e) const { return grad_[e]; }
  double volume(int e) const { return volume_[e]; }
  /// Incidences of node n are entries [incidenceBegin(n), incidenceBegin(n + 1)).
  int incidenceBegin(int n) const { return inc_offset_[n]; }
  int incidenceElement(int k) const { return inc_elem_[k]; }
  int incidenceLocal(int k) const { return inc_local_[k]; }

  /// Global matrix of the isotropic law `law` (fem/tet4.hpp).
  SparseMatrix assemble(const Isotropic& law) const;

 private:
  int num_nodes_ = 0;
  TetArray tets_;
  std::vector<Tet4Grad, Eigen::aligned_allocator<Tet4Grad>> grad_;
  std::vector<double> volume_;
  std::vector<int> inc_offset_, inc_elem_, inc_local_;
};

/// Global matrix of the isotropic law `law` (fem/tet4.hpp) on every tet of the mesh.
SparseMatrix assembleIsotropic(const Mesh& mesh, const Isotropic& law);

/// Stiffness K (sigma_E) and viscosity matrix C (sigma_V) of a Kelvin-Voigt material.
/// Both are symmetric positive semidefinite, with the 6 rigid-body modes as null space.
SparseMatrix assembleStiffness(const Mesh& mesh, const Material& m);
SparseMatrix assembleViscosity(const Mesh& mesh, const Material& m);

/// Row-sum lumped mass: rho V_e / 4 on every dof of each of the element's nodes
/// (the diagonal of M, a dofval). Exact for the total mass and the momentum.
Eigen::VectorXd lumpedMass(const Mesh& mesh, double rho);

/// Total volume of the tets.
double meshVolume(const Mesh& mesh);

/// Total area of the triangles of face group `group`. Throws std::out_of_range if the
/// mesh has no such group.
double faceArea(const Mesh& mesh, const std::string& group);

/// Consistent nodal forces (a dofval) of a uniform pressure p on face group `group`:
/// each triangle gives -p A n / 3 to each vertex (n its outward normal), so p > 0
/// pushes into the body; the total is -p sum(A n) exactly (-p A e_z on "top").
Eigen::VectorXd pressureLoad(const Mesh& mesh, const std::string& group, double p);

}  // namespace groove::fem
