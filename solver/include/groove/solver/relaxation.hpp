#pragma once
// Relaxation: the static equilibrium of the block under P_ext, computed directly
// (DESIGN.md section 3), with the plate in place (u_y = 0 on it), unilateral
// contact and Coulomb friction at mu_S on the contact face:
//   K u = f_p + f_sub,   f_sub,z >= 0 (closed, u_z = 0) or u_z > 0 (open),
//   |f_sub,t| <= mu_S f_sub,z, with f_sub,t = -mu_S f_sub,z u_t/|u_t| where a node slips.
// Held fully stuck, the block edges would need tangential tractions near 0.9 p,
// above mu_S p; here they slip a little, so the push starts from a state the
// friction law can hold. Solved by the augmented Lagrangian (Uzawa) iteration
// on the tangential contact forces lambda: tangential springs k_t tie the
// contact nodes to the substrate, (K + k_t P_t) u = f_p + lambda, then
// lambda <- proj_{|.| <= mu_S f_z}(lambda - k_t u_t); at convergence u_t = 0
// where a node sticks and |lambda| = mu_S f_z against the slip where it slips.
// One sparse LDL^T factorization serves every iteration (plain active-set
// switching between stick and slip cycles on coarse meshes).
//
// Two readings of the paper's "apply P_ext and relax the system to an
// equilibrium" are options. The plate's only condition is du_y/dt = V, so it may
// be brought to the relaxed block instead of holding it (plate Free: its face
// relaxes like any free surface and F_T = 0 at U = 0; the push then moves each
// plate node by U from where it relaxed). And under the paper's regularised law
// (eq. mu_v) a static node carries mu_S f_z v / v_e, so the only state at rest is
// one without interfacial shear (friction None: the limit of a long dynamic
// relaxation; the y translation of a free block is pinned at one plate node,
// which then carries no force).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "groove/solver/block.hpp"

namespace groove {

struct RelaxationResult {
  Eigen::VectorXd u;        ///< displacement dofval
  Eigen::VectorXd f_z;      ///< normal force per contact node (>= 0)
  Eigen::MatrixX2d f_t;     ///< tangential substrate force per contact node
  std::vector<ContactState> state;  ///< per contact node
  int iterations = 0, factorizations = 0;
  int slipping = 0, open = 0;
  int unsettled = 0;        ///< nodes still flipping when the active-set loop gave up (0: settled)
  double plate_force = 0;   ///< F_T at U = 0 (whole block)
  /// The start's acceleration for the implicit integrator; empty: 0, as at this
  /// equilibrium. A start off equilibrium (a load applied to a block at rest) gives
  /// its own, M^-1 of the force, so that TR-BDF2 starts consistent and keeps order 2.
  Eigen::VectorXd a;
};

/// The plate during the relaxation: in place (u_y = 0) or brought to the relaxed block.
enum class RelaxedPlate { Held, Free };
/// The friction that holds the relaxed contact face: Coulomb at the law's static
/// limit, or none (the shear-free state of the regularised law at rest).
enum class RelaxedFriction { Static, None };

struct RelaxationOptions {
  RelaxedPlate plate = RelaxedPlate::Held;
  RelaxedFriction friction = RelaxedFriction::Static;
  int max_iterations = 5000;
  double tol = 1e-10;  ///< converged when the stick displacement and the force change,
                       ///< relative to the largest normal force, fall below tol
  double penalty = 1;  ///< k_t relative to the mean stiffness diagonal at the contact dofs
};

/// Throws std::runtime_error when the active set does not settle.
RelaxationResult relax(const BlockModel& block, const RelaxationOptions& opt = {});

}  // namespace groove
