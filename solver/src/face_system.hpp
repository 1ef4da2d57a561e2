#pragma once
// FaceSystem (private to solver/src): the contact-face equations of one step size
// d, for the face Newton (face_newton.hpp). Condensing a TR-BDF2 stage onto the
// face leaves, for the face unknowns x (tangential velocities, u_z of open nodes),
//   S x - d F(x) = g,   f_z = f_z0 + G_z x / d  (the closed nodes' normal forces),
// with S the Schur complement of A = M + d C + d^2 K on the face unknowns and G_z
// its closed-u_z rows. A face method says how S and G_z are applied and how the
// Newton matrix S - w G_z - d J is factorized and solved; it is all a new method
// has to provide (one file: make it in makeFaceSystem).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "face_dofs.hpp"

namespace groove::detail {

class SchurFactor;

/// The friction's linearization at a Newton iterate: dF_i/dv_i per contact node,
/// and F_a / f_z per tangential unknown (F is proportional to f_z, which depends on
/// every unknown through G_z).
struct FrictionLinearization {
  std::vector<Eigen::Matrix2d> J;
  Eigen::VectorXd w;
};

class FaceSystem {
 public:
  virtual ~FaceSystem() = default;
  /// The face equations for the contact state of `dofs` (called when it changed).
  virtual void setContact(const FaceDofs& dofs) = 0;
  virtual void applyS(const Eigen::VectorXd& x, Eigen::VectorXd& Sx) const = 0;
  /// One row per contact node (zero for open nodes).
  virtual void applyGz(const Eigen::VectorXd& x, Eigen::VectorXd& Gzx) const = 0;
  /// (S - w G_z - d J)^-1 r at the last linearization (NaN where it is singular).
  virtual Eigen::VectorXd solve(const Eigen::VectorXd& r) const = 0;
  /// What a refresh of the factorization costs in Newton iterations, for `n`
  /// unknowns: the dense LU's 2/3 n^3 flops against ~20 n^2 for an iteration with
  /// its residuals.
  virtual double refreshCost(int n) const { return n / 30.0; }
  /// Bytes it holds now.
  virtual double bytes() const = 0;

  /// Factorizes the Newton matrix at `lin`; solve() uses it until the next call.
  void linearize(const FaceDofs& dofs, const FrictionLinearization& lin, double d) {
    factorize(dofs, lin, d);
    linearized_ = true;
  }
  bool linearized() const { return linearized_; }
  /// The next Newton iteration refactorizes (a slow contraction, a checkpoint).
  void dropLinearization() { linearized_ = false; }

 protected:
  virtual void factorize(const FaceDofs& dofs, const FrictionLinearization& lin, double d) = 0;

 private:
  bool linearized_ = false;
};

/// The face methods: `dense` and `krylov` (S read off the factor, a dense LU of the
/// Newton matrix), `hodlr` (S and the LU in hierarchical low-rank form, compressed
/// to `rtol` relative to S's largest diagonal entry).
std::unique_ptr<FaceSystem> makeFaceSystem(const std::string& method, const SchurFactor& factor,
                                           const FaceDofs& dofs, double rtol);
std::unique_ptr<FaceSystem> makeHodlrFaceSystem(const SchurFactor& factor, const FaceDofs& dofs, double rtol);
/// Bytes one face system of `method` will hold for the contact state of `dofs`
/// (hodlr: at an assumed rank, since the ranks are known only once compressed).
double faceSystemBytes(const std::string& method, const FaceDofs& dofs);
/// Whether the method reads the factor's dense S again after it is made (dense,
/// krylov: at each contact change); hodlr does not, so the factor can release it.
bool faceSystemNeedsDenseSchur(const std::string& method);

}  // namespace groove::detail
