#include "groove/solver/relaxation.hpp"

#include "cholmod_ordering.hpp"
#include "dense_lapack.hpp"
#include "sparse_util.hpp"

#include <Eigen/CholmodSupport>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

namespace groove {

namespace {
// K u = f on the free dofs (u = 0 on the fixed ones), plus optional springs kt
// on some free dofs; factorized once, solved for many right-hand sides. CHOLMOD's
// supernodal Cholesky: Eigen's simplicial LDLT took 34 s of a uniform H/16 run's
// start (and minutes at H/24) for the relaxation's few factorizations.
class ConstrainedSolve {
 public:
  int factorize(const fem::SparseMatrix& K, const std::vector<char>& fixed,
                const std::vector<int>& springs, double kt) {
    const int ndof = static_cast<int>(fixed.size());
    map_.assign(ndof, -1);
    nfree_ = 0;
    for (int d = 0; d < ndof; ++d)
      if (!fixed[d]) map_[d] = nfree_++;
    fem::SparseMatrix A = detail::submatrix(K, map_, nfree_, map_, nfree_);
    for (int d : springs)
      if (map_[d] >= 0) A.coeffRef(map_[d], map_[d]) += kt;
    detail::singleThreadedBlas();  // before CHOLMOD's first BLAS call: reproducible digits
    {
      const std::lock_guard<std::mutex> ordering(detail::orderingMutex());
      chol_.analyzePattern(A);
    }
    chol_.factorize(A);
    if (chol_.info() != Eigen::Success)
      throw std::runtime_error("relaxation: the constrained stiffness is singular");
    return 1;
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& f) const {
    Eigen::VectorXd rhs(nfree_);
    for (std::size_t d = 0; d < map_.size(); ++d)
      if (map_[d] >= 0) rhs[map_[d]] = f[d];
    const Eigen::VectorXd x = chol_.solve(rhs);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(f.size());
    for (std::size_t d = 0; d < map_.size(); ++d)
      if (map_[d] >= 0) u[d] = x[map_[d]];
    return u;
  }

 private:
  std::vector<int> map_;
  int nfree_ = 0;
  Eigen::CholmodSupernodalLLT<fem::SparseMatrix> chol_;
};

// Without friction nothing on the contact face holds the block in its plane: pin
// the in-plane rigid modes that neither the plate (held) nor the symmetry face
// holds, at plate nodes (the net in-plane load is zero, so the pins carry none):
// y at the plate node of least x, x there too without a symmetry face, and then
// the rotation about z by y at the plate node of largest x.
void pinRigidModes(const BlockModel& block, const RelaxationOptions& opt, std::vector<char>& fixed) {
  const auto& plate = block.plateNodes();
  const auto& X = block.mesh().nodes;
  auto byX = [&](int a, int b) { return X(a, 0) < X(b, 0); };
  const int first = *std::min_element(plate.begin(), plate.end(), byX);
  const int last = *std::max_element(plate.begin(), plate.end(), byX);
  const bool symmetric = !block.symmetryNodes().empty();
  if (opt.plate == RelaxedPlate::Free) fixed[3 * first + 1] = 1;
  if (!symmetric) fixed[3 * first] = 1;
  if (!symmetric && opt.plate == RelaxedPlate::Free) fixed[3 * last + 1] = 1;
}

// Fixed dofs: the symmetry constraint, the plate's (held, or pinned at one node
// when nothing else holds the block in y), u_z of closed contact nodes, and u_x,
// u_y of the contact nodes marked stuck when `fix_stuck`.
std::vector<char> fixedDofs(const BlockModel& block, const std::vector<ContactState>& state,
                            bool fix_stuck, const RelaxationOptions& opt) {
  const auto& mask = block.constraintMask();
  std::vector<char> fixed(mask.size());
  for (std::size_t d = 0; d < mask.size(); ++d)
    fixed[d] = mask[d] == DofConstraint::Symmetry ||
               (mask[d] == DofConstraint::Plate && opt.plate == RelaxedPlate::Held);
  if (opt.friction == RelaxedFriction::None) pinRigidModes(block, opt, fixed);
  const auto& nodes = block.contact().nodes;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (state[i] == ContactState::Open) continue;
    fixed[3 * nodes[i] + 2] = 1;
    if (fix_stuck && state[i] == ContactState::Stuck) fixed[3 * nodes[i]] = fixed[3 * nodes[i] + 1] = 1;
  }
  return fixed;
}

// The relaxation over one stiffness: the Uzawa iteration finds the contact sets,
// the polish solves the equilibrium with those sets exactly.
class Relaxation {
 public:
  Relaxation(const BlockModel& block, const RelaxationOptions& opt)
      : block_(block), opt_(opt), K_(block.bulk().stiffness()), fp_(block.pressureForce()),
        nodes_(block.contact().nodes), nc_(static_cast<int>(nodes_.size())) {
    // At rest a node carries up to the law's static limit (mu_S for the paper's law).
    const FrictionLaw& law = block.law();
    if (opt.friction != RelaxedFriction::None)
      mu_rest_ = law.staticLimit(law.nodeState(law.initialStates(1), 0));
    // Tangential penalty of the augmented Lagrangian, scaled to the stiffness.
    for (int n : nodes_) kt_ += K_.coeff(3 * n, 3 * n) + K_.coeff(3 * n + 1, 3 * n + 1);
    kt_ *= opt.penalty / (2.0 * nc_);
  }

  RelaxationResult run() {
    RelaxationResult r;
    r.state.assign(nc_, ContactState::Stuck);
    r.f_z = Eigen::VectorXd::Zero(nc_);
    r.f_t = Eigen::MatrixX2d::Zero(nc_, 2);  // lambda: tangential substrate force
    r.u = Eigen::VectorXd::Zero(block_.numDofs());
    uzawa(r);
    polish(r);
    if (!block_.contactOpens()) r.f_z = r.f_z.cwiseMax(0.0);
    for (int i = 0; i < nc_; ++i) {
      r.slipping += r.state[i] == ContactState::Slipping;
      r.open += r.state[i] == ContactState::Open;
    }
    // F_T at U = 0: the y-force the plate exerts, K u - f_p on the plate's y dofs.
    const Eigen::VectorXd Ku = K_ * r.u;
    for (int n : block_.plateNodes()) r.plate_force += Ku[3 * n + 1] - fp_[3 * n + 1];
    r.plate_force *= block_.reportFactor();
    return r;
  }

 private:
  // The normal force friction acts on: a bilateral contact holds a node in tension
  // down, and it carries no friction (unilateral: a closed node's f_z, as solved).
  double carried(double fz) const { return block_.contactOpens() ? fz : std::max(fz, 0.0); }

  void uzawa(RelaxationResult& r) {
    std::vector<int> springs;  // the tangential contact dofs
    for (int n : nodes_)
      for (int k = 0; k < 2; ++k) springs.push_back(3 * n + k);
    std::vector<char> open(nc_, 0);
    bool refactor = true;
    for (r.iterations = 1; r.iterations <= opt_.max_iterations; ++r.iterations) {
      if (refactor) {
        std::vector<ContactState> state(nc_);
        for (int i = 0; i < nc_; ++i) state[i] = open[i] ? ContactState::Open : ContactState::Slipping;
        r.factorizations += solver_.factorize(K_, fixedDofs(block_, state, false, opt_), springs, kt_);
        refactor = false;
      }
      Eigen::VectorXd f = fp_;
      for (int i = 0; i < nc_; ++i)
        for (int k = 0; k < 2; ++k) f[3 * nodes_[i] + k] += r.f_t(i, k);
      r.u = solver_.solve(f);
      if (updateMultipliers(r, open)) {
        refactor = true;
        continue;
      }
      if (change_ <= opt_.tol * fz_max_ && u_stick_ <= opt_.tol * fz_max_) return;
    }
    throw std::runtime_error("relaxation: the friction forces did not settle in " +
                             std::to_string(opt_.max_iterations) + " iterations");
  }

  // Normal forces from equilibrium at the fixed z dofs; Uzawa update of lambda.
  // True where a node opened or closed (the solver's sets change).
  bool updateMultipliers(RelaxationResult& r, std::vector<char>& open) {
    const auto& mask = block_.constraintMask();
    const Eigen::VectorXd Ku = K_ * r.u;
    fz_max_ = change_ = u_stick_ = 0;
    bool opened = false;
    for (int i = 0; i < nc_; ++i) {
      const int n = nodes_[i];
      if (open[i]) {
        if (r.u[3 * n + 2] < 0) {
          open[i] = 0;
          opened = true;
        }
        r.f_z[i] = 0;
        continue;
      }
      const double fz = Ku[3 * n + 2] - fp_[3 * n + 2];
      if (fz < 0 && block_.contactOpens()) {
        open[i] = 1;
        opened = true;
        r.f_t.row(i).setZero();
      }
      r.f_z[i] = std::max(fz, 0.0);
      fz_max_ = std::max(fz_max_, r.f_z[i]);
      const Eigen::Vector2d ut(mask[3 * n] != DofConstraint::Free ? 0.0 : r.u[3 * n], r.u[3 * n + 1]);
      Eigen::Vector2d lam = r.f_t.row(i).transpose() - kt_ * ut;
      const double bound = mu_rest_ * r.f_z[i];
      const bool slips = lam.norm() > bound;
      if (slips)
        lam *= bound / lam.norm();
      else
        u_stick_ = std::max(u_stick_, kt_ * ut.norm());
      change_ = std::max(change_, (lam - r.f_t.row(i).transpose()).norm());
      r.f_t.row(i) = lam.transpose();
      r.state[i] = open[i] ? ContactState::Open : (slips ? ContactState::Slipping : ContactState::Stuck);
    }
    return opened;
  }

  // The penalty springs also pull on slipping nodes (by k_t u_t), so the Uzawa
  // state is not an exact equilibrium there. Re-solve with the sets it found,
  // exactly: stuck nodes fixed in x, y; slipping nodes loaded by mu_S f_z along
  // their friction direction (f_z recomputed until it settles). Where that moves a
  // stuck node past mu_S, or a slipping node against its friction, flip it and
  // solve again: from the Uzawa sets this active-set loop needs a few rounds.
  void polish(RelaxationResult& r) {
    Eigen::MatrixX2d dir = Eigen::MatrixX2d::Zero(nc_, 2);
    for (int i = 0; i < nc_; ++i)
      if (r.state[i] == ContactState::Slipping && r.f_t.row(i).norm() > 0)  // (none without friction)
        dir.row(i) = r.f_t.row(i) / r.f_t.row(i).norm();
    for (int round = 0;; ++round) {
      r.factorizations += solver_.factorize(K_, fixedDofs(block_, r.state, true, opt_), {}, 0.0);
      settleNormalForces(r, dir);
      const int flips = flipStates(r, dir);
      if (flips == 0) return;
      if (round == 50) {
        // The sets cycle (seen at nu = 0.49: a few edge nodes flip back and forth).
        // The last solve is an equilibrium with these sets; the push corrects the
        // few nodes on the wrong side of mu_S within its first steps.
        r.unsettled = flips;
        return;
      }
    }
  }

  // With the sets fixed: the slipping nodes' friction follows f_z, so solve until
  // f_z settles; the stuck nodes' f_t are their reactions.
  void settleNormalForces(RelaxationResult& r, const Eigen::MatrixX2d& dir) {
    const auto& mask = block_.constraintMask();
    for (int pass = 0; pass < 50; ++pass) {
      Eigen::VectorXd f = fp_;
      for (int i = 0; i < nc_; ++i)
        if (r.state[i] == ContactState::Slipping)
          for (int k = 0; k < 2; ++k) f[3 * nodes_[i] + k] += mu_rest_ * carried(r.f_z[i]) * dir(i, k);
      r.u = solver_.solve(f);
      const Eigen::VectorXd Ku = K_ * r.u;
      double change = 0, fz_max = 0;
      for (int i = 0; i < nc_; ++i) {
        const int n = nodes_[i];
        if (r.state[i] == ContactState::Open) continue;
        const double fz = Ku[3 * n + 2] - fp_[3 * n + 2];
        change = std::max(change, std::abs(fz - r.f_z[i]));
        fz_max = std::max(fz_max, fz);
        r.f_z[i] = fz;
        // (on the symmetry face the x reaction is the mirror half's, not friction)
        for (int k = 0; k < 2; ++k)
          r.f_t(i, k) = mask[3 * n + k] == DofConstraint::Free ? Ku[3 * n + k] - fp_[3 * n + k] : 0.0;
      }
      if (change <= opt_.tol * fz_max) return;
    }
  }

  // A stuck node past mu_S slips along its force; a slipping node that moved
  // along its friction force sticks. Returns how many flipped.
  int flipStates(RelaxationResult& r, Eigen::MatrixX2d& dir) const {
    int flips = 0;
    for (int i = 0; i < nc_; ++i) {
      const int n = nodes_[i];
      const Eigen::Vector2d ft = r.f_t.row(i).transpose();
      if (r.state[i] == ContactState::Stuck && ft.norm() > mu_rest_ * carried(r.f_z[i]) * (1 + 1e-12)) {
        r.state[i] = ContactState::Slipping;
        dir.row(i) = (ft / ft.norm()).transpose();
        ++flips;
      } else if (r.state[i] == ContactState::Slipping) {
        const Eigen::Vector2d ut(r.u[3 * n], r.u[3 * n + 1]);
        if (ut.dot(dir.row(i).transpose()) > 0) {
          r.state[i] = ContactState::Stuck;
          ++flips;
        }
      }
    }
    return flips;
  }

  const BlockModel& block_;
  const RelaxationOptions& opt_;
  const fem::SparseMatrix K_;
  const Eigen::VectorXd& fp_;
  const std::vector<int>& nodes_;  // the contact nodes
  const int nc_;
  double mu_rest_ = 0, kt_ = 0;
  ConstrainedSolve solver_;
  double fz_max_ = 0, change_ = 0, u_stick_ = 0;  // of the last Uzawa update
};
}  // namespace

RelaxationResult relax(const BlockModel& block, const RelaxationOptions& opt) {
  return Relaxation(block, opt).run();
}

}  // namespace groove
