#pragma once
// Anderson acceleration (Walker & Ni 2011, "type II") of a fixed-point iteration
// x = G(x): from the last m iterates and their residuals f = G(x) - x, the next
// iterate is the combination whose linearized residual is least in the 2-norm. On
// a linear map it is GMRES in disguise (the same Krylov space), so it converges
// where the plain iteration x <- G(x) does not contract, as long as I - G' keeps
// its eigenvalues away from 0.
#include <Eigen/Dense>
#include <deque>

namespace groove::detail {

class AndersonMixing {
 public:
  explicit AndersonMixing(int depth) : depth_(depth) {}

  /// The next iterate from x and g = G(x).
  Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& g) {
    const Eigen::VectorXd f = g - x;
    if (has_last_) {
      dX_.push_back(x - x_last_);
      dF_.push_back(f - f_last_);
      if (int(dX_.size()) > depth_) {
        dX_.pop_front();
        dF_.pop_front();
      }
    }
    x_last_ = x;
    f_last_ = f;
    has_last_ = true;
    const int m = int(dF_.size());
    if (m == 0) return g;
    Eigen::MatrixXd F(f.size(), m);
    for (int j = 0; j < m; ++j) F.col(j) = dF_[std::size_t(j)];
    // (A column-pivoting QR: differences that have become parallel drop out.)
    const Eigen::VectorXd gamma = F.colPivHouseholderQr().solve(f);
    Eigen::VectorXd out = g;
    for (int j = 0; j < m; ++j) out -= gamma[j] * (dX_[std::size_t(j)] + dF_[std::size_t(j)]);
    return out;
  }

 private:
  int depth_;
  bool has_last_ = false;
  Eigen::VectorXd x_last_, f_last_;
  std::deque<Eigen::VectorXd> dX_, dF_;
};

}  // namespace groove::detail
