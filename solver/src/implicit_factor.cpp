// The implicit integrator's face bookkeeping and its factor cache: which dofs form
// the contact face and which of them are unknowns for the current contact state,
// the step-size ladder, and one Schur factorization of M + d C + d^2 K per rung.
#include <cmath>
#include <stdexcept>

#include "implicit_factor.hpp"
#include "sparse_util.hpp"

namespace groove {

using detail::now;

void ImplicitIntegrator::setupFace() {
  // The face: every contact node's tangential dofs (those the symmetry face does
  // not fix) and its u_z. It trails the factorization whatever the contact state.
  const int ndof = block_.numDofs();
  const auto& mask = block_.constraintMask();
  const auto& c = block_.contact();
  const int nn = int(c.nodes.size());
  face_.clear();
  face_node_.clear();
  tslot_face_.assign(2 * nn, -1);
  zface_.assign(nn, -1);
  std::vector<char> on_face(ndof, 0);
  for (int i = 0; i < nn; ++i)
    for (int k = 0; k < 2; ++k) {
      const int dof = 3 * c.nodes[i] + k;
      if (mask[dof]) continue;
      tslot_face_[2 * i + k] = int(face_.size());
      face_.push_back(dof);
      face_node_.push_back(i);
      on_face[dof] = 1;
    }
  for (int i = 0; i < nn; ++i) {
    const int dof = 3 * c.nodes[i] + 2;
    zface_[i] = int(face_.size());
    face_.push_back(dof);
    face_node_.push_back(i);
    on_face[dof] = 1;
  }
  bulk_.clear();
  for (int d = 0; d < ndof; ++d)
    if (!mask[d] && !on_face[d]) bulk_.push_back(d);
}

void ImplicitIntegrator::classify() {
  // Known velocities: plate y, symmetry x, u_z of closed contact nodes. The face
  // unknowns x: the tangential dofs and u_z of the open nodes.
  const int ndof = block_.numDofs();
  const auto& mask = block_.constraintMask();
  known_.clear();
  for (int d = 0; d < ndof; ++d)
    if (mask[d]) known_.push_back(d);
  for (std::size_t i = 0; i < open_.size(); ++i)
    if (!open_[i]) known_.push_back(face_[zface_[i]]);
  xface_.clear();
  xslot_.assign(face_.size(), -1);
  for (std::size_t j = 0; j < face_.size(); ++j) {
    const bool z = int(j) == zface_[face_node_[j]];
    if (z && !open_[face_node_[j]]) continue;
    xslot_[j] = int(xface_.size());
    xface_.push_back(int(j));
  }
  open_key_.assign(open_.begin(), open_.end());
}

double ImplicitIntegrator::quantize(double h) const {
  // Step sizes on the ladder h_ref 2^(k/rungs), so that factorizations can be reused.
  const double r = opt_.rungs;
  const double k = std::floor(r * std::log2(h / h_ref_) + 1e-9);
  return h_ref_ * std::exp2(k / r);
}

ImplicitIntegrator::Factor& ImplicitIntegrator::factor(double d) {
  const int key =
      static_cast<int>(std::lround(opt_.rungs * std::log2(d / (trbdf2::d_over_h * h_ref_))));
  auto it = cache_.find(key);
  Factor* f = nullptr;
  if (it != cache_.end()) {
    f = it->second.get();
  } else {
    if (static_cast<int>(cache_.size()) >= opt_.cache) {  // evict the least recently used
      auto lru = cache_.begin();
      for (auto j = cache_.begin(); j != cache_.end(); ++j)
        if (j->second->used < lru->second->used) lru = j;
      cache_.erase(lru);
    }
    const double t0 = now();
    auto nf = std::make_unique<Factor>();
    fem::SparseMatrix Md(M_.size(), M_.size());
    Md.reserve(Eigen::VectorXi::Constant(M_.size(), 1));
    for (int i = 0; i < M_.size(); ++i) Md.insert(i, i) = M_[i];
    nf->A = Md + d * C_ + (d * d) * K_;
    const int nb = int(bulk_.size()), n = nb + int(face_.size());
    std::vector<int> tmap(block_.numDofs(), -1);
    for (int i = 0; i < nb; ++i) tmap[bulk_[i]] = i;
    for (std::size_t j = 0; j < face_.size(); ++j) tmap[face_[j]] = nb + int(j);
    nf->schur.setSinglePrecision(opt_.single_solves);
    // Every d gives the same pattern: a cached factor's ordering and analysis serve.
    const detail::SchurFactor* like = cache_.empty() ? nullptr : &cache_.begin()->second->schur;
    if (!nf->schur.compute(detail::submatrix(nf->A, tmap, n, tmap, n), nb, like))
      throw std::runtime_error("implicit: the iteration matrix is not positive definite");
    ++stats_.factorizations;
    stats_.t_factor += now() - t0;
    f = nf.get();
    cache_[key] = std::move(nf);
  }
  f->used = ++use_clock_;
  if (f->open_key != open_key_) {
    // The face system for this contact state, cut out of the Schur complement.
    const Eigen::MatrixXd& Sf = f->schur.schur();
    const int nx = int(xface_.size()), nn = int(open_.size());
    f->S = Sf(xface_, xface_);
    f->Gz = Eigen::MatrixXd::Zero(nn, nx);
    for (int i = 0; i < nn; ++i)
      if (!open_[i]) f->Gz.row(i) = Sf(zface_[i], xface_);
    f->gz_row.assign(nx, -1);
    for (int a = 0; a < nx; ++a)
      if (xface_[a] != zface_[face_node_[xface_[a]]]) f->gz_row[a] = face_node_[xface_[a]];
    f->open_key = open_key_;
    f->lu_valid = false;
  }
  return *f;
}

}  // namespace groove
