// Regression tests on optimized designs: designs that `groove optimize --verify`
// found for targets between 0.18 and 0.27 at both pressures, stored with the
// FEM mu_M of their verifying run (tests/regression/designs.json, written by
// tests/regression/make_designs.sh). Each is simulated again on the same fast
// mesh; a solver change that moves an optimized design's mu_M by more than the
// stated tolerance fails here.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <nlohmann/json.hpp>

#include "../app/cli_fixture.hpp"

namespace {
nlohmann::json designs() {
  std::ifstream f(GROOVE_SOURCE_DIR "/tests/regression/designs.json");
  if (!f) return {{"designs", nlohmann::json::array()}};  // DesignsAreStored fails then
  return nlohmann::json::parse(f);
}
}  // namespace

TEST(OptimizedDesigns, DesignsAreStoredForBothPressuresAndTheTargetRange) {
  const auto all = designs();
  ASSERT_GE(all["designs"].size(), 3u) << "tests/regression/designs.json is missing or short";
  double lo = 1, hi = 0;
  std::set<double> pressures;
  for (const auto& d : all["designs"]) {
    lo = std::min(lo, d["target"].get<double>());
    hi = std::max(hi, d["target"].get<double>());
    pressures.insert(d["pext"].get<double>());
  }
  EXPECT_GE(lo, 0.18);
  EXPECT_LE(hi, 0.27);
  EXPECT_EQ(pressures.size(), 2u);
}

class OptimizedDesign : public Cli, public ::testing::WithParamInterface<int> {};

TEST_P(OptimizedDesign, FemMuMIsWhereItWasWhenOptimized) {
  const auto all = designs();
  const auto& d = all["designs"][GetParam()];
  const double tol = d["tolerance"].get<double>();
  char args[512];
  std::snprintf(args, sizeof args,
                "simulate --pext %.17g --nx %d --phi %.17g --depth %.17g --dx %.17g --cycles %d "
                "--out r.h5 --json",
                d["pext"].get<double>(), d["nx"].get<int>(), d["phi"].get<double>(),
                d["depth"].get<double>(), all["dx"].get<double>(), all["cycles"].get<int>());
  // One thread, as the designs were verified (tests/regression/make_designs.sh).
  setenv("OMP_NUM_THREADS", "1", 1);
  setenv("OPENBLAS_NUM_THREADS", "1", 1);
  const Result r = run(args);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_FALSE(j["mu_M"].is_null()) << "no bulk slip";
  const double mu = j["mu_M"].get<double>(), stored = d["mu_M_fem"].get<double>();
  EXPECT_NEAR(mu, stored, tol * stored) << "target " << d["target"] << " at P_ext " << d["pext"];
  // And the design still meets the target it was optimized for, within the
  // verification tolerance it was accepted with.
  EXPECT_NEAR(mu, d["target"].get<double>(), all["verify_tol"].get<double>() + tol * stored);
}

INSTANTIATE_TEST_SUITE_P(Designs, OptimizedDesign,
                         ::testing::Range(0, int(designs()["designs"].size())));
