#include "case_progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "log.hpp"
#include "stop_signals.hpp"

namespace groove::app {

namespace {
double seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }
}  // namespace

CaseProgress::CaseProgress(std::string job, bool quiet)
    : job_(std::move(job)), quiet_(quiet || quietLog()), tty_(isatty(STDERR_FILENO) != 0),
      interval_(tty_ || verboseLog() ? 10 : 60), last_print_(std::chrono::steady_clock::now()) {}

CaseProgress::Observer& CaseProgress::observer(const std::string& label) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto& o = observers_[label];
  if (!o) o = std::make_unique<Observer>(*this, label);
  return *o;
}

void CaseProgress::say(const std::string& text) {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  logLine("%s: %s", job_.c_str(), text.c_str());
}

void CaseProgress::finish(const std::string& label) {
  std::lock_guard<std::mutex> lock(mutex_);
  running_.erase(label);
}

std::string CaseProgress::line(const std::string& label, const Lane& l,
                               std::chrono::steady_clock::time_point now) const {
  const double el = seconds(now - l.start);
  // ETA from the bound that comes first: the bulk slips still to go at the rate of
  // those after the first, or the plate displacement still to go at its rate.
  double eta = INFINITY;
  if (l.cycles_bound > 0 && l.cycles_mark >= 0 && l.cycles > l.cycles_mark)
    eta = (el - l.t_mark) / (l.cycles - l.cycles_mark) * (l.cycles_bound - l.cycles);
  if (l.u_max > 0 && l.U_first >= 0 && l.U > l.U_first)
    eta = std::min(eta, el * (l.u_max - l.U) / (l.U - l.U_first));
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: %s U/L %.3e, bulk slips %d", job_.c_str(), label.c_str(), l.U / l.L,
                l.cycles);
  std::string text = buf;
  if (l.cycles_bound > 0) text += " of at most " + std::to_string(l.cycles_bound);
  std::snprintf(buf, sizeof buf, ", %.0f s, ETA ", el);
  text += buf;
  text += std::isfinite(eta) ? std::to_string(long(std::max(eta, 0.0))) + " s" : std::string("-");
  return text;
}

void CaseProgress::maybePrint() {  // under mutex_
  const auto now = std::chrono::steady_clock::now();
  if (quiet_ || now - last_print_ < interval_) return;
  last_print_ = now;
  for (const auto& [label, lane] : running_) logLine("%s", line(label, lane, now).c_str());
}

void CaseProgress::Observer::start(int mesh, const RunSpec& spec) {
  std::lock_guard<std::mutex> lock(owner_.mutex_);
  Lane& l = owner_.running_[mesh == 0 ? label_ : label_ + " (error mesh)"];
  l.L = spec.design.L;
  l.u_max = spec.sim.u_max;
  l.cycles_bound = spec.sim.cycles;
  l.start = std::chrono::steady_clock::now();
}

void CaseProgress::Observer::message(int mesh, const std::string& text) {
  if (owner_.quiet_ || !verboseLog()) return;
  std::lock_guard<std::mutex> lock(owner_.mutex_);
  logDetail("%s: %s%s: %s", owner_.job_.c_str(), label_.c_str(), mesh == 0 ? "" : " (error mesh)", text.c_str());
}

void CaseProgress::Observer::warning(int, const std::string& text) {
  std::lock_guard<std::mutex> lock(owner_.mutex_);
  logLine("%s: warning: %s: %s", owner_.job_.c_str(), label_.c_str(), text.c_str());
}

void CaseProgress::Observer::progress(int mesh, const Sample& s, const StickSlipAnalysis& a, long) {
  std::lock_guard<std::mutex> lock(owner_.mutex_);
  auto it = owner_.running_.find(mesh == 0 ? label_ : label_ + " (error mesh)");
  if (it == owner_.running_.end()) return;
  Lane& l = it->second;
  if (l.U_first < 0) {  // a resumed case starts late
    l.U_first = s.U;
    l.cycles_seen = a.cycles();
  }
  l.U = s.U;
  if (l.cycles_mark < 0 && a.cycles() > l.cycles_seen) {
    l.cycles_mark = a.cycles();
    l.t_mark = seconds(std::chrono::steady_clock::now() - l.start);
  }
  l.cycles = a.cycles();
  owner_.maybePrint();
}

bool CaseProgress::Observer::stopRequested() const { return cancelled_ || StopSignals::received() != 0; }

}  // namespace groove::app
