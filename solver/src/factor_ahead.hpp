#pragma once
// FactorAhead (private to solver/src): one factorization made ahead of its use, on a
// thread of its own while the integrator goes on with one thread fewer. Which factor
// is made, and when it joins the cache, the run decides by its own counts
// (FactorCache::makeAhead, implicit_reach.cpp), never by which thread finishes first;
// on one thread the factorization runs when it is taken. So the run is the same on
// any thread count, and a second core takes the serial CHOLMOD factorization off the
// integrator's path.
#include <functional>
#include <future>
#include <memory>

namespace groove::detail {

struct CachedFactor;

class FactorAhead {
 public:
  using Make = std::function<std::unique_ptr<CachedFactor>()>;
  static constexpr int kNone = -(1 << 30);

  FactorAhead() = default;
  FactorAhead(const FactorAhead&) = delete;
  FactorAhead& operator=(const FactorAhead&) = delete;
  ~FactorAhead();

  /// Starts making the factor of `rung` (on a thread of its own if the caller has two
  /// or more OpenMP threads; the caller keeps one fewer until it is done). !busy().
  void start(int rung, Make make);
  bool busy() const { return rung_ != kNone; }
  int rung() const { return rung_; }
  /// Gives the caller its threads back once the factor is made (cheap, at any time).
  void poll();
  /// The factor, made here on one thread or waited for; `made_s` the seconds it took
  /// to make, `waited_s` those the caller spent on it (made here: the same).
  std::unique_ptr<CachedFactor> take(double& made_s, double& waited_s);
  /// Drops the factor being made (waiting for its thread).
  void discard();

 private:
  struct Made {
    std::unique_ptr<CachedFactor> factor;
    double seconds = 0;
  };
  void restoreThreads();
  int rung_ = kNone;
  Make make_;               // when made at take()
  std::future<Made> job_;   // when made on its own thread
  int caller_threads_ = 0;  // the caller's OpenMP threads while cut by one, else 0
};

}  // namespace groove::detail
