#pragma once
// Integrator: what the stick-slip driver needs from a time integrator of the
// block (explicit reference now; the implicit adaptive one plugs in the same way).
#include <Eigen/Core>
#include <string>

#include "groove/core/stick_slip.hpp"

namespace groove {

struct Energies;
class StateArchive;

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual void step() = 0;                 ///< one accepted step
  virtual double t() const = 0;
  virtual long steps() const = 0;
  virtual double lastDt() const = 0;
  virtual Sample observe() const = 0;      ///< observables after the last step
  virtual Energies energies() const = 0;
  virtual std::string diagnose() const = 0;  ///< empty while the state is finite
  virtual bool failed() const { return false; }  ///< cheap: the integrator gave up
  virtual const Eigen::VectorXd& u() const = 0;
  virtual const Eigen::VectorXd& v() const = 0;
  virtual const Eigen::VectorXd& a() const = 0;
  virtual const Eigen::VectorXd& contactNormalForce() const = 0;   ///< per contact node
  virtual const Eigen::MatrixX2d& contactFriction() const = 0;     ///< per contact node

  /// The state between two steps, bit for bit (checkpoints); load() goes into an
  /// integrator built for the same block and options.
  virtual void save(StateArchive& a) const = 0;
  virtual void load(const StateArchive& a) = 0;
  /// Every boundarySteps() steps the driver calls checkpointBoundary(), which drops
  /// the caches a checkpoint does not hold; checkpoints are taken there only, so a
  /// resumed run continues exactly as the run that went on.
  virtual long boundarySteps() const { return 1; }
  virtual void checkpointBoundary() {}
};

}  // namespace groove
