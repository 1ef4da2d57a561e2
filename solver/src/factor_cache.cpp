#include "factor_cache.hpp"

#include <cstdlib>
#include <stdexcept>

#include "sparse_util.hpp"
#include "wall_clock.hpp"

namespace groove::detail {

FactorCache::FactorCache(const fem::SparseMatrix& K, const fem::SparseMatrix& C, const Eigen::VectorXd& M,
                         const FaceDofs& dofs, const ImplicitOptions& opt, ImplicitStats& stats)
    : K_(K), C_(C), M_(M), dofs_(dofs), opt_(opt), stats_(stats) {}

fem::SparseMatrix FactorCache::permuted(double d) const {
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
  return submatrix(A, tmap, n, tmap, n);
}

void FactorCache::analyze(double d) {
  const fem::SparseMatrix A = permuted(d);
  nonzeros_ = long(A.nonZeros());
  pattern_ = std::make_unique<SchurFactor>();
  pattern_->analyzeOnly(A, int(dofs_.bulk.size()));
}

double FactorCache::entryBytes() const {
  const bool dense_s = faceSystemNeedsDenseSchur(opt_.face_solver);
  return pattern_->bytes(opt_.single_solves, dense_s) + faceSystemBytes(opt_.face_solver, dofs_);
}

double FactorCache::transientBytes() const {
  // While it runs: A, its permuted copy and lower triangle (12 bytes a nonzero
  // each), L_tt read out of the supernodes (nt^2 doubles) before S = L_tt L_tt^T,
  // and the double values a single-precision factor frees; a method that releases S
  // holds it here until it has its own form.
  const double nt = double(dofs_.face.size());
  const double s = faceSystemNeedsDenseSchur(opt_.face_solver) ? 0.0 : 8.0 * nt * nt;
  return 36.0 * double(nonzeros_) + 8.0 * nt * nt + s + pattern_->factorizingBytes(opt_.single_solves);
}

std::unique_ptr<FactorCache::Entry> FactorCache::make(double d) const {
  auto ne = std::make_unique<Entry>();
  ne->schur.setSinglePrecision(opt_.single_solves);
  // Every d gives the same pattern: the analysis serves every factorization.
  if (!ne->schur.compute(permuted(d), int(dofs_.bulk.size()), pattern_.get()))
    throw std::runtime_error("implicit: the iteration matrix is not positive definite");
  ne->face = makeFaceSystem(opt_.face_solver, ne->schur, dofs_, opt_.face_tol);
  if (!faceSystemNeedsDenseSchur(opt_.face_solver)) ne->schur.releaseSchur();
  return ne;
}

FactorCache::Entry& FactorCache::at(int rung, double d) {
  if (entries_.find(rung) == entries_.end()) {
    const bool ahead = ahead_.rung() == rung;
    settle();
    if (!ahead) {
      if (static_cast<int>(entries_.size()) >= opt_.cache) entries_.erase(victim(rung));
      const double t0 = now();
      if (!pattern_) analyze(d);
      entries_[rung] = make(d);
      ++stats_.factorizations;
      stats_.t_factor += now() - t0;
    }
  }
  return *find(rung);
}

void FactorCache::makeAhead(int rung, double d) {
  settle();
  if (static_cast<int>(entries_.size()) >= opt_.cache) entries_.erase(victim(rung));
  ahead_.start(rung, [this, d] { return make(d); });
}

void FactorCache::settle() {
  if (!ahead_.busy()) return;
  const int rung = ahead_.rung();
  double made = 0, waited = 0;
  entries_[rung] = ahead_.take(made, waited);
  ++stats_.factorizations;
  ++stats_.factorizations_ahead;
  stats_.t_factor += made;
  stats_.t_factor_wait += waited;
}

FactorCache::Entry* FactorCache::find(int rung) {
  auto it = entries_.find(rung);
  if (it == entries_.end()) return nullptr;
  Entry* e = it->second.get();
  e->used = ++clock_;
  if (e->contact != dofs_.key) {
    e->face->setContact(dofs_);
    e->contact = dofs_.key;
  }
  return e;
}

// The rung farthest from the one being made, the least recently used among equals.
// A run's steps move through the ladder by neighbouring rungs (a slip takes them
// down and back up), so the far rungs are the ones needed last: on the rung
// sequence of a z-graded H/12 run (46 rungs, 19,145 uses, 3 bulk slips) a cache of
// 24 refactorizes 307 times this way against 677 for least-recently-used (228 at
// best, knowing the future); of 16, 869 against 1,101.
std::map<int, std::unique_ptr<FactorCache::Entry>>::iterator FactorCache::victim(int rung) {
  auto v = entries_.begin();
  for (auto j = entries_.begin(); j != entries_.end(); ++j) {
    const int dj = std::abs(j->first - rung), dv = std::abs(v->first - rung);
    if (dj > dv || (dj == dv && j->second->used < v->second->used)) v = j;
  }
  return v;
}

void FactorCache::dropLinearizations() {
  for (auto& [rung, e] : entries_) e->face->dropLinearization();
}

}  // namespace groove::detail
