// groove optimize as a user meets it: the reduced-model design JSON with the
// contract's keys, and bad input refused with exit status 2 and nothing written.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_fixture.hpp"

TEST_F(Cli, OptimizeWritesTheDesignJsonOfTheContract) {
  const Result r = run("optimize --target-mu 0.24 --pext 0.003 --out d.json --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp((dir_ / "d.json").string()));
  for (const char* k : {"nx", "phi", "groove_width", "depth", "kappa"})
    EXPECT_TRUE(j["design"].contains(k)) << k;
  EXPECT_NEAR(j["mu_M_reduced"].get<double>(), 0.24, 1e-6);
  EXPECT_TRUE(j["mu_M_fem"].is_null());  // no --verify
  EXPECT_TRUE(j["mu_M_fem_error"].is_null());
  EXPECT_EQ(j["evaluations"].get<int>(), 0);
  EXPECT_EQ(nlohmann::json::parse(r.out), j);
}

TEST_F(Cli, OptimizeReadsAlphaFromACalibration) {
  write("alpha.json", R"({"alpha": 0.3, "ci95": [0.28, 0.32]})");
  const Result r = run("optimize --target-mu 0.24 --calibration alpha.json --out d.json --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(r.out)["alpha"].get<double>(), 0.3);
}

struct BadOpt {
  std::string args, names;
};
class BadOptimize : public Cli, public ::testing::WithParamInterface<BadOpt> {};

TEST_P(BadOptimize, ExitsWithStatus2NamingTheParameterAndWritesNothing) {
  write("alpha.json", R"({"alpha": 0.3})");
  write("broken.json", "{not json");
  const Result r = run(GetParam().args + " --out d.json");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().names), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "d.json"));
}

INSTANTIATE_TEST_SUITE_P(
    Optimize, BadOptimize,
    ::testing::Values(BadOpt{"optimize --target-mu 0.05", "<= target-mu <="},  // unreachable: range
                      BadOpt{"optimize --target-mu 0.5", "target-mu"},
                      BadOpt{"optimize --objective cheapest", "objective"},
                      BadOpt{"optimize --alpha 0.3 --calibration alpha.json", "calibration"},
                      BadOpt{"optimize --calibration broken.json", "calibration"},
                      BadOpt{"optimize --calibration missing.json", "calibration"},
                      BadOpt{"optimize --max-depth 2", "max-depth"},
                      BadOpt{"optimize --nx-min 3 --nx-max 2", "nx-max"},
                      BadOpt{"optimize --alpha 0", "alpha"},
                      BadOpt{"optimize --verify --min-pillar 0.1", "min-pillar"},
                      BadOpt{"optimize --verify --dx 0", "dx"}),
    [](const auto& info) { return "case" + std::to_string(info.index); });
