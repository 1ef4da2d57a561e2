// The hierarchical face method (hodlr): S of the step size compressed once per
// factorization over the whole face (CompressedSchur), cut to each contact state
// by index, and the Newton matrix factorized in the same form (HodlrLU). Storage
// and a product O(n k log n), a refresh O(n k^2 log^2 n): the method of large
// faces. The factor's dense S is released once compressed (FactorCache), so a
// cached step size holds no n^2 face block.
#include <algorithm>

#include "compressed_schur.hpp"
#include "face_system.hpp"
#include "groove/solver/schur_factor.hpp"
#include "hodlr_lu.hpp"

namespace groove::detail {
namespace {

class HodlrFaceSystem : public FaceSystem {
 public:
  HodlrFaceSystem(const SchurFactor& factor, const FaceDofs& dofs, double rtol)
      : S_(factor.schur(), dofs, rtol), tau_lu_(std::max(rtol, kLuTolerance) * S_.tau() / rtol) {}

  void setContact(const FaceDofs& dofs) override {
    xface_ = dofs.xface;
    zclosed_.assign(dofs.nodes(), -1);
    for (int i = 0; i < dofs.nodes(); ++i)
      if (!dofs.open(i)) zclosed_[i] = dofs.zface[i];
    last_x_.resize(0);
    lu_.setUnknowns(S_, dofs);
    dropLinearization();
  }
  // The Newton's residual asks for S x and G_z x at the same x: one product serves both.
  void applyS(const Eigen::VectorXd& x, Eigen::VectorXd& Sx) const override {
    const Eigen::VectorXd& y = product(x);
    Sx.resize(x.size());
    for (std::size_t a = 0; a < xface_.size(); ++a) Sx[a] = y[xface_[a]];
  }
  void applyGz(const Eigen::VectorXd& x, Eigen::VectorXd& Gzx) const override {
    const Eigen::VectorXd& y = product(x);
    Gzx.resize(Eigen::Index(zclosed_.size()));
    for (std::size_t i = 0; i < zclosed_.size(); ++i) Gzx[i] = zclosed_[i] >= 0 ? y[zclosed_[i]] : 0.0;
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& r) const override { return lu_.solve(r); }
  // A refresh costs about as much as 16 iterations (a solve and a product) at every
  // size measured (face_method_benchmark, z-graded H/16, H/24, H/32: 14.8, 14.6, 17.0):
  // both grow as n k log n with the same ranks.
  double refreshCost(int) const override { return 16.0; }
  double bytes() const override { return S_.bytes() + lu_.bytes(); }

 protected:
  void factorize(const FaceDofs& dofs, const FrictionLinearization& lin, double d) override {
    lu_.factorize(S_, dofs, lin, d, tau_lu_);
  }

 private:
  const Eigen::VectorXd& product(const Eigen::VectorXd& x) const {
    if (last_x_.size() != x.size() || last_x_ != x) {
      Eigen::VectorXd xf = Eigen::VectorXd::Zero(S_.size());
      for (std::size_t a = 0; a < xface_.size(); ++a) xf[xface_[a]] = x[a];
      S_.apply(xf, last_y_);
      last_x_ = x;
    }
    return last_y_;
  }
  // The chord LU's tolerance relative to max S_ii (at least the residual's).
  static constexpr double kLuTolerance = 1e-5;
  CompressedSchur S_;
  double tau_lu_;
  HodlrLU lu_;
  std::vector<int> xface_;    // face unknown -> face dof
  std::vector<int> zclosed_;  // contact node -> its u_z face dof when closed, else -1
  mutable Eigen::VectorXd last_x_, last_y_;
};

}  // namespace

std::unique_ptr<FaceSystem> makeHodlrFaceSystem(const SchurFactor& factor, const FaceDofs& dofs, double rtol) {
  return std::make_unique<HodlrFaceSystem>(factor, dofs, rtol);
}

}  // namespace groove::detail
