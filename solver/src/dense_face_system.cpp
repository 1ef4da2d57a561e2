// The dense face method: S is the trailing block of the factor (SchurFactor),
// cut to the face unknowns for each contact state, and the Newton matrix is
// assembled and factorized by a single-precision dense LU (DenseLU). Cost per
// refresh n_x^3, storage n_x^2 per step size: the method of small faces.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dense_lapack.hpp"
#include "face_system.hpp"
#include "groove/solver/schur_factor.hpp"

namespace groove::detail {
namespace {

class DenseFaceSystem : public FaceSystem {
 public:
  explicit DenseFaceSystem(const SchurFactor& factor) : factor_(factor) {}

  void setContact(const FaceDofs& dofs) override {
    // The face system for this contact state, cut out of the Schur complement.
    const Eigen::MatrixXd& Sf = factor_.schur();
    const int nx = dofs.unknowns(), nn = dofs.nodes();
    S_ = Sf(dofs.xface, dofs.xface);
    Gz_ = Eigen::MatrixXd::Zero(nn, nx);
    for (int i = 0; i < nn; ++i)
      if (!dofs.open(i)) Gz_.row(i) = Sf(dofs.zface[i], dofs.xface);
    dropLinearization();
  }
  void applyS(const Eigen::VectorXd& x, Eigen::VectorXd& Sx) const override { symv(S_, x, Sx); }
  void applyGz(const Eigen::VectorXd& x, Eigen::VectorXd& Gzx) const override { gemv(Gz_, x, Gzx); }
  Eigen::VectorXd solve(const Eigen::VectorXd& r) const override { return lu_.solve(r); }
  double bytes() const override {
    return 8.0 * double(S_.size() + Gz_.size()) + 4.0 * double(S_.size() + S_.rows());  // the float LU and its pivots
  }

 protected:
  // Assembled straight into the LU's single-precision storage, in one pass over S.
  void factorize(const FaceDofs& dofs, const FrictionLinearization& lin, double d) override {
    const int nx = dofs.unknowns();
    const auto& gz_row = dofs.gz_row;
    Eigen::MatrixXf& J = lu_.matrix();
    J.resize(nx, nx);
    for (int b = 0; b < nx; ++b) {
      const double* Sb = S_.col(b).data();
      const double* Gb = Gz_.col(b).data();
      float* Jb = J.col(b).data();
      for (int a = 0; a < nx; ++a) {
        const int g = gz_row[a];
        Jb[a] = float(g < 0 ? Sb[a] : Sb[a] - lin.w[a] * Gb[g]);
      }
    }
    dofs.forEachFrictionBlock([&](int i, int k, int l, int a, int b) {
      const int g = gz_row[a];
      const double Jab = (g < 0 ? S_(a, b) : S_(a, b) - lin.w[a] * Gz_(g, b)) - d * lin.J[i](k, l);
      J(a, b) = float(Jab);
    });
    lu_.factorize();
  }

 private:
  const SchurFactor& factor_;
  Eigen::MatrixXd S_;   // Schur complement on the face unknowns
  Eigen::MatrixXd Gz_;  // per contact node: its u_z row of the Schur complement
  DenseLU lu_;          // of S - w G_z - d J at the last linearization
};

}  // namespace

std::unique_ptr<FaceSystem> makeFaceSystem(const std::string& method, const SchurFactor& factor,
                                           const FaceDofs& dofs, double rtol) {
  // krylov: the same storage; its Newton steps differ (face_newton.hpp).
  if (method == "dense" || method == "krylov") return std::make_unique<DenseFaceSystem>(factor);
  if (method == "hodlr") return makeHodlrFaceSystem(factor, dofs, rtol);
  throw std::invalid_argument("face-solver: unknown method '" + method + "'");
}

bool faceSystemNeedsDenseSchur(const std::string& method) { return method != "hodlr"; }

double faceSystemBytes(const std::string& method, const FaceDofs& dofs) {
  const double nx = dofs.unknowns(), nn = dofs.nodes(), nf = double(dofs.face.size());
  if (method == "dense" || method == "krylov")
    return 8.0 * nx * nx + 8.0 * nn * nx + 4.0 * nx * nx + 4.0 * nx;  // S, G_z, the float LU, pivots
  if (method != "hodlr") throw std::invalid_argument("face-solver: unknown method '" + method + "'");
  // Leaves of 32 nodes (3 dofs each) dense in S~ and in the LU; per level, U and V
  // over the whole face in S~, and P, Q, X, Y, Z0, Z1 over the unknowns in the LU, at
  // rank 48 (the plan of z-graded H/24 came within 0.2% of its run's peak).
  const double rank = 48.0, leaf = 96.0, levels = std::max(1.0, std::ceil(std::log2(std::max(nn / 32.0, 1.0))));
  return 8.0 * (nf * leaf + nx * leaf + levels * rank * (2.0 * nf + 6.0 * nx));
}

}  // namespace groove::detail
