#pragma once
// StickSlipAnalysis: turns the stream of observed samples (U, F_T/F_N, S~, v_max)
// into bulk slips, mu_M per cycle, the periodic regime and S_c (DESIGN.md
// section 1). It knows nothing of the model that produced the samples: the 1D
// reduced model and the 3D FEM feed it the same way.
//
// Definitions (documented in docs/numerics.md as well):
// * A bulk slip starts when S~ reaches 1 (within `full_slip_tol`) and ends when
//   S~ falls back below `rearm_level` (the surface has re-stuck).
// * A cycle is the window from the end of the previous bulk slip (or the start
//   of the run) to the end of this one; mu_peak is the maximum of F_T/F_N in it
//   up to the onset of the bulk slip over the quasi-static samples (v_max <=
//   v_rapid): not the impulses of landing contact nodes in the slip itself or in
//   rapid precursors.
// * A bounded rapid precursor (BRP) peak is a local maximum of S~ below 1 that
//   rises at least `peak_drop` above the trough before it and drops at least
//   `peak_drop` after it. S_onset is S~ at the last sample
//   before the bulk slip at which the precursor was still slow (v_max <= v_rapid).
//   S_c of a cycle is the largest of its BRP peaks and S_onset: the largest
//   extent the precursor reached and survived (the paper takes "the maximum
//   value of S~ in the sequence of the BRP"; the BRPs grow towards the bulk
//   slip, so that is also the last large peak, and the maximum is robust to the
//   small wiggles a discrete slip front makes on the way down).
// * The run is periodic once the last `periodic_cycles` peaks agree within
//   `periodic_tol` (relative); mu_M and S_c are then the means over those cycles.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace groove {

class StateArchive;

struct Sample {
  double t = 0, U = 0, FT_FN = 0, S_tilde = 0, v_max = 0;
};

struct BulkSlip {
  double t_onset = 0;   ///< time at which S~ reached 1
  double U = 0;         ///< plate displacement at the onset
  double mu_peak = 0;   ///< max F_T/F_N of the cycle
  double U_peak = 0;    ///< U at that maximum
  double S_c = 0;       ///< max(BRP peaks, S_onset)
  double S_brp_max = 0; ///< largest BRP peak (0 without BRPs)
  double S_onset = 0;   ///< S~ at the last slow sample before the onset
  int brp_count = 0;    ///< BRP peaks in the cycle
};

struct StickSlipOptions {
  double full_slip_tol = 1e-9;
  double rearm_level = 0.5;
  double peak_drop = 0.02;
  double v_rapid = 0;  ///< must be set: a few V is a good choice
  int periodic_cycles = 3;
  double periodic_tol = 5e-3;
  void validate() const;
};

class StickSlipAnalysis {
 public:
  explicit StickSlipAnalysis(StickSlipOptions opt);

  /// Feeds one accepted sample; returns true when it completed a bulk slip.
  bool add(const Sample& s);

  const std::vector<BulkSlip>& events() const { return events_; }
  int cycles() const { return static_cast<int>(events_.size()); }
  bool inBulkSlip() const { return in_slip_; }
  /// U at which the bulk slip under way started (meaningful while inBulkSlip()).
  double slipOnsetU() const { return current_.U; }
  /// True once the last periodic_cycles peaks agree within periodic_tol.
  bool periodic() const;
  /// Periodic value (mean over the periodic cycles), else the mean over the last
  /// periodic_cycles + 1 cycles after the first (the last peak while there is only
  /// one); empty before the first bulk slip.
  std::optional<double> muM() const;
  std::optional<double> Sc() const;
  /// Largest relative spread of mu_peak over the last periodic_cycles cycles.
  std::optional<double> periodicSpread() const;
  const StickSlipOptions& options() const { return opt_; }
  void save(StateArchive& a) const;  ///< for checkpoints
  void load(const StateArchive& a);

 private:
  std::optional<double> meanOverLast(double BulkSlip::*field) const;

  StickSlipOptions opt_;
  std::vector<BulkSlip> events_;
  bool in_slip_ = false;
  BulkSlip current_;      // the cycle being accumulated
  bool seeking_peak_ = false;  // BRP detection: rising (max of the peak) or falling (trough)
  double run_max_S_ = 0, run_min_S_ = 0;
  double max_peak_ = 0;
  double last_slow_S_ = 0;
  double peak_any_ = -INFINITY, U_peak_any_ = 0;  // the cycle's max over every sample
};

/// The stop rules every stick-slip run shares: a number of bulk slips, the
/// periodic regime, a largest plate displacement, and steady sliding: a bulk
/// slip that has not re-stuck after the plate moved steady_slide_U (the law's
/// weakening is then too weak for stick-slip; 0 or false: not used).
struct StopRules {
  int cycles = 0;
  bool when_periodic = false;
  double u_max = 0;
  double steady_slide_U = 0;
};
/// The reason to stop after sample s, or an empty string to go on.
std::string stopReason(const StopRules& rules, const StickSlipAnalysis& a, const Sample& s);

}  // namespace groove
