#pragma once
// VelocityWeakeningLaw: the paper's law, eq. (mu_v), with its regularisation at v_e
// made continuous:
//   mu = mu_e v / v_e                  for 0 <= v <= v_e   (static region)
//   mu = mu_S - (mu_S - mu_K) v / v_c  for v_e < v < v_c   (velocity weakening)
//   mu = mu_K                          for v >= v_c        (kinetic)
// with mu_e = mu_S - (mu_S - mu_K) v_e / v_c, the weakening branch's value at v_e.
// The paper's static branch reaches mu_S at v_e and jumps down by (mu_S - mu_K) v_e /
// v_c (4.1e-4 at the defaults) to the weakening branch; there a node whose force
// balance falls in the gap has no solution, and an implicit Newton fails at every
// step size. Meeting the weakening branch at v_e removes the gap and keeps the law
// piecewise linear, so a semismooth Newton that has found every node's branch solves
// the stage equations exactly. At rest (the relaxation, paper eq. mu_v_ver1) a node
// carries up to mu_S.
#include "groove/core/friction_law.hpp"
#include "groove/core/physics.hpp"

namespace groove {

class VelocityWeakeningLaw final : public FrictionLaw {
 public:
  enum class Branch { Static, Weakening, Kinetic };

  explicit VelocityWeakeningLaw(const Friction& f);
  std::string name() const override { return "velocity-weakening"; }

  Branch branch(double v) const {
    if (v <= f_.ve) return Branch::Static;
    if (v < f_.vc) return Branch::Weakening;
    return Branch::Kinetic;
  }
  double mu(double v, const double* theta = nullptr) const override;
  double dmu(double v, const double* theta = nullptr) const override;
  double staticLimit(const double* = nullptr) const override { return f_.mu_s; }
  double weakeningSlope() const override { return (f_.mu_s - f_.mu_k) / f_.vc; }
  double slipSpeed() const override { return f_.ve; }
  /// In closed form, branch by branch (static, weakening, kinetic): the law is
  /// continuous and, below the stable step (k weakeningSlope() < 1), s + k mu(s)
  /// increases with s, so exactly one branch holds the root.
  double solveNode(double s_star, double k, const double* theta = nullptr) const override;
  /// The branch solveNode() found its root on (for tests and diagnostics).
  Branch nodeBranch(double s_star, double k) const;
  void traction(double fz, const Eigen::Vector2d& v, const double* theta, Eigen::Vector2d& F,
                Eigen::Matrix2d& J) const override;

  /// mu_e: the static branch's value at v_e.
  double muE() const { return f_.mu_s - (f_.mu_s - f_.mu_k) * f_.ve / f_.vc; }
  const Friction& parameters() const { return f_; }

 private:
  Friction f_;
};

}  // namespace groove
