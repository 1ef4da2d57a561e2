#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "groove/core/parameter.hpp"
#include "groove/runfile/run_file.hpp"

using namespace groove;
namespace fs = std::filesystem;

namespace {
fs::path tempDir() {
  const fs::path d = fs::temp_directory_path() / ("groove_rf_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(RunFile, RoundTripsEveryGroupAndWritesXdmf) {
  const fs::path dir = tempDir();
  RunFile r;
  r.parameters = {{"code", std::string("groove")}, {"pext", 0.003}, {"nx", 3LL}};
  r.summary = {{"mu_M", 0.25}, {"cycles", 2LL}};
  r.events = {BulkSlip{1, 0.01, 0.3, 0.009, 0.6, 0.5, 0.6, 2}};
  r.addSample({0, 0, 0.1, 0, 1e-5}, 0);
  r.addSample({1, 2e-5, 0.2, 0.3, 2e-5}, 1);
  RowMatrix nodes = RowMatrix::Zero(3, 3);
  nodes.col(1) << 0, 1, 2;
  IndexMatrix cells(2, 2);
  cells << 0, 1, 1, 2;
  r.setMesh(nodes, cells, "Polyline");
  FieldSnapshot s;
  s.t = 1;
  s.point_data["q"] = RowMatrix::Constant(3, 1, 7.0);
  r.addSnapshot(s);
  const std::string path = (dir / "run.h5").string();
  r.write(path);
  EXPECT_FALSE(fs::exists(path + ".part"));
  EXPECT_EQ(readDataset(path, "/timeseries/FT_FN"), (std::vector<double>{0.1, 0.2}));
  EXPECT_EQ(readDataset(path, "/timeseries/dt"), (std::vector<double>{0, 1}));
  EXPECT_EQ(readDataset(path, "/events/mu_peak"), (std::vector<double>{0.3}));
  EXPECT_EQ(readDataset(path, "/fields/0/q"), (std::vector<double>{7, 7, 7}));
  EXPECT_EQ(std::get<double>(readAttribute(path, "/summary", "mu_M")), 0.25);
  EXPECT_EQ(std::get<long long>(readAttribute(path, "/parameters", "nx")), 3);
  EXPECT_EQ(std::get<std::string>(readAttribute(path, "/parameters", "code")), "groove");
  EXPECT_NO_THROW(checkRunFile(path, "run"));
  std::ifstream x(dir / "run.xdmf");
  const std::string xdmf((std::istreambuf_iterator<char>(x)), {});
  EXPECT_NE(xdmf.find("run.h5:/mesh/nodes"), std::string::npos);
  EXPECT_NE(xdmf.find("run.h5:/fields/0/q"), std::string::npos);
  fs::remove_all(dir);
}

TEST(RunFile, RefusesUnwritableLocationsAndForeignFiles) {
  RunFile r;
  EXPECT_THROW(r.write("/nonexistent-dir/run.h5"), ParameterError);
  const fs::path dir = tempDir();
  const fs::path junk = dir / "junk.h5";
  std::ofstream(junk) << "not hdf5";
  try {
    checkRunFile(junk.string(), "run");
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "run");
  }
  EXPECT_THROW(checkRunFile((dir / "missing.h5").string(), "run"), ParameterError);
  // an HDF5 file that is not ours
  r.parameters = {{"code", std::string("other")}};
  r.write((dir / "other.h5").string());
  EXPECT_THROW(checkRunFile((dir / "other.h5").string(), "run"), ParameterError);
  fs::remove_all(dir);
}
