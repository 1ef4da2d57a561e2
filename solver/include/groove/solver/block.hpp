#pragma once
// BlockModel: the paper's set-up wired together (the System of FrictionQPotFEM):
// the meshed block, its Kelvin-Voigt bulk, the top pressure, the rigid plate on
// y = 0, H/2 <= z <= H (prescribed u_y, free x and z), the symmetry face of the
// half model (u_x = 0) and the contact face (pillar bottoms, unilateral contact
// and friction). Integrators and the relaxation work on it; nothing here
// depends on time stepping.
//
// Every reported quantity is for the whole block: forces, energies and areas of
// a half model are doubled (`report_factor`); S~ is a ratio and needs nothing.
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "groove/core/design.hpp"
#include "groove/core/friction_law.hpp"
#include "groove/core/physics.hpp"
#include "groove/core/stick_slip.hpp"
#include "groove/core/velocity_weakening_law.hpp"
#include "groove/geometry/mesh.hpp"
#include "groove/solver/fem/kelvin_voigt.hpp"

namespace groove {

/// What holds a dof: nothing, the plate (u_y = U), or the symmetry face of the half
/// model (u_x = 0).
enum class DofConstraint : char { Free = 0, Plate = 1, Symmetry = 2 };

/// A contact node's unilateral contact: on the substrate (u_z = 0, carrying a
/// normal force and friction) or off it.
enum class Gap : char { Closed = 0, Open = 1 };

/// The contact's normal condition: unilateral (u_z >= 0: a node pulled off the
/// substrate opens, as the paper writes) or bilateral (u_z = 0 always: a node in
/// tension stays down and carries no friction; the variant without opening).
enum class NormalContactKind : char { Unilateral = 0, Bilateral = 1 };

/// A contact node's state in the relaxation: closed and stuck, closed and
/// slipping at mu_S, or open (off the substrate).
enum class ContactState : char { Stuck = 'c', Slipping = 's', Open = 'o' };

/// Contact nodes with their tributary areas (a third of each contact triangle).
struct ContactFace {
  std::vector<int> nodes;
  Eigen::VectorXd area;
  double total_area = 0;
};

class BlockModel {
 public:
  /// The friction law is the paper's (VelocityWeakeningLaw of `friction`) unless
  /// `law` is given.
  BlockModel(Mesh mesh, const GrooveDesign& design, const Material& material,
             const Friction& friction, const Loading& loading,
             std::shared_ptr<const FrictionLaw> law = nullptr);

  const Mesh& mesh() const { return mesh_; }
  const GrooveDesign& design() const { return design_; }
  const Loading& loading() const { return loading_; }
  const FrictionLaw& law() const { return *law_; }
  const fem::KelvinVoigt& bulk() const { return bulk_; }
  const Eigen::VectorXd& mass() const { return mass_; }          ///< lumped, per dof
  const Eigen::VectorXd& pressureForce() const { return f_p_; }  ///< top pressure loads
  const ContactFace& contact() const { return contact_; }
  const std::vector<int>& plateNodes() const { return plate_; }
  const std::vector<int>& symmetryNodes() const { return symmetry_; }
  int numDofs() const { return bulk_.numDofs(); }
  double reportFactor() const { return mesh_.half ? 2.0 : 1.0; }
  /// F_N = P_ext L W of the whole block.
  double normalForce() const { return loading_.pext * design_.L * design_.W; }
  /// Prescribed dofs that never move: u_y of the plate (offset by U), u_x of symmetry.
  const std::vector<DofConstraint>& constraintMask() const { return mask_; }

  /// The observables of a state: F_T/F_N from the model's plate force, and S~ and
  /// v_max from the tangential velocities of the contact nodes. Shared by every
  /// integrator so that they measure the same thing.
  Sample observe(double t, double U, double plate_force, const Eigen::VectorXd& v) const;
  /// The speed above which a contact node counts as slipping in S~ (0, the default:
  /// the law's slipSpeed(), v_e for the paper's law, as the paper counts the slip region).
  void setSlipThreshold(double v) { slip_threshold_ = v; }
  double slipThreshold() const { return slip_threshold_ > 0 ? slip_threshold_ : law_->slipSpeed(); }
  void setNormalContact(NormalContactKind k) { normal_contact_ = k; }
  NormalContactKind normalContact() const { return normal_contact_; }
  bool contactOpens() const { return normal_contact_ == NormalContactKind::Unilateral; }
  /// Kinetic and elastic energy of a state, whole block.
  double kineticEnergy(const Eigen::VectorXd& v) const;
  double elasticEnergy(const Eigen::VectorXd& u) const;

 private:
  Mesh mesh_;
  GrooveDesign design_;
  Loading loading_;
  std::shared_ptr<const FrictionLaw> law_;
  fem::KelvinVoigt bulk_;
  Eigen::VectorXd mass_, f_p_;
  ContactFace contact_;
  std::vector<int> plate_, symmetry_;
  std::vector<DofConstraint> mask_;
  double slip_threshold_ = 0;
  NormalContactKind normal_contact_ = NormalContactKind::Unilateral;
};

}  // namespace groove
