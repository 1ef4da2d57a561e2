// The golden trace: a short 3D run (tests/regression/make_golden.sh) stored once as
// F_T/F_N(U), S~(U) and its events (tests/regression/data/golden_h4.json), run again
// and compared within the tolerances stored with it (and the reasons for them). A
// change of the solution as small as a 1e-3 change of mu_K fails here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../app/cli_fixture.hpp"
#include "groove/runfile/run_file.hpp"

namespace {

nlohmann::json golden() {
  std::ifstream f(GROOVE_SOURCE_DIR "/tests/regression/data/golden_h4.json");
  return f ? nlohmann::json::parse(f) : nlohmann::json();
}

// Linear interpolation of (x, y) at u; x ascending.
double interp(const std::vector<double>& x, const std::vector<double>& y, double u) {
  const auto it = std::upper_bound(x.begin(), x.end(), u);
  if (it == x.begin()) return y.front();
  if (it == x.end()) return y.back();
  const std::size_t i = std::size_t(it - x.begin());
  const double w = (u - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + w * (y[i] - y[i - 1]);
}

TEST_F(Cli, GoldenTraceIsReproduced) {
  const auto g = golden();
  ASSERT_TRUE(g.contains("args")) << "tests/regression/data/golden_h4.json is missing";
  const auto& tol = g["tolerances"];
  setenv("OMP_NUM_THREADS", "1", 1);  // as the trace was made (two threads give the same digits)
  const Result r = run(g["args"].get<std::string>() + " --out g.h5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);

  const auto& ev = g["events"];
  ASSERT_EQ(j["events"].size(), ev.size()) << j["stop_reason"];
  std::vector<double> event_U;
  for (std::size_t i = 0; i < ev.size(); ++i) {
    const auto &a = j["events"][i], &b = ev[i];
    const double U = b["U"].get<double>(), mu = b["mu_peak"].get<double>();
    event_U.push_back(U);
    EXPECT_NEAR(a["U"].get<double>(), U, tol["event_U"].get<double>() * U) << "event " << i;
    EXPECT_NEAR(a["mu_peak"].get<double>(), mu, tol["mu_peak"].get<double>() * mu) << "event " << i;
    EXPECT_NEAR(a["S_c"].get<double>(), b["S_c"].get<double>(), tol["S_c"].get<double>()) << "event " << i;
  }

  const std::string f = (dir_ / "g.h5").string();
  const auto U = groove::readDataset(f, "/timeseries/U"), F = groove::readDataset(f, "/timeseries/FT_FN"),
             S = groove::readDataset(f, "/timeseries/S_tilde");
  const auto grid = g["U"].get<std::vector<double>>(), F0 = g["FT_FN"].get<std::vector<double>>(),
             S0 = g["S_tilde"].get<std::vector<double>>();
  ASSERT_GE(U.back(), grid.back() * (1 - tol["event_U"].get<double>()));
  const double window = tol["event_window"].get<double>();
  double dF = 0, dS = 0;
  int n = 0;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (std::any_of(event_U.begin(), event_U.end(), [&](double e) { return std::abs(grid[i] - e) < window; }))
      continue;  // in a drop a shift of U makes any pointwise difference large
    dF = std::max(dF, std::abs(interp(U, F, grid[i]) - F0[i]));
    dS += std::abs(interp(U, S, grid[i]) - S0[i]);
    ++n;
  }
  ASSERT_GT(n, int(grid.size()) / 2);
  EXPECT_LE(dF, tol["FT_FN"].get<double>()) << "largest |F_T/F_N - golden| away from the events";
  EXPECT_LE(dS / n, tol["S_tilde_mean"].get<double>()) << "mean |S~ - golden| away from the events";
  std::printf("golden trace: max |dF_T/F_N| %.2e, mean |dS~| %.2e over %d points\n", dF, dS / n, n);
}

}  // namespace
