#pragma once
// FactorCache (private to solver/src): the implicit integrator's factorizations of
// A(d) = M + d C + d^2 K, one per rung of the step-size ladder, the contact face
// ordered last (SchurFactor), each with its face system (face_system.hpp) for the
// current contact state. At most `capacity` are kept; the rung farthest from the
// one being made goes (victim()). One factorization at a time can be made ahead of
// its use on a second thread (factor_ahead.hpp); it counts against the capacity
// from when it is started.
#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>

#include "face_dofs.hpp"
#include "face_system.hpp"
#include "factor_ahead.hpp"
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

  /// The factorization of A(d) for ladder rung `rung` (made if missing, or taken from
  /// makeAhead()), its face system cut for the contact state of the FaceDofs. A factor
  /// made ahead for another rung joins the cache first.
  Entry& at(int rung, double d);
  /// Starts making the factorization of `rung`, which the cache (full) lacks, ahead
  /// (FactorAhead): the rung farthest from it
  /// goes now, so that the cache with the factor being made keeps to its capacity; a
  /// factor made ahead before joins the cache first. The rung is not in the cache (not
  /// found by find()) until at() or settle().
  void makeAhead(int rung, double d);
  /// The rung being made ahead, or FactorAhead::kNone.
  int aheadRung() const { return ahead_.rung(); }
  /// The factor made ahead (if any) joins the cache.
  void settle();
  /// Gives the caller its threads back once the factor made ahead is done.
  void poll() { ahead_.poll(); }
  /// The rung's cached factorization (marked used, cut for the contact state), or null.
  Entry* find(int rung);
  bool full() const { return int(entries_.size()) + (ahead_.busy() ? 1 : 0) >= opt_.cache; }
  /// The ordering and symbolic analysis of A (every d has the same pattern), shared
  /// by every factorization; before the first, so that its sizes are known early.
  void analyze(double d);
  /// Bytes one cached factorization holds with its face system, and the most a
  /// factorization needs besides while it runs (after analyze()).
  double entryBytes() const;
  double transientBytes() const;
  /// Every face system refactorizes its Newton matrix at its next use.
  void dropLinearizations();
  void clear() {
    ahead_.discard();
    entries_.clear();
  }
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
  // A(d)'s factorization and face system (not yet cut for a contact state). Reads
  // only what is fixed for the run: it may run on FactorAhead's thread.
  std::unique_ptr<Entry> make(double d) const;
  std::map<int, std::unique_ptr<Entry>>::iterator victim(int rung);
  std::unique_ptr<SchurFactor> pattern_;            // the symbolic analysis
  long nonzeros_ = 0;                               // of A
  std::map<int, std::unique_ptr<Entry>> entries_;  // by rung
  long clock_ = 0;
  FactorAhead ahead_;  // (last: its thread, which reads the members above, ends first)
};

}  // namespace groove::detail
