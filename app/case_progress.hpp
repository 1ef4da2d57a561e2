#pragma once
// CaseProgress: what a job of several concurrent FEM runs (a sweep, a round of
// optimize --verify) shows while it works: one line per running case with its plate
// displacement U/L, its bulk slips and an ETA, every `interval` (a minute in a log,
// ten seconds on a terminal), and a line when a case starts and ends. Each case
// reaches it through its own observer, which also carries the stop request: the
// process's SIGINT / SIGTERM, or a cancel of that case alone.
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "groove/solver/run.hpp"

namespace groove::app {

class CaseProgress {
 public:
  /// quiet: nothing is printed (the observers still carry the stop requests).
  CaseProgress(std::string job, bool quiet);

  class Observer : public RunObserver {
   public:
    Observer(CaseProgress& owner, std::string label) : owner_(owner), label_(std::move(label)) {}
    void start(int mesh, const RunSpec& spec) override;
    /// With -v: the case's stage lines (mesh, relaxation, integrator, memory plan).
    void message(int mesh, const std::string& line) override;
    void warning(int mesh, const std::string& line) override;
    void progress(int mesh, const Sample& s, const StickSlipAnalysis& a, long steps) override;
    bool stopRequested() const override;
    /// Stops this case alone at its next checkpoint boundary (its checkpoint is kept).
    void cancel() { cancelled_ = true; }
    bool cancelled() const { return cancelled_; }

   private:
    CaseProgress& owner_;
    std::string label_;
    std::atomic<bool> cancelled_{false};
  };

  /// The observer of a case (label: how the lines name it); lives as long as this.
  Observer& observer(const std::string& label);
  /// A line of the job's own (case started, finished), printed unless quiet.
  void say(const std::string& line);
  /// The case's lines stop (it finished, was cached or failed).
  void finish(const std::string& label);

 private:
  struct Lane {
    double L = 1, u_max = 0;
    int cycles_bound = 0;
    double U = 0, U_first = -1;
    int cycles = 0;
    int cycles_seen = -1;  // at the first progress (a resumed case has some already)
    int cycles_mark = -1;  // at the first bulk slip of this process, at t_mark seconds
    double t_mark = 0;
    std::chrono::steady_clock::time_point start;
  };
  std::string line(const std::string& label, const Lane& lane, std::chrono::steady_clock::time_point now) const;
  void maybePrint();

  std::string job_;
  bool quiet_, tty_;
  std::chrono::seconds interval_;
  std::chrono::steady_clock::time_point last_print_;
  std::mutex mutex_;
  std::map<std::string, Lane> running_;
  std::map<std::string, std::unique_ptr<Observer>> observers_;
};

}  // namespace groove::app
