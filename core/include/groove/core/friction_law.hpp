#pragma once
// FrictionLaw: the local friction coefficient mu of a contact node, the one home of
// the law for every solver: the explicit and implicit integrators, the relaxation,
// the reduced model and the slip area S~. A law gives mu(v, theta) for a slip speed
// v >= 0 and the node's state theta (none for a law of v alone), and from it the two
// node problems the integrators need (solveNode, traction). A new law implements
// this interface in one file; rate_state_law.hpp is an example.
//
// A law with state: the integrators hold stateSize() numbers per contact node, start
// them with initialState(), keep theta fixed over a time step and advance it with
// evolve() at the accepted step's end speed (first order in the state; accurate where
// a step's slip is small against the law's memory length).
#include <Eigen/Core>
#include <cstddef>
#include <string>

namespace groove {

class FrictionLaw {
 public:
  virtual ~FrictionLaw() = default;
  virtual std::string name() const = 0;

  /// State variables per contact node (0: mu depends on v alone).
  virtual int stateSize() const { return 0; }
  virtual void initialState(double* /*theta*/) const {}
  /// Advances theta over an accepted step of length dt at slip speed v.
  virtual void evolve(double* /*theta*/, double /*v*/, double /*dt*/) const {}
  /// The states of `nodes` nodes at the start, node after node.
  Eigen::VectorXd initialStates(int nodes) const {
    Eigen::VectorXd theta(std::ptrdiff_t(nodes) * stateSize());
    for (int i = 0; i < nodes; ++i) initialState(nodeState(theta, i));
    return theta;
  }
  /// Node i's state in such a vector (nullptr for a law without state).
  const double* nodeState(const Eigen::VectorXd& theta, int i) const {
    return theta.size() > 0 ? theta.data() + std::ptrdiff_t(i) * stateSize() : nullptr;
  }
  double* nodeState(Eigen::VectorXd& theta, int i) const {
    return theta.size() > 0 ? theta.data() + std::ptrdiff_t(i) * stateSize() : nullptr;
  }

  /// mu(v) and d mu / dv (one-sided at a kink: the branch v falls in).
  virtual double mu(double v, const double* theta = nullptr) const = 0;
  virtual double dmu(double v, const double* theta = nullptr) const = 0;
  /// The largest mu a node at rest carries: the relaxation's Coulomb bound.
  virtual double staticLimit(const double* theta = nullptr) const = 0;
  /// The steepest fall of mu with v at fixed state, max(-d mu/dv, 0): the explicit
  /// scheme's node solve is unique for dt f_z / m below 1 / (this slope).
  virtual double weakeningSlope() const = 0;
  /// A node slips (counts towards the slip area S) when v > slipSpeed().
  virtual double slipSpeed() const = 0;
  bool slipping(double v) const { return v > slipSpeed(); }

  /// The explicit scheme's node problem: the slip speed s in [0, s_star] with
  /// s - s_star + k mu(s) = 0, k = dt f_z / m (momentum over one step along the
  /// predicted tangential velocity of speed s_star). The default brackets the root and
  /// refines it by Newton steps kept inside the bracket.
  virtual double solveNode(double s_star, double k, const double* theta = nullptr) const;
  /// The implicit scheme's node friction: the force F(v) = -mu(|v|) f_z v / |v| on a
  /// node of tangential velocity v and normal force f_z (F = 0 for f_z <= 0), and
  /// J = dF/dv. The default is the formula; at v = 0 it takes the limit of a law with
  /// mu(0) = 0.
  virtual void traction(double fz, const Eigen::Vector2d& v, const double* theta, Eigen::Vector2d& F,
                        Eigen::Matrix2d& J) const;
};

}  // namespace groove
