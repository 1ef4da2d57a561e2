// The Ceres calibration of alpha against data made from the closed form
// (ReducedModel, not the fit's own templates) with a known alpha: the fit, its
// standard error (against a finite-difference Gauss-Newton estimate written here),
// the coverage of its 95% interval, the t quantile against tabulated values, robust
// losses, per-pressure fits, identifiability, and `groove calibrate` on the command line.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "groove/calibrate/calibration.hpp"
#include "groove/reduced/reduced_model.hpp"
#include "groove/runfile/run_file.hpp"

#include "../app/cli_fixture.hpp"

using namespace groove;
namespace fs = std::filesystem;

namespace {

// mu_M and S_c of the closed form through the ReducedModel class.
ReducedModel model(double pext, double phi, double depth, double alpha, double L = 4) {
  GrooveDesign g;
  g.phi = phi;
  g.depth = depth;
  g.L = L;
  Loading ld;
  ld.pext = pext;
  return ReducedModel(Material{}, Friction{}, ld, g, alpha);
}

// The paper's grid: phi in {0.25, 0.5, 0.75}, d in {0.1, 0.25, 0.5}, P_ext in
// {0.003, 0.006}, `reps` times, with Gaussian noise sigma on mu_M and S_c.
std::vector<CalibrationPoint> grid(double alpha, int reps = 1, double sigma = 0,
                                   unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
  std::vector<CalibrationPoint> pts;
  for (int r = 0; r < reps; ++r)
    for (double pext : {0.003, 0.006})
      for (double phi : {0.25, 0.5, 0.75})
        for (double d : {0.1, 0.25, 0.5}) {
          const ReducedModel m = model(pext, phi, d, alpha);
          CalibrationPoint p;
          p.pext = pext, p.phi = phi, p.depth = d;
          p.mu_M = m.muM() + (sigma > 0 ? noise(rng) : 0.0);
          p.S_c = m.Sc() + (sigma > 0 ? noise(rng) : 0.0);
          p.source = "grid";
          pts.push_back(p);
        }
  return pts;
}

CalibrationResult fit(const std::vector<CalibrationPoint>& pts, CalibrationOptions o = {}) {
  return calibrateAlpha(pts, Material{}, Friction{}, o);
}

// Gauss-Newton standard error by central differences of ReducedModel:
// se^2 = RSS / (n - 1) / sum_i (d r_i / d alpha)^2 (fit both, unit weights).
double standardErrorByFiniteDifferences(const std::vector<CalibrationPoint>& pts, double alpha) {
  double rss = 0, jtj = 0;
  const double h = 1e-6;
  int n = 0;
  for (const auto& p : pts) {
    const ReducedModel m = model(p.pext, p.phi, p.depth, alpha);
    const ReducedModel mp = model(p.pext, p.phi, p.depth, alpha + h);
    const ReducedModel mm = model(p.pext, p.phi, p.depth, alpha - h);
    rss += std::pow(m.muM() - p.mu_M, 2) + std::pow(m.Sc() - p.S_c, 2);
    jtj += std::pow((mp.muM() - mm.muM()) / (2 * h), 2) + std::pow((mp.Sc() - mm.Sc()) / (2 * h), 2);
    n += 2;
  }
  return std::sqrt(rss / (n - 1) / jtj);
}

}  // namespace

TEST(StudentT, QuantilesMatchTables) {
  EXPECT_NEAR(studentTQuantile(0.975, 1), std::tan(0.475 * M_PI), 1e-8);  // Cauchy: 12.7062
  EXPECT_NEAR(studentTQuantile(0.975, 1), 12.706, 1e-3);
  EXPECT_NEAR(studentTQuantile(0.975, 2), 0.95 / std::sqrt(2 * 0.975 * 0.025), 1e-9);  // closed form
  EXPECT_NEAR(studentTQuantile(0.975, 5), 2.5705818, 1e-6);
  EXPECT_NEAR(studentTQuantile(0.975, 30), 2.0422725, 1e-6);
  EXPECT_NEAR(studentTQuantile(0.995, 10), 3.1692727, 1e-6);
  EXPECT_NEAR(studentTQuantile(0.975, 1e7), 1.9599640, 1e-5);  // the normal quantile
  EXPECT_NEAR(studentTQuantile(0.025, 5), -2.5705818, 1e-6);
  // I_x(a, b) for integers is a binomial tail: I_0.4(2, 3) = P(Bin(4, 0.4) >= 2).
  EXPECT_NEAR(incompleteBeta(2, 3, 0.4), 0.5248, 1e-12);
  EXPECT_NEAR(incompleteBeta(0.5, 0.5, 0.3), 2 / M_PI * std::asin(std::sqrt(0.3)), 1e-12);
  EXPECT_THROW(studentTQuantile(1.0, 5), ParameterError);
}

TEST(Calibration, ExactDataGiveAlphaBack) {
  for (double alpha : {0.2, 0.35, 0.08}) {
    for (auto q : {FitQuantity::Both, FitQuantity::MuM, FitQuantity::Sc}) {
      CalibrationOptions o;
      o.fit = q;
      const CalibrationResult r = fit(grid(alpha), o);
      EXPECT_NEAR(r.alpha, alpha, 1e-8) << toString(q);
      EXPECT_LT(r.residual_rms, 1e-9);
      EXPECT_EQ(r.n_points, 18);
      EXPECT_EQ(r.n_residuals, q == FitQuantity::Both ? 36 : 18);
    }
  }
}

TEST(Calibration, NoisyDataStandardErrorAndInterval) {
  const auto pts = grid(0.2, 1, 0.005, 7);
  const CalibrationResult r = fit(pts);
  EXPECT_LT(r.ci95_lo, 0.2);
  EXPECT_GT(r.ci95_hi, 0.2);
  EXPECT_NEAR(r.std_error, standardErrorByFiniteDifferences(pts, r.alpha), 1e-4 * r.std_error);
  EXPECT_NEAR(r.t975, 2.0301079, 1e-6);  // t_{0.975, 35}
  EXPECT_NEAR(r.ci95_hi - r.ci95_lo, 2 * r.t975 * r.std_error, 1e-15);
  // The residual rms estimates the noise.
  EXPECT_NEAR(r.residual_rms, 0.005, 0.0015);
}

TEST(Calibration, IntervalCoversTheTruthNinetyFivePercent) {
  int covered = 0;
  const int trials = 200;
  for (int s = 0; s < trials; ++s) {
    const CalibrationResult r = fit(grid(0.2, 1, 0.005, 1000 + s));
    covered += r.ci95_lo < 0.2 && 0.2 < r.ci95_hi;
  }
  EXPECT_GE(covered, int(0.91 * trials));
  EXPECT_LE(covered, int(0.99 * trials));
}

TEST(Calibration, FourTimesTheDataHalveTheInterval) {
  double w1 = 0, w4 = 0;
  for (unsigned s = 0; s < 20; ++s) {
    const CalibrationResult a = fit(grid(0.2, 1, 0.005, 2000 + s));
    const CalibrationResult b = fit(grid(0.2, 4, 0.005, 3000 + s));
    w1 += a.ci95_hi - a.ci95_lo;
    w4 += b.ci95_hi - b.ci95_lo;
  }
  // 1/sqrt(4), times t_{0.975,143} / t_{0.975,35} = 0.974
  EXPECT_NEAR(w4 / w1, 0.5 * 0.974, 0.05);
}

TEST(Calibration, RobustLossDownWeightsAnOutlier) {
  auto pts = grid(0.2, 1, 0.002, 11);
  pts[4].S_c += 0.3;  // one broken measurement
  const CalibrationResult plain = fit(pts);
  for (auto loss : {RobustLoss::Huber, RobustLoss::Cauchy}) {
    CalibrationOptions o;
    o.loss = loss;
    o.loss_scale = 0.005;
    const CalibrationResult robust = fit(pts, o);
    EXPECT_LT(std::abs(robust.alpha - 0.2), 0.5 * std::abs(plain.alpha - 0.2)) << toString(loss);
    EXPECT_LT(robust.ci95_lo, 0.2);
    EXPECT_GT(robust.ci95_hi, 0.2);
  }
}

TEST(Calibration, OneAlphaPerPressure) {
  // alpha 0.15 at P_ext = 0.003 and 0.3 at 0.006: one alpha does not suffice.
  std::vector<CalibrationPoint> pts;
  for (auto p : grid(0.15))
    if (p.pext == 0.003) pts.push_back(p);
  for (auto p : grid(0.3))
    if (p.pext == 0.006) pts.push_back(p);
  CalibrationPoint lone = pts[0];
  lone.pext = 0.01;
  pts.push_back(lone);
  const auto per = calibrateAlphaPerPressure(pts, Material{}, Friction{}, {});
  ASSERT_EQ(per.size(), 3u);
  EXPECT_EQ(per[0].pext, 0.003);
  EXPECT_EQ(per[0].n_points, 9);
  ASSERT_TRUE(per[0].result && per[1].result);
  EXPECT_NEAR(per[0].result->alpha, 0.15, 1e-8);
  EXPECT_NEAR(per[1].result->alpha, 0.3, 1e-8);
  EXPECT_LT(per[0].result->ci95_hi, per[1].result->ci95_lo);
  EXPECT_FALSE(per[2].result);
  EXPECT_NE(per[2].why.find("fewer than 2"), std::string::npos);
  // The pooled fit lies between, with residuals far above the exact data's.
  const CalibrationResult pooled = fit(std::vector<CalibrationPoint>(pts.begin(), pts.end() - 1));
  EXPECT_GT(pooled.alpha, 0.15);
  EXPECT_LT(pooled.alpha, 0.3);
  EXPECT_GT(pooled.residual_rms, 1e-3);
}

TEST(Calibration, SaturatedDataAreNotIdentifiable) {
  // P_ext so low that S_c* > 1 wherever the data fit: S_c = 1, mu_M = mu_S for any
  // alpha there, and the residuals do not change with alpha.
  std::vector<CalibrationPoint> pts;
  for (double phi : {0.0, 0.25, 0.5}) {
    const ReducedModel m = model(1e-4, phi, 0.5, 0.2);
    ASSERT_GT(m.ScStar(), 1.0);
    CalibrationPoint p;
    p.pext = 1e-4, p.phi = phi, p.depth = 0.5, p.mu_M = m.muM(), p.S_c = m.Sc();
    pts.push_back(p);
  }
  try {
    fit(pts);
    FAIL() << "expected NotIdentifiable";
  } catch (const NotIdentifiable& e) {
    EXPECT_NE(std::string(e.what()).find("not identifiable"), std::string::npos);
    EXPECT_EQ(e.parameter(), "alpha");
  }
}

TEST(Calibration, FlatBlocksAreNotIdentifiableUnlessAskedFor) {
  // phi = 0: kappa = 0 for every alpha, so the groove model's alpha is not
  // determined; alpha H still scales the friction drive in S_c*, so with
  // allow_kappa_free the product is fitted (given v_c), with a caveat.
  std::vector<CalibrationPoint> pts;
  for (double pext : {0.002, 0.003, 0.006}) {
    const ReducedModel m = model(pext, 0.0, 0.0, 0.2);
    CalibrationPoint p;
    p.pext = pext, p.mu_M = m.muM(), p.S_c = m.Sc();
    pts.push_back(p);
  }
  try {
    fit(pts);
    FAIL() << "a table of flat blocks must be refused as not identifiable";
  } catch (const NotIdentifiable& e) {
    EXPECT_NE(std::string(e.what()).find("kappa = 0"), std::string::npos) << e.what();
  }
  CalibrationOptions allow;
  allow.allow_kappa_free = true;
  const CalibrationResult r = calibrateAlpha(pts, Material{}, Friction{}, allow);
  EXPECT_NEAR(r.alpha, 0.2, 1e-8);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("kappa = 0"), std::string::npos);
}

TEST(Calibration, BadInputIsRefused) {
  EXPECT_THROW(fit({grid(0.2)[0]}), ParameterError);  // one point
  auto pts = grid(0.2);
  pts[3].phi = 1.0;
  EXPECT_THROW(fit(pts), ParameterError);
  pts = grid(0.2);
  pts[3].S_c = NAN;
  EXPECT_THROW(fit(pts), ParameterError);
  CalibrationOptions o;
  o.alpha_min = 0;
  EXPECT_THROW(fit(grid(0.2), o), ParameterError);
  o = {};
  o.use_errors = true;  // no error estimates in the points
  EXPECT_THROW(fit(grid(0.2), o), ParameterError);
  EXPECT_THROW(parseFitQuantity("mu"), ParameterError);
  EXPECT_THROW(parseRobustLoss("l1"), ParameterError);
}

TEST(Calibration, ErrorEstimatesWeightThePoints) {
  // A point with a huge error estimate barely counts: corrupting it moves alpha little.
  auto pts = grid(0.2);
  for (auto& p : pts) p.mu_M_err = p.S_c_err = 0.01;
  pts[0].S_c += 0.2;
  pts[0].mu_M += 0.05;
  pts[0].mu_M_err = pts[0].S_c_err = 100.0;
  CalibrationOptions o;
  o.use_errors = true;
  EXPECT_NEAR(fit(pts, o).alpha, 0.2, 1e-6);
  EXPECT_GT(std::abs(fit(pts).alpha - 0.2), 1e-3);
}

// ---------------------------------------------------------------------------
// `groove calibrate`

namespace {
class CalibrateCli : public Cli {
 protected:
  Result run(const std::string& args) { return Cli::run("calibrate " + args); }
  // Nothing named a.json*, temporary files included.
  bool noOutput() const {
    for (auto& e : fs::directory_iterator(dir_))
      if (e.path().filename().string().rfind("a.json", 0) == 0) return false;
    return true;
  }
  static std::string table(double alpha) {
    std::string s = "P_ext,phi,d,L,mu_M,S_c,comment\n";
    char line[256];
    for (const auto& p : grid(alpha)) {
      std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,4,%.17g,%.17g,x\n", p.pext, p.phi, p.depth,
                    p.mu_M, p.S_c);
      s += line;
    }
    return s;
  }
  // A FEM run file as groove simulate writes it, with the closed form's values.
  // schema 1: the previous layout (no /@schema_version, hyphenated keys); others: the
  // current layout with that /@schema_version.
  void runFile(const std::string& name, double pext, double phi, double d, double alpha,
               bool periodic = true, double eta1 = 2.83, const std::string& code = "groove",
               long long schema = kRunFileSchema) {
    RunFile f;
    const ReducedModel m = model(pext, phi, d, alpha);
    const std::string mu_s = schema == 1 ? "mu-s" : "mu_s", mu_k = schema == 1 ? "mu-k" : "mu_k";
    f.parameters = {{"code", code}, {"model", std::string("fem-3d")}, {"pext", pext}, {"phi", phi},
                    {"depth", d}, {"L", 4.0}, {"W", 1.0}, {"H", 1.0}, {"nx", 3LL}, {"E", 1.0},
                    {"nu", 0.34}, {"rho", 1.0}, {"eta1", eta1}, {"eta2", 2.83}, {mu_s, 0.38},
                    {mu_k, 0.1}, {"vc", 4.81e-4}, {"ve", 2.5e-2 * 2.83e-5}, {"V", 2.83e-5}};
    f.summary = {{"mu_M", m.muM()}, {"S_c", m.Sc()}, {"periodic", (long long)periodic},
                 {"cycles", 4LL}};
    const std::string path = (dir_ / name).string();
    f.write(path);
    if (schema == kRunFileSchema) return;
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    if (schema == 1) {
      EXPECT_GE(H5Adelete(file, "schema_version"), 0);
    } else {
      const hid_t attr = H5Aopen(file, "schema_version", H5P_DEFAULT);
      EXPECT_GE(H5Awrite(attr, H5T_NATIVE_LLONG, &schema), 0);
      H5Aclose(attr);
    }
    H5Fclose(file);
  }
};
}  // namespace

TEST_F(CalibrateCli, TableWritesAlphaJson) {
  write("t.csv", "# FEM results\n" + table(0.2));
  const Result r = run("--table t.csv --out a.json --per-pressure");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("alpha"), std::string::npos);
  const auto j = nlohmann::json::parse(slurp(dir_ / "a.json"));
  EXPECT_NEAR(j["alpha"].get<double>(), 0.2, 1e-8);
  ASSERT_EQ(j["ci95"].size(), 2u);
  EXPECT_LE(j["ci95"][0].get<double>(), 0.2 + 1e-8);
  EXPECT_EQ(j["n_points"].get<int>(), 18);
  EXPECT_EQ(j["fit"], "both");
  EXPECT_EQ(j["points"].size(), 18u);
  EXPECT_EQ(j["curves"].size(), 2u);  // one per P_ext
  EXPECT_EQ(j["per_pressure"].size(), 2u);
  EXPECT_NEAR(j["material"]["eta1"].get<double>(), 2.83, 1e-15);
  // --json prints the same object
  const Result rj = run("--table t.csv --out b.json --json --fit S_c");
  ASSERT_EQ(rj.status, 0) << rj.err;
  const auto jj = nlohmann::json::parse(rj.out);
  EXPECT_NEAR(jj["alpha"].get<double>(), 0.2, 1e-8);
  EXPECT_EQ(jj["n_residuals"].get<int>(), 18);
  EXPECT_TRUE(jj["points"][0]["residual_mu_M"].is_null());
}

TEST_F(CalibrateCli, RunFilesGiveAlphaAndSkipNonPeriodicOnes) {
  std::string names;
  int k = 0;
  for (double pext : {0.003, 0.006})
    for (double phi : {0.25, 0.5})
      for (double d : {0.1, 0.5}) {
        const std::string n = "r" + std::to_string(k++).append(".h5");
        runFile(n, pext, phi, d, 0.25);
        names += n + " ";
      }
  runFile("unfinished.h5", 0.003, 0.75, 0.5, 0.25, false);
  Result r = run(names + "unfinished.h5 --out a.json --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["alpha"].get<double>(), 0.25, 1e-8);
  EXPECT_NE(r.err.find("unfinished.h5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not periodic"), std::string::npos) << r.err;
  fs::remove(dir_ / "a.json");

  // A material flag that contradicts the runs, and runs of two materials.
  r = run(names + "--eta1 1.0 --out a.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("eta1"), std::string::npos) << r.err;
  runFile("soft.h5", 0.003, 0.5, 0.5, 0.25, true, 1.0);
  r = run(names + "soft.h5 --out a.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("mix materials"), std::string::npos) << r.err;
  EXPECT_TRUE(noOutput());
}

TEST_F(CalibrateCli, ReadsSchemaVersionOneAndRefusesUnknownVersions) {
  // The previous layout: the same alpha as from the current one.
  std::string old_names, new_names;
  int k = 0;
  for (double pext : {0.003, 0.006})
    for (double phi : {0.25, 0.5}) {
      const std::string n = "r" + std::to_string(k++);
      runFile(n + "v1.h5", pext, phi, 0.5, 0.25, true, 2.83, "groove", 1);
      runFile(n + "v2.h5", pext, phi, 0.5, 0.25);
      old_names += n + "v1.h5 ";
      new_names += n + "v2.h5 ";
    }
  Result r1 = run(old_names + "--out a.json --json");
  ASSERT_EQ(r1.status, 0) << r1.err;
  fs::remove(dir_ / "a.json");
  Result r2 = run(new_names + "--out a.json --json");
  ASSERT_EQ(r2.status, 0) << r2.err;
  EXPECT_EQ(nlohmann::json::parse(r1.out)["alpha"], nlohmann::json::parse(r2.out)["alpha"]);
  fs::remove(dir_ / "a.json");
  // A later layout is refused by name, with nothing written.
  runFile("future.h5", 0.003, 0.75, 0.5, 0.25, true, 2.83, "groove", 3);
  const Result r3 = run(new_names + "future.h5 --out a.json");
  EXPECT_EQ(r3.status, 2);
  EXPECT_NE(r3.err.find("'future.h5': has run-file schema version 3; this groove reads version 2"),
            std::string::npos) << r3.err;
  EXPECT_TRUE(noOutput());
}

struct BadCase {
  const char* name;
  const char* csv;        // written to t.csv (nullptr: use `args` alone)
  const char* args;
  const char* mentions;   // what the message must name
};
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }  // readable ctest names
class BadCalibrateInput : public CalibrateCli, public ::testing::WithParamInterface<BadCase> {};

TEST_P(BadCalibrateInput, ExitTwoNamingTheProblemAndNoOutput) {
  const BadCase c = GetParam();
  if (c.csv) write("t.csv", c.csv);
  write("junk.h5", "this is not HDF5\n");
  runFile("other.h5", 0.003, 0.5, 0.5, 0.2, true, 2.83, "someone-else");
  runFile("good.h5", 0.003, 0.5, 0.5, 0.2);
  {  // a run file cut short
    const std::string full = slurp(dir_ / "good.h5");
    std::ofstream(dir_ / "cut.h5", std::ios::binary) << full.substr(0, full.size() / 3);
  }
  const Result r = run(std::string(c.args) + " --out a.json");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(c.mentions), std::string::npos) << r.err;
  EXPECT_TRUE(noOutput());
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadCalibrateInput,
    ::testing::Values(
        BadCase{"MissingColumn", "pext,phi,depth,L,mu_M\n0.003,0.5,0.5,4,0.25\n0.006,0.5,0.5,4,0.24\n",
                "--table t.csv", "S_c"},
        BadCase{"NaN", "pext,phi,depth,L,mu_M,S_c\n0.003,0.5,0.5,4,nan,0.5\n0.006,0.5,0.5,4,0.24,0.4\n",
                "--table t.csv", "mu_M"},
        BadCase{"NonNumeric",
                "pext,phi,depth,L,mu_M,S_c\n0.003,0.5,0.5,4,0.25,0.5\n0.006,abc,0.5,4,0.24,0.4\n",
                "--table t.csv", "'abc' is not a number"},
        BadCase{"ShortRow", "pext,phi,depth,L,mu_M,S_c\n0.003,0.5,0.5,4,0.25\n", "--table t.csv",
                "t.csv:2"},
        BadCase{"PhiOutOfRange",
                "pext,phi,depth,L,mu_M,S_c\n0.003,1.5,0.5,4,0.25,0.5\n0.006,0.5,0.5,4,0.24,0.4\n",
                "--table t.csv", "phi"},
        BadCase{"OnePoint", "pext,phi,depth,L,mu_M,S_c\n0.003,0.5,0.5,4,0.25,0.5\n", "--table t.csv",
                "at least 2"},
        BadCase{"Saturated",
                "pext,phi,depth,L,mu_M,S_c\n1e-4,0,0.5,4,0.38,1\n1e-4,0.25,0.5,4,0.38,1\n"
                "1e-4,0.5,0.5,4,0.38,1\n",
                "--table t.csv", "not identifiable"},
        BadCase{"NoSuchTable", nullptr, "--table nope.csv", "nope.csv"},
        BadCase{"NotHdf5", nullptr, "junk.h5 good.h5", "junk.h5"},
        BadCase{"NotOurs", nullptr, "other.h5 good.h5", "other.h5"},
        BadCase{"Truncated", nullptr, "good.h5 cut.h5", "cut.h5"},
        BadCase{"OneRun", nullptr, "good.h5", "at least 2"},
        BadCase{"BothInputs", "pext,phi,depth,L,mu_M,S_c\n", "good.h5 --table t.csv", "not both"},
        BadCase{"NoInput", nullptr, "", "--table"},
        BadCase{"BadFit", nullptr, "good.h5 good.h5 --fit mu", "fit"}),
    [](const auto& info) { return std::string(info.param.name); });
