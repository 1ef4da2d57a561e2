#pragma once
// KelvinVoigt: the bulk of the block as a discrete operator on dofvals (fem/assembly.hpp).
// Owns the mesh's element geometry and the material, hands out the constant matrices
// K, C, M for the implicit integrator, and evaluates f_int(u, v) = K u + C v matrix-free
// for the explicit reference integrator, which needs it every step.
//
// The matrix-free evaluation runs in two parallel passes without atomics or colouring:
// (1) per element, the stress times volume V (2 mu eps + lambda tr eps I + eta1 epsdot +
// eta2 tr epsdot I), six numbers; (2) per node, f_n = sum over incident (e, a) of
// V sigma_e g_a. Each node is written by one thread, in a fixed order, so the result is
// bitwise the same for any thread count.
#include <Eigen/Core>
#include <vector>

#include "groove/core/physics.hpp"
#include "groove/geometry/mesh.hpp"
#include "groove/solver/fem/assembly.hpp"

namespace groove::fem {

class KelvinVoigt {
 public:
  /// Validates the material (ParameterError) and the mesh (std::invalid_argument for a
  /// degenerate tet), and precomputes gradients, volumes and incidences.
  KelvinVoigt(const Mesh& mesh, const Material& material);

  int numNodes() const { return geometry_.numNodes(); }
  int numDofs() const { return geometry_.numDofs(); }
  int numElements() const { return geometry_.numElements(); }
  const Material& material() const { return material_; }
  const Tet4Mesh& geometry() const { return geometry_; }

  SparseMatrix stiffness() const;   ///< K, from sigma_E
  SparseMatrix viscosity() const;   ///< C, from sigma_V
  Eigen::VectorXd lumpedMass() const;  ///< diagonal of the lumped M (rho V_e / 4 per node)

  /// f = K u + C v, matrix-free; u, v, f are dofvals (f is resized).
  void internalForce(const Eigen::VectorXd& u, const Eigen::VectorXd& v, Eigen::VectorXd& f) const;
  /// Same, returning a new dofval.
  Eigen::VectorXd InternalForce(const Eigen::VectorXd& u, const Eigen::VectorXd& v) const;

  /// Elastic energy u^T K u / 2 and viscous dissipation rate v^T C v, element by element
  /// (for energy-balance logs).
  double elasticEnergy(const Eigen::VectorXd& u) const;
  double dissipationRate(const Eigen::VectorXd& v) const;

 private:
  double quadratic(const Eigen::VectorXd& u, const Isotropic& law) const;

  Material material_;
  Tet4Mesh geometry_;
  mutable std::vector<double> stress_;  // pass-1 scratch: 6 per element (V sigma, Voigt order)
};

}  // namespace groove::fem
