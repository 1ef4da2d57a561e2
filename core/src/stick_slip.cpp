#include "groove/core/stick_slip.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>

#include "groove/core/parameter.hpp"
#include "groove/core/state_archive.hpp"

namespace groove {

void StickSlipOptions::validate() const {
  require("full-slip-tol", full_slip_tol, halfOpen(0.0, 0.5));
  require("rearm-level", rearm_level, openInterval(0.0, 1.0));
  require("peak-drop", peak_drop, openInterval(0.0, 1.0));
  require("v-rapid", v_rapid, positive());
  require("periodic-cycles", periodic_cycles >= 2,
          "must be an integer >= 2 (got " + std::to_string(periodic_cycles) + ")");
  require("periodic-tol", periodic_tol, positive());
}

StickSlipAnalysis::StickSlipAnalysis(StickSlipOptions opt) : opt_(opt) {
  opt_.validate();
  current_.mu_peak = -INFINITY;
}

bool StickSlipAnalysis::add(const Sample& s) {
  const bool full = s.S_tilde >= 1.0 - opt_.full_slip_tol;
  // The peak before the bulk slip (up to its onset sample), over the quasi-static
  // samples (v_max <= v_rapid). Contact nodes landing on the substrate give the
  // plate short impulses whose F_T/F_N grows as the step shrinks: inside a bulk
  // slip (3.66 at tol = 1e-5, dt = 1.5e-8) and in rapid precursors that arrest
  // (0.39 > mu_S, measured: n_x = 4, P_ext = 0.006, where the quasi-static peaks
  // are 0.220-0.222). On the smooth loading curve the filter moves the peak by
  // < 5e-5 (relative; every flat-block benchmark run). A cycle without a slow
  // sample falls back to the maximum over all of its samples.
  if (!in_slip_) {
    if (s.FT_FN > peak_any_) peak_any_ = s.FT_FN, U_peak_any_ = s.U;
    if (s.v_max <= opt_.v_rapid && s.FT_FN > current_.mu_peak) {
      current_.mu_peak = s.FT_FN;
      current_.U_peak = s.U;
    }
    if (full) {  // onset of a bulk slip
      in_slip_ = true;
      if (current_.mu_peak == -INFINITY) current_.mu_peak = peak_any_, current_.U_peak = U_peak_any_;
      current_.t_onset = s.t;
      current_.U = s.U;
      current_.S_onset = last_slow_S_;
      current_.S_brp_max = max_peak_;
      current_.S_c = std::max(max_peak_, last_slow_S_);
      return false;
    }
    // BRP peaks, with hysteresis peak_drop on both sides: a rise of peak_drop
    // above the last trough arms a peak, a drop of peak_drop below its maximum
    // closes it. A falling S~ alone is no peak: the cycle starts while the
    // last bulk slip's S~ is still falling through rearm_level, and counting
    // that fall made every cycle's S_c at least about rearm_level.
    if (seeking_peak_) {
      if (s.S_tilde > run_max_S_) {
        run_max_S_ = s.S_tilde;
      } else if (s.S_tilde < run_max_S_ - opt_.peak_drop) {
        max_peak_ = std::max(max_peak_, run_max_S_);
        ++current_.brp_count;
        seeking_peak_ = false;
        run_min_S_ = s.S_tilde;
      }
    } else if (s.S_tilde < run_min_S_) {
      run_min_S_ = s.S_tilde;
    } else if (s.S_tilde > run_min_S_ + opt_.peak_drop) {
      seeking_peak_ = true;
      run_max_S_ = s.S_tilde;
    }
    if (s.v_max <= opt_.v_rapid) last_slow_S_ = s.S_tilde;
    return false;
  }

  if (s.S_tilde < opt_.rearm_level) {  // the surface has re-stuck: cycle complete
    events_.push_back(current_);
    in_slip_ = false;
    current_ = BulkSlip{};
    current_.mu_peak = s.v_max <= opt_.v_rapid ? s.FT_FN : -INFINITY;
    current_.U_peak = s.U;
    peak_any_ = s.FT_FN;
    U_peak_any_ = s.U;
    seeking_peak_ = false;
    run_min_S_ = s.S_tilde;
    max_peak_ = 0;
    last_slow_S_ = s.S_tilde;
    return true;
  }
  return false;
}

std::optional<double> StickSlipAnalysis::periodicSpread() const {
  const int n = opt_.periodic_cycles;
  if (cycles() < n) return std::nullopt;
  double lo = INFINITY, hi = -INFINITY;
  for (int i = cycles() - n; i < cycles(); ++i) {
    lo = std::min(lo, events_[i].mu_peak);
    hi = std::max(hi, events_[i].mu_peak);
  }
  return (hi - lo) / std::abs(0.5 * (hi + lo));
}

bool StickSlipAnalysis::periodic() const {
  const auto spread = periodicSpread();
  return spread && *spread <= opt_.periodic_tol;
}

std::optional<double> StickSlipAnalysis::meanOverLast(double BulkSlip::*field) const {
  if (events_.empty()) return std::nullopt;
  // Periodic: the mean over the periodic cycles. Not (yet) periodic: the mean over
  // the last periodic_cycles + 1 cycles after the first one (which starts from the
  // relaxed state); an even count averages a period-2 alternation of the peaks,
  // which the last peak alone would report as either of its two values.
  int n = periodic() ? opt_.periodic_cycles : std::min(opt_.periodic_cycles + 1, cycles() - 1);
  if (n < 1) return events_.back().*field;
  double sum = 0;
  for (int i = cycles() - n; i < cycles(); ++i) sum += events_[i].*field;
  return sum / n;
}

std::optional<double> StickSlipAnalysis::muM() const { return meanOverLast(&BulkSlip::mu_peak); }
std::optional<double> StickSlipAnalysis::Sc() const { return meanOverLast(&BulkSlip::S_c); }

std::string stopReason(const StopRules& rules, const StickSlipAnalysis& a, const Sample& s) {
  if (rules.cycles > 0 && a.cycles() >= rules.cycles)
    return "reached " + std::to_string(rules.cycles) + " bulk slips";
  if (rules.when_periodic && a.periodic()) return "periodic stick-slip";
  if (rules.u_max > 0 && s.U >= rules.u_max) return "reached u-max";
  if (rules.steady_slide_U > 0 && a.inBulkSlip() && s.U - a.slipOnsetU() >= rules.steady_slide_U)
    return "steady sliding: no re-stick after the bulk slip";
  return "";
}

}  // namespace groove

namespace groove {

namespace {
// The BulkSlip fields in a fixed order, for checkpoints.
constexpr double BulkSlip::*kSlipReals[] = {&BulkSlip::t_onset, &BulkSlip::U, &BulkSlip::mu_peak,
                                            &BulkSlip::U_peak, &BulkSlip::S_c, &BulkSlip::S_brp_max,
                                            &BulkSlip::S_onset};
std::vector<double> pack(const BulkSlip& b) {
  std::vector<double> v;
  for (auto f : kSlipReals) v.push_back(b.*f);
  v.push_back(b.brp_count);
  return v;
}
BulkSlip unpack(const double* v) {
  BulkSlip b;
  int k = 0;
  for (auto f : kSlipReals) b.*f = v[k++];
  b.brp_count = int(v[k]);
  return b;
}
constexpr std::size_t kSlipSize = std::size(kSlipReals) + 1;
}  // namespace

void StickSlipAnalysis::save(StateArchive& a) const {
  std::vector<double> ev;
  for (const auto& e : events_) {
    const auto p = pack(e);
    ev.insert(ev.end(), p.begin(), p.end());
  }
  a.put("analysis.events", ev);
  a.put("analysis.current", pack(current_));
  a.put("analysis.in_slip", (long long)in_slip_);
  a.put("analysis.run_max_S", run_max_S_);
  a.put("analysis.run_min_S", run_min_S_);
  a.put("analysis.seeking_peak", (long long)seeking_peak_);
  a.put("analysis.max_peak", max_peak_);
  a.put("analysis.last_slow_S", last_slow_S_);
  a.put("analysis.peak_any", std::vector<double>{peak_any_, U_peak_any_});
}

void StickSlipAnalysis::load(const StateArchive& a) {
  const auto& ev = a.array("analysis.events");
  const auto& cur = a.array("analysis.current");
  if (ev.size() % kSlipSize || cur.size() != kSlipSize)
    throw std::runtime_error("checkpoint: the stick-slip analysis has another layout");
  events_.clear();
  for (std::size_t i = 0; i < ev.size(); i += kSlipSize) events_.push_back(unpack(&ev[i]));
  current_ = unpack(cur.data());
  in_slip_ = a.integer("analysis.in_slip") != 0;
  run_max_S_ = a.real("analysis.run_max_S");
  if (!a.has("analysis.run_min_S"))
    throw std::runtime_error("checkpoint: the stick-slip analysis has another layout (no run_min_S)");
  run_min_S_ = a.real("analysis.run_min_S");
  seeking_peak_ = a.integer("analysis.seeking_peak") != 0;
  max_peak_ = a.real("analysis.max_peak");
  last_slow_S_ = a.real("analysis.last_slow_S");
  if (!a.has("analysis.peak_any"))
    throw std::runtime_error("checkpoint: the stick-slip analysis has another layout (no peak_any)");
  const auto& pa = a.array("analysis.peak_any");
  peak_any_ = pa.at(0);
  U_peak_any_ = pa.at(1);
}

}  // namespace groove
