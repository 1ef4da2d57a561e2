#pragma once
// FactorCache (private to solver/src): the implicit integrator's factorizations of
// A(d) = M + d C + d^2 K, one per rung of the step-size ladder, the contact face
// ordered last (SchurFactor), each with its face system (face_system.hpp) for the
// current contact state. At most `capacity` are kept; the rung farthest from the
// one being made goes (victim()).
#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>

#include "face_dofs.hpp"
#include "face_system.hpp"
#include "groove/solver/fem/assembly.hpp"
#include "groove/solver/implicit_integrator.hpp"
#include "groove/solver/schur_factor.hpp"

namespace groove::detail {

struct CachedFactor {
  SchurFactor schur;                 // over [bulk, face], the face last
  std::unique_ptr<FaceSystem> face;  // cut for the contact state `contact`
  std::string contact;
  long used = 0;                     // the cache clock at its last use
};

class FactorCache {
 public:
  using Entry = CachedFactor;

  FactorCache(const fem::SparseMatrix& K, const fem::SparseMatrix& C, const Eigen::VectorXd& M,
              const FaceDofs& dofs, const ImplicitOptions& opt, ImplicitStats& stats);

  /// The factorization of A(d) for ladder rung `rung` (made if missing), its face
  /// system cut for the contact state of the FaceDofs.
  Entry& at(int rung, double d);
  /// The rung's cached factorization (marked used, cut for the contact state), or null.
  Entry* find(int rung);
  bool full() const { return int(entries_.size()) >= opt_.cache; }
  /// The ordering and symbolic analysis of A (every d has the same pattern), shared
  /// by every factorization; before the first, so that its sizes are known early.
  void analyze(double d);
  /// Bytes one cached factorization holds with its face system, and the most a
  /// factorization needs besides while it runs (after analyze()).
  double entryBytes() const;
  double transientBytes() const;
  /// Every face system refactorizes its Newton matrix at its next use.
  void dropLinearizations();
  void clear() { entries_.clear(); }
  const std::map<int, std::unique_ptr<Entry>>& entries() const { return entries_; }
  long clock() const { return clock_; }
  /// For a resume: the clock and the last uses as the saved run had them.
  void restoreClock(long clock) { clock_ = clock; }

 private:
  const fem::SparseMatrix &K_, &C_;
  const Eigen::VectorXd& M_;
  const FaceDofs& dofs_;
  const ImplicitOptions& opt_;
  ImplicitStats& stats_;
  fem::SparseMatrix permuted(double d) const;  // A(d) over [bulk, face]
  std::map<int, std::unique_ptr<Entry>>::iterator victim(int rung);
  std::unique_ptr<SchurFactor> pattern_;            // the symbolic analysis
  long nonzeros_ = 0;                               // of A
  std::map<int, std::unique_ptr<Entry>> entries_;  // by rung
  long clock_ = 0;
};

}  // namespace groove::detail
