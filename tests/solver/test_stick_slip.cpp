// StickSlipAnalysis on synthetic traces whose events are known by construction.
#include <gtest/gtest.h>

#include <vector>

#include "groove/core/parameter.hpp"
#include "groove/core/stick_slip.hpp"

using namespace groove;

namespace {
StickSlipOptions opts() {
  StickSlipOptions o;
  o.v_rapid = 1.0;
  return o;
}
// One cycle: quasi-static growth to S_slow, BRPs peaking at `brp` (each falls
// back by 0.2, with a landing impulse of F_T/F_N `impulse` while rapid), the
// quasi-static F_T/F_N peak `mu`, a runaway to 1, then re-stick.
void cycle(StickSlipAnalysis& a, double& t, double mu, double S_slow,
           const std::vector<double>& brp, double impulse = 0) {
  auto add = [&](double F, double S, double v) { a.add({t, t, F, S, v}), t += 1; };
  for (int i = 0; i <= 10; ++i) add(0.1 + 0.01 * i, S_slow * i / 10, 0.5);
  double S = S_slow;
  for (double p : brp) {
    add(mu - 0.01, p, 5.0);
    add(impulse, p, 5.0);
    add(mu - 0.02, p - 0.2, 5.0);
    add(mu - 0.015, S = p - 0.1, 0.5);  // slow again
  }
  add(mu, S, 0.5);
  add(mu - 0.01, 0.9, 5.0);
  add(mu - 0.05, 1.0, 5.0);
  add(0.12, 1.0, 5.0);
  add(0.1, 0.0, 0.1);  // re-stuck: closes the cycle
}
}  // namespace

TEST(StickSlipAnalysis, FindsEventsPeaksAndSc) {
  StickSlipAnalysis a(opts());
  double t = 0;
  cycle(a, t, 0.30, 0.4, {});
  ASSERT_EQ(a.cycles(), 1);
  EXPECT_DOUBLE_EQ(a.events()[0].mu_peak, 0.30);
  EXPECT_DOUBLE_EQ(a.events()[0].S_onset, 0.4);  // no BRP: the slow onset
  EXPECT_DOUBLE_EQ(a.events()[0].S_c, 0.4);
  EXPECT_EQ(a.events()[0].brp_count, 0);
  cycle(a, t, 0.25, 0.3, {0.5, 0.62, 0.58});
  ASSERT_EQ(a.cycles(), 2);
  EXPECT_DOUBLE_EQ(a.events()[1].mu_peak, 0.25);
  EXPECT_EQ(a.events()[1].brp_count, 3);
  EXPECT_DOUBLE_EQ(a.events()[1].S_brp_max, 0.62);
  EXPECT_DOUBLE_EQ(a.events()[1].S_c, 0.62);  // the largest BRP extent
  EXPECT_FALSE(a.periodic());
}

TEST(StickSlipAnalysis, PeakIgnoresImpulsesOfRapidPrecursors) {
  StickSlipAnalysis a(opts());
  double t = 0;
  cycle(a, t, 0.30, 0.4, {0.6, 0.7}, 0.45);  // impulses above the peak, while rapid
  ASSERT_EQ(a.cycles(), 1);
  EXPECT_DOUBLE_EQ(a.events()[0].mu_peak, 0.30);
  EXPECT_EQ(a.events()[0].brp_count, 2);
  // A cycle with no slow sample before its onset falls back to its largest value.
  StickSlipAnalysis b(opts());
  for (double F : {0.2, 0.33, 0.25}) b.add({t, t, F, 0.6, 5.0}), t += 1;
  b.add({t, t, 0.2, 1.0, 5.0}), t += 1;
  b.add({t, t, 0.1, 0.0, 5.0}), t += 1;
  ASSERT_EQ(b.cycles(), 1);
  EXPECT_DOUBLE_EQ(b.events()[0].mu_peak, 0.33);
}

TEST(StickSlipAnalysis, TheFallOfTheLastSlipIsNoPrecursorPeak) {
  // The cycle starts when the bulk slip's S~ falls below rearm_level (0.5) and
  // S~ goes on falling: that fall is no BRP. With no BRP, S_c is the slow onset.
  StickSlipAnalysis a(opts());
  double t = 0;
  auto add = [&](double F, double S, double v) { a.add({t, t, F, S, v}), t += 1; };
  cycle(a, t, 0.30, 0.4, {});
  add(0.1, 0.2, 0.5);  // the surface stuck (cycle 1 ends just before)
  for (double S : {0.4, 0.8, 1.0}) add(0.2, S, 5.0);  // the next bulk slip...
  for (double S : {0.9, 0.7, 0.495, 0.47, 0.4, 0.3, 0.1, 0.0}) add(0.1, S, 0.5);  // ...re-sticks gradually
  for (int i = 0; i <= 10; ++i) add(0.1 + 0.01 * i, 0.03 * i, 0.5);  // quasi-static to 0.3
  add(0.2, 0.9, 5.0);
  add(0.15, 1.0, 5.0);
  add(0.1, 0.0, 0.1);
  ASSERT_EQ(a.cycles(), 3);
  EXPECT_EQ(a.events()[2].brp_count, 0);
  EXPECT_DOUBLE_EQ(a.events()[2].S_c, 0.3);
}

TEST(StickSlipAnalysis, PeriodicRegimeAndItsMeans) {
  StickSlipAnalysis a(opts());
  double t = 0;
  cycle(a, t, 0.35, 0.5, {});  // first cycle differs
  cycle(a, t, 0.280, 0.3, {0.6});
  cycle(a, t, 0.2805, 0.3, {0.6});
  EXPECT_FALSE(a.periodic());  // 0.35 still among the last three
  cycle(a, t, 0.2795, 0.3, {0.63});
  EXPECT_TRUE(a.periodic());
  EXPECT_NEAR(*a.muM(), 0.28, 1e-12);
  EXPECT_NEAR(*a.Sc(), 0.61, 1e-12);
  EXPECT_NEAR(*a.periodicSpread(), 0.001 / 0.28, 1e-12);
}

TEST(StickSlipAnalysis, NoEventMeansNoMuM) {
  StickSlipAnalysis a(opts());
  for (int i = 0; i < 100; ++i) a.add({double(i), double(i), 0.2, 0.5, 0.1});
  EXPECT_EQ(a.cycles(), 0);
  EXPECT_FALSE(a.muM().has_value());
  EXPECT_FALSE(a.inBulkSlip());
}

TEST(StickSlipAnalysis, OptionsAreValidated) {
  StickSlipOptions o;  // v_rapid unset
  EXPECT_THROW(StickSlipAnalysis{o}, ParameterError);
  o.v_rapid = 1;
  o.periodic_cycles = 1;
  EXPECT_THROW(StickSlipAnalysis{o}, ParameterError);
}

TEST(StopRules, SteadySlidingStopsABulkSlipThatNeverReSticks) {
  StickSlipOptions o;
  o.v_rapid = 1;
  StickSlipAnalysis a(o);
  StopRules r;
  r.steady_slide_U = 0.05;
  Sample s;
  for (int i = 0; i <= 100; ++i) {  // precursor to S~ = 1 at U = 0.1, then sliding on
    s.U = 0.001 * i;
    s.S_tilde = std::min(1.0, s.U / 0.1);
    s.FT_FN = 0.3;
    a.add(s);
  }
  EXPECT_TRUE(a.inBulkSlip());
  EXPECT_EQ(stopReason(r, a, s), "");
  s.U = 0.149;
  a.add(s);
  EXPECT_EQ(stopReason(r, a, s), "");
  s.U = 0.151;
  a.add(s);
  EXPECT_NE(stopReason(r, a, s).find("steady sliding"), std::string::npos);
  r.steady_slide_U = 0;  // off
  EXPECT_EQ(stopReason(r, a, s), "");
}
