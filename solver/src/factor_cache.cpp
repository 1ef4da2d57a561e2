#include "factor_cache.hpp"

#include <stdexcept>

#include "sparse_util.hpp"
#include "wall_clock.hpp"

namespace groove::detail {

FactorCache::FactorCache(const fem::SparseMatrix& K, const fem::SparseMatrix& C, const Eigen::VectorXd& M,
                         const FaceDofs& dofs, const ImplicitOptions& opt, ImplicitStats& stats)
    : K_(K), C_(C), M_(M), dofs_(dofs), opt_(opt), stats_(stats) {}

FactorCache::Entry& FactorCache::at(int rung, double d) {
  auto it = entries_.find(rung);
  Entry* e = nullptr;
  if (it != entries_.end()) {
    e = it->second.get();
  } else {
    if (static_cast<int>(entries_.size()) >= opt_.cache) {  // evict the least recently used
      auto lru = entries_.begin();
      for (auto j = entries_.begin(); j != entries_.end(); ++j)
        if (j->second->used < lru->second->used) lru = j;
      entries_.erase(lru);
    }
    const double t0 = now();
    auto ne = std::make_unique<Entry>();
    fem::SparseMatrix Md(M_.size(), M_.size());
    Md.reserve(Eigen::VectorXi::Constant(M_.size(), 1));
    for (int i = 0; i < M_.size(); ++i) Md.insert(i, i) = M_[i];
    const fem::SparseMatrix A = Md + d * C_ + (d * d) * K_;
    const auto& bulk = dofs_.bulk;
    const auto& face = dofs_.face;
    const int nb = int(bulk.size()), n = nb + int(face.size());
    std::vector<int> tmap(M_.size(), -1);
    for (int i = 0; i < nb; ++i) tmap[bulk[i]] = i;
    for (std::size_t j = 0; j < face.size(); ++j) tmap[face[j]] = nb + int(j);
    ne->schur.setSinglePrecision(opt_.single_solves);
    // Every d gives the same pattern: a cached factor's ordering and analysis serve.
    const SchurFactor* like = entries_.empty() ? nullptr : &entries_.begin()->second->schur;
    if (!ne->schur.compute(submatrix(A, tmap, n, tmap, n), nb, like))
      throw std::runtime_error("implicit: the iteration matrix is not positive definite");
    ne->face = makeFaceSystem(opt_.face_solver, ne->schur);
    ++stats_.factorizations;
    stats_.t_factor += now() - t0;
    e = ne.get();
    entries_[rung] = std::move(ne);
  }
  e->used = ++clock_;
  if (e->contact != dofs_.key) {
    e->face->setContact(dofs_);
    e->contact = dofs_.key;
  }
  return *e;
}

void FactorCache::dropLinearizations() {
  for (auto& [rung, e] : entries_) e->face->dropLinearization();
}

}  // namespace groove::detail
