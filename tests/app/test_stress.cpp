// The fast subset of the stability stress matrix (studies/stress/run.sh has the
// whole one): parameters at the edges of their ranges on a coarse mesh. Each run
// must keep a finite state and close its energy balance within 1%; a run that fails
// must say what, where and at which step, and still leave a valid run file.
#include <cmath>

#include "cli_fixture.hpp"
#include "groove/runfile/run_file.hpp"

namespace {

const std::string kBase = "simulate --nx 1 --phi 0.5 --dx 0.25 --cycles 2 --u-max 0.12";

struct Stress {
  const char* name;
  const char* args;
};

const Stress kCases[] = {
    {"high_pressure", "--pext 0.05 --depth 0.5"},
    {"weak_weakening", "--mu-s 0.11 --depth 0.5"},
    {"strong_weakening", "--mu-s 0.7 --depth 0.5"},
    {"low_viscosity", "--eta1 0.1 --eta2 0.1 --depth 0.5"},
    {"nearly_incompressible", "--nu 0.49 --depth 0.5"},
    {"deep_grooves", "--depth 0.9"},
    {"loose_tolerance", "--tol 0.1 --depth 0.5"},
};

class StressRun : public Cli, public ::testing::WithParamInterface<Stress> {};

double attr(const fs::path& f, const char* name) {
  const auto a = groove::readAttribute(f.string(), "/summary", name);
  return std::holds_alternative<double>(a) ? std::get<double>(a) : double(std::get<long long>(a));
}

}  // namespace

TEST_P(StressRun, StaysFiniteAndConservesEnergy) {
  const Result r = run(kBase + " " + GetParam().args + " --out run.h5");
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path f = dir_ / "run.h5";
  groove::checkRunFile(f.string(), "run");
  for (const char* d : {"/timeseries/FT_FN", "/timeseries/S_tilde", "/timeseries/v_max"})
    for (double x : groove::readDataset(f.string(), d)) ASSERT_TRUE(std::isfinite(x)) << d;
  // The balance closes within 1% (measured: at most 4.4e-4, the loose tolerance's case);
  // a run that misses it is a failure here, whatever it printed (a run that misses it
  // must say so: ABrokenEnergyBalanceIsDiagnosed).
  EXPECT_LT(attr(f, "energy_residual"), 0.01);
  EXPECT_EQ(std::get<std::string>(groove::readAttribute(f.string(), "/summary", "energy_warning")), "");
  EXPECT_EQ(r.err.find("energy balance"), std::string::npos) << r.err;
  const std::string why = std::get<std::string>(groove::readAttribute(f.string(), "/summary", "stop_reason"));
  // Either bulk slips with a finite mu_M, or steady sliding (no stick-slip to measure).
  if (why.find("steady sliding") == std::string::npos) {
    EXPECT_GE(attr(f, "cycles"), 1) << why;
    EXPECT_TRUE(std::isfinite(attr(f, "mu_M"))) << why;
  }
}

INSTANTIATE_TEST_SUITE_P(Edges, StressRun, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.name); });

TEST_F(Cli, AFailingRunSaysWhatWhereAndWhenAndKeepsItsRunFile) {
  // No step of 0.5 resolves a bulk slip: the controller rejects below dt-min.
  const Result r = run(kBase + " --depth 0.5 --dt-initial 1 --dt-min 0.5 --out run.h5");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("dt-min"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at step"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("of node"), std::string::npos) << r.err;
  const fs::path f = dir_ / "run.h5";
  groove::checkRunFile(f.string(), "run");
  const std::string why = std::get<std::string>(groove::readAttribute(f.string(), "/summary", "stop_reason"));
  EXPECT_NE(why.find("dt-min"), std::string::npos) << why;
}

TEST_F(Cli, MuMIsStableUnderTheTolerance) {
  // The flat block at H/4: the default tolerance against one 10x tighter.
  const std::string flat = "simulate --phi 0 --dx 0.25 --cycles 4 --u-max 0.12 --json";
  const Result a = run(flat + " --out a.h5"), b = run(flat + " --tol 1e-4 --out b.h5");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const double ma = attr(dir_ / "a.h5", "mu_M"), mb = attr(dir_ / "b.h5", "mu_M");
  EXPECT_LT(std::abs(ma - mb), 5e-3 * mb) << ma << " vs " << mb;
}

TEST_F(Cli, ABrokenEnergyBalanceIsDiagnosed) {
  // A Newton stopped at 50% of the velocities and a loose error control: the
  // balance misses by several percent, and the run must say so (stderr and run file).
  // (At 10% it missed by 7.7% until the chord LU was refreshed by cost; then by 0.09%.)
  const Result r = run(kBase + " --depth 0.5 --newton-tol 0.5 --tol 0.5 --out run.h5");
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path f = dir_ / "run.h5";
  ASSERT_GT(attr(f, "energy_residual"), 0.01) << "the sloppy run closed its balance: pick a sloppier one";
  const std::string warning =
      std::get<std::string>(groove::readAttribute(f.string(), "/summary", "energy_warning"));
  EXPECT_NE(warning.find("exceeds 0.01"), std::string::npos) << warning;
  EXPECT_NE(r.err.find("energy balance"), std::string::npos) << r.err;
}

TEST_F(Cli, AThrashingFactorCacheIsReported) {
  // One cached factor for a run that visits many step sizes: refactorized nearly every
  // step; the run must say so and name the option. The default cache does not warn.
  const Result small = run("simulate --phi 0 --dx 0.25 --max-steps 400 --cache 1");
  ASSERT_EQ(small.status, 0) << small.err;
  EXPECT_NE(small.err.find("--cache 1"), std::string::npos) << small.err;
  const Result normal = run("simulate --phi 0 --dx 0.25 --cycles 2");
  ASSERT_EQ(normal.status, 0) << normal.err;
  EXPECT_EQ(normal.err.find("factor cache"), std::string::npos) << normal.err;
}
