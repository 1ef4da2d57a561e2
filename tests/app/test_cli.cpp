// The `groove` command as a user meets it: JSON output, config files with flags
// overriding them, and bad input refused with exit status 2, a message naming
// the parameter, and no file created.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "groove/runfile/run_file.hpp"

namespace fs = std::filesystem;

#include "cli_fixture.hpp"

TEST_F(Cli, VersionAndHelpListUnitsAndDefaults) {
  const Result v = run("--version");
  EXPECT_EQ(v.status, 0);
  EXPECT_NE(v.out.find("groove "), std::string::npos);
  const Result h = run("theory --help");
  EXPECT_EQ(h.status, 0);
  for (const char* s : {"--pext", "[pressure]", "0.003", "--nu", "0.34", "--config", "--json"})
    EXPECT_NE(h.out.find(s), std::string::npos) << s;
}

TEST_F(Cli, TheoryJsonMatchesTheClosedForm) {
  const Result r = run("theory --pext 0.003 --phi 0 --depth 0.5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["S_c_star"].get<double>(), 0.651551, 1e-6);
  EXPECT_NEAR(j["mu_M"].get<double>(), 0.282434, 1e-6);
  EXPECT_EQ(j["kappa"].get<double>(), 0.0);
  EXPECT_EQ(files(), 0u);
}

TEST_F(Cli, TargetMuIsInvertedToKappa) {
  auto r = run("theory --target-mu 0.22 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double kappa = j["target"]["kappa"].get<double>();
  // the design it proposes gives the target back through the forward closed form
  r = run("theory --phi " + std::to_string(kappa) + " --depth 1 --json");
  EXPECT_NEAR(nlohmann::json::parse(r.out)["mu_M"].get<double>(), 0.22, 1e-6);
}

TEST_F(Cli, ConfigFileWithFlagsOverridingIt) {
  write("c.toml", "pext = 0.006\n[design]\nphi = 0.5\ndepth = 0.1\n[reduced]\nalpha = 0.2\n");
  auto j = nlohmann::json::parse(run("theory --config c.toml --json").out);
  EXPECT_NEAR(j["kappa"].get<double>(), 0.25, 1e-15);  // phi d / (alpha H)
  j = nlohmann::json::parse(run("theory --config c.toml --depth 0.5 --json").out);
  EXPECT_NEAR(j["kappa"].get<double>(), 0.5, 1e-15);
  // groove-width instead of phi: l_g = phi W / nx
  j = nlohmann::json::parse(run("theory --groove-width 0.1 --nx 3 --depth 0.5 --json").out);
  EXPECT_NEAR(j["kappa"].get<double>(), 0.3, 1e-12);
}

TEST_F(Cli, DefaultMeshIsGradedH12OrTwoCellsPerPillar) {
  auto mesh = [&](const std::string& args) {
    const auto r = run("simulate --check " + args);
    EXPECT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    return std::array<double, 3>{j["dx"].get<double>(), j["grading"].get<double>(), j["dx_max"].get<double>()};
  };
  EXPECT_EQ(mesh("--phi 0"), (std::array<double, 3>{1.0 / 12, 1.2, 0.25}));
  // n_x = 4, phi = 0.5: pillars 0.125 wide need dx = 0.0625
  EXPECT_EQ(mesh("--nx 4 --phi 0.5"), (std::array<double, 3>{0.0625, 1.2, 0.25}));
  // a given grading or cap is kept; a given dx is not the default mesh
  EXPECT_EQ(mesh("--grading 1"), (std::array<double, 3>{1.0 / 12, 1.0, 0.25}));
  EXPECT_EQ(mesh("--dx-max 0.5"), (std::array<double, 3>{1.0 / 12, 1.2, 0.5}));
  EXPECT_EQ(mesh("--phi 0 --dx 0.125"), (std::array<double, 3>{0.125, 1.0, 0.0}));
}

// A mistyped option or command is refused (exit 2) with the nearest real one.
TEST_F(Cli, AnUnknownOptionSuggestsTheNearestOne) {
  Result r = run("simulate --pxt 0.003 --out x.h5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("did you mean '--pext'?"), std::string::npos) << r.err;
  r = run("optimize --target-muu 0.25 --verfy");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("did you mean '--target-mu'?"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did you mean '--verify'?"), std::string::npos) << r.err;
  r = run("simulte --phi 0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("did you mean 'simulate'?"), std::string::npos) << r.err;
  r = run("simulate --zzzzzzzz 1");  // nothing near: no guess
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.find("did you mean"), std::string::npos) << r.err;
  EXPECT_EQ(files(), 0u);
}

// --t-ramp sets the plate's start for the implicit integrator (the default) too.
TEST_F(Cli, TheStartRampReachesTheImplicitIntegrator) {
  ASSERT_EQ(run("simulate --phi 0 --dx 0.5 --max-steps 40 --out a.h5").status, 0);
  ASSERT_EQ(run("simulate --phi 0 --dx 0.5 --max-steps 40 --t-ramp 0.001 --out b.h5").status, 0);
  const auto a = groove::readDataset((dir_ / "a.h5").string(), "/timeseries/U");
  const auto b = groove::readDataset((dir_ / "b.h5").string(), "/timeseries/U");
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  // The default ramp (eta_t / E1 = 3.75) has barely started where a 0.001 ramp is done.
  EXPECT_GT(b.back(), 2.0 * a.back()) << a.back() << " vs " << b.back();
}

// A run that cannot fit its memory limit is refused after its mesh and relaxation,
// before any factorization: exit 2, the estimate and --memory-limit named, no file
// written; the same run under no limit reports its plan in the JSON.
TEST_F(Cli, TheMemoryGuardRefusesARunThatCannotFitBeforeItsFirstStep) {
  Result r = run("simulate --phi 0 --dx 0.25 --cycles 1 --memory-limit 1 --out a.h5 --checkpoint a.ckpt");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("parameter 'memory-limit': this run needs at least"), std::string::npos) << r.err;
  EXPECT_EQ(files(), 0u);
  r = run("simulate --phi 0 --dx 0.25 --max-steps 50 --json --out b.h5");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto m = nlohmann::json::parse(r.out)["memory"];
  EXPECT_GT(m["estimate_mb"].get<double>(), 0);
  EXPECT_GT(m["peak_rss_mb"].get<double>(), 0);
  EXPECT_EQ(m["cache"].get<int>(), 48);
}

// A short 3D run (flat block, H/4, three bulk slips): the run file holds what the run
// reported and what its own trace says: the events are the peaks of its F_T/F_N(U),
// each bulk slip is where S~ reaches 1, mu_M is the mean peak after the first cycle
// (which starts from the relaxed state) while the run is not periodic, the trace
// starts at the relaxation's F_T/F_N, and /parameters are the inputs.
TEST_F(Cli, SimulateWritesTheRunFile) {
  const Result r = run("simulate --phi 0 --dx 0.25 --cycles 3 --u-max 0.12 --out run.h5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const std::string path = (dir_ / "run.h5").string();
  EXPECT_NO_THROW(groove::checkRunFile(path, "run"));
  EXPECT_TRUE(fs::exists(dir_ / "run.xdmf"));
  auto summary = [&](const char* name) {
    const auto a = groove::readAttribute(path, "/summary", name);
    return std::holds_alternative<double>(a) ? std::get<double>(a) : double(std::get<long long>(a));
  };
  ASSERT_EQ(j["cycles"].get<int>(), 3) << j["stop_reason"];
  EXPECT_EQ(summary("cycles"), 3);
  ASSERT_EQ(summary("periodic"), 0) << "periodic after three cycles: mu_M is then another mean";
  EXPECT_EQ(summary("mu_M"), j["mu_M"].get<double>());
  EXPECT_EQ(std::get<double>(groove::readAttribute(path, "/parameters", "pext")), 0.003);
  EXPECT_EQ(std::get<double>(groove::readAttribute(path, "/parameters", "dx")), 0.25);
  EXPECT_EQ(std::get<std::string>(groove::readAttribute(path, "/parameters", "model")), "fem-3d");

  const auto U = groove::readDataset(path, "/timeseries/U"), F = groove::readDataset(path, "/timeseries/FT_FN"),
             S = groove::readDataset(path, "/timeseries/S_tilde");
  const auto eU = groove::readDataset(path, "/events/U"), emu = groove::readDataset(path, "/events/mu_peak"),
             eSc = groove::readDataset(path, "/events/S_c");
  ASSERT_EQ(eU.size(), 3u);
  EXPECT_EQ(F.front(), j["relaxation"]["FT_FN"].get<double>());
  EXPECT_EQ(summary("mu_M"), (emu[1] + emu[2]) / 2);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(eU[k], j["events"][k]["U"].get<double>());
    EXPECT_EQ(emu[k], j["events"][k]["mu_peak"].get<double>());
    EXPECT_EQ(eSc[k], j["events"][k]["S_c"].get<double>());
    // the cycle's samples: from the end of the last bulk slip (the lowest F_T/F_N after
    // its onset) to this one's onset
    std::size_t from = 0;
    for (std::size_t i = 0; i < U.size() && U[i] < eU[k]; ++i)
      if (k > 0 && U[i] > eU[k - 1] && (from == 0 || F[i] < F[from])) from = i;
    double peak = 0;
    std::size_t onset = from;
    for (; onset < U.size() && U[onset] < eU[k]; ++onset) peak = std::max(peak, F[onset]);
    // The peak is taken over every step, the trace holds a sample every L 1e-5 of U (or
    // every 0.005 of S~): the sampled maximum lies below it by at most the rise of F_T/F_N
    // over a sample, ~1e-4 here.
    EXPECT_LE(peak, emu[k] + 1e-12) << "cycle " << k;
    EXPECT_GE(peak, emu[k] - 1e-3) << "cycle " << k;
    // a bulk slip is S~ reaching 1: the sample at its onset, after one below 1
    ASSERT_LT(onset, U.size());
    EXPECT_EQ(S[onset], 1.0) << "cycle " << k;
    EXPECT_LT(S[onset - 1], 1.0) << "cycle " << k;
    EXPECT_LE(eSc[k], 1.0);
  }
  for (std::size_t i = 1; i < U.size(); ++i) ASSERT_GE(U[i], U[i - 1]) << "sample " << i;
}

struct Bad {
  const char* args;
  const char* names;  // what the message must mention
};
class BadInput : public Cli, public ::testing::WithParamInterface<Bad> {};

TEST_P(BadInput, ExitsWithStatus2NamingTheParameterAndWritesNothing) {
  write("bad_key.toml", "pext = 0.003\nfoo = 1\n");
  write("bad_type.toml", "nx = 2.5\n");
  write("bad_type2.toml", "[loading]\npext = \"high\"\n");
  write("bad_table.toml", "[nonsense]\nE = 1\n");
  write("bad_section.toml", "[material]\npext = 0.003\n");
  write("malformed.toml", "pext = [0.003\n");
  const std::size_t before = files();
  const Result r = run(std::string(GetParam().args) + " --out out.h5");
  EXPECT_EQ(r.status, 2) << GetParam().args << "\n" << r.err;
  EXPECT_NE(r.err.find(GetParam().names), std::string::npos) << r.err;
  EXPECT_EQ(files(), before) << "a file was created";
  EXPECT_TRUE(r.out.empty());
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, BadInput,
    ::testing::Values(
        Bad{"theory --simulate --nu 0.5", "nu"}, Bad{"theory --simulate --nu -1", "nu"},
        Bad{"theory --simulate --E 0", "'E'"}, Bad{"theory --simulate --rho -1", "rho"},
        Bad{"theory --simulate --eta1 0", "eta1"}, Bad{"theory --simulate --eta2 -1", "eta2"},
        Bad{"theory --simulate --L 0", "'L'"}, Bad{"theory --simulate --W -1", "'W'"},
        Bad{"theory --simulate --H nan", "'H'"}, Bad{"theory --simulate --phi 1", "phi"},
        Bad{"theory --simulate --phi -0.1", "phi"}, Bad{"theory --simulate --depth 1.5", "depth"},
        Bad{"theory --simulate --nx 0", "nx"}, Bad{"theory --simulate --mu-k 0.5", "mu-s"},
        Bad{"theory --simulate --mu-k 0", "mu-k"}, Bad{"theory --simulate --ve 1e-3", "vc"},
        Bad{"theory --simulate --ve 0", "ve"}, Bad{"theory --simulate --pext 0", "pext"},
        Bad{"theory --simulate --pext inf", "pext"}, Bad{"theory --simulate --V -1", "'V'"},
        Bad{"theory --simulate --alpha 0", "alpha"}, Bad{"theory --simulate --alpha 1.5", "alpha"},
        Bad{"theory --simulate --elements 1", "elements"},
        Bad{"theory --simulate --tol 0", "tol"}, Bad{"theory --simulate --start sideways", "start"},
        Bad{"theory --simulate --cycles -1", "cycles"},
        Bad{"theory --simulate --groove-width 0.5 --nx 3", "groove-width"},
        Bad{"theory --simulate --groove-width 0.1 --phi 0.3", "groove-width"},
        Bad{"theory --simulate --pext abc", "--pext"}, Bad{"theory --simulate --nx 2.5", "--nx"},
        Bad{"theory --simulate --bogus 1", "bogus"}, Bad{"theory --json", "out"},
        Bad{"theory --simulate --config missing.toml", "config"},
        Bad{"theory --simulate --config bad_key.toml", "foo"},
        Bad{"theory --simulate --config bad_type.toml", "nx"},
        Bad{"theory --simulate --config bad_type2.toml", "pext"},
        Bad{"theory --simulate --config bad_table.toml", "nonsense"},
        Bad{"theory --simulate --config bad_section.toml", "pext"},
        Bad{"theory --simulate --config malformed.toml", "config"},
        Bad{"theory --target-mu 0.35", "0.282434"}, Bad{"theory --target-mu 0.1", "target-mu"},
        Bad{"theory --target-mu 0.2 --phi-max 1", "phi-max"}),
    [](const auto& info) {
      std::string n = std::to_string(info.index) + "_";
      for (const char* c = info.param.args + 7; *c; ++c) n += std::isalnum(*c) ? *c : '_';
      return n;
    });

TEST_F(Cli, UnwritableOutputIsRefusedBeforeAnyWork) {
  const Result r = run("theory --simulate --out /nonexistent-dir/run.h5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("out"), std::string::npos);
}

// groove mesh: the counts of a uniform flat block, and bad geometry refused
// before anything is written.
TEST_F(Cli, MeshJsonCountsTheUniformFlatBlock) {
  const Result r = run("mesh --phi 0 --depth 0 --L 1 --dx 0.25 --out b.msh --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["nodes"].get<int>(), 5 * 5 * 5);
  EXPECT_EQ(j["tetrahedra"].get<int>(), 6 * 4 * 4 * 4);
  EXPECT_NEAR(j["volume"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(j["contact_area"].get<double>(), 1.0, 1e-12);
  EXPECT_TRUE(fs::exists(dir_ / "b.msh"));
}

class BadMesh : public Cli, public ::testing::WithParamInterface<Bad> {};

TEST_P(BadMesh, ExitsWithStatus2AndLeavesNoFile) {
  const Result r = run(GetParam().args);
  EXPECT_EQ(r.status, 2) << GetParam().args << "\n" << r.err;
  EXPECT_NE(r.err.find(GetParam().names), std::string::npos) << r.err;
  EXPECT_EQ(files(), 0u);
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, BadMesh,
    ::testing::Values(Bad{"mesh --phi 1 --dx 0.05 --out m.msh", "phi"},
                      Bad{"mesh --phi 0.5 --dx 0.1 --out m.msh", "groove-width"},
                      Bad{"mesh --nx 0 --dx 0.05 --out m.msh", "nx"},
                      Bad{"mesh --depth 1 --dx 0.05 --out m.msh", "depth"},
                      Bad{"mesh --dx -0.1 --out m.msh", "dx"},
                      Bad{"mesh --dx 0.05 --msh-version 3 --out m.msh", "msh-version"},
                      Bad{"mesh --dx 0.05 --out /nonexistent-dir/m.msh", "out"},
                      Bad{"mesh --dx 0.05", "--out"}),
    [](const auto& info) { return "case" + std::to_string(info.index); });

// groove simulate: a short explicit run writes a valid run file and an XDMF with
// tetrahedra and snapshots; bad input is refused before any work; a diverging
// run says which quantity diverged and still leaves a valid run file.
TEST_F(Cli, SimulateShortRunWritesRunFileAndXdmf) {
  const Result r = run("simulate --integrator explicit --full --phi 0 --L 1 --dx 0.25 "
                       "--max-steps 300 --snapshot-u 0,1e-9 --out run.h5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["steps"].get<long>(), 300);
  EXPECT_EQ(j["stop_reason"].get<std::string>(), "reached max-steps");
  EXPECT_NEAR(j["relaxation"]["FT_FN"].get<double>(), 0.06, 0.05);
  const std::string path = (dir_ / "run.h5").string();
  EXPECT_NO_THROW(groove::checkRunFile(path, "run"));
  EXPECT_EQ(std::get<std::string>(groove::readAttribute(path, "/parameters", "model")), "fem-3d");
  EXPECT_EQ(groove::readDataset(path, "/fields/1/p").size(), std::size_t(j["nodes"].get<int>()));
  const std::string xdmf = slurp((dir_ / "run.xdmf").string());
  EXPECT_NE(xdmf.find("Tetrahedron"), std::string::npos);
  EXPECT_NE(xdmf.find("sigma_f_over_p"), std::string::npos);
}

TEST_F(Cli, SimulateDivergenceIsDiagnosedAndTheRunFileStaysValid) {
  const Result r = run("simulate --integrator explicit --phi 0 --L 1 --dx 0.25 --dt 0.05 "
                       "--max-steps 100000 --out d.h5");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("diverged"), std::string::npos) << r.err;
  EXPECT_NO_THROW(groove::checkRunFile((dir_ / "d.h5").string(), "run"));
}

INSTANTIATE_TEST_SUITE_P(
    Simulate, BadMesh,
    ::testing::Values(Bad{"simulate --dx -1 --out r.h5", "dx"},
                      Bad{"simulate --phi 0.5 --dx 0.2 --out r.h5", "groove-width"},
                      Bad{"simulate --integrator bogus --out r.h5", "integrator"},
                      Bad{"simulate --safety 2 --out r.h5", "safety"},
                      Bad{"simulate --snapshot-u 0.1,abc --out r.h5", "snapshot-u"},
                      Bad{"simulate --no-periodic-stop --out r.h5", "cycles"},
                      Bad{"simulate --nu 0.6 --out r.h5", "nu"},
                      Bad{"simulate --mu-k 0.4 --out r.h5", "mu-s"},
                      Bad{"simulate --full --mirror-output --out r.h5", "mirror-output"},
                      Bad{"simulate --out /nonexistent-dir/r.h5", "out"}),
    [](const auto& info) { return "case" + std::to_string(info.index); });
