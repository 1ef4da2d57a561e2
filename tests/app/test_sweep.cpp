// groove sweep: grid expansion, the run cache (a killed sweep started again runs
// only what is missing), MPI master-worker against the serial sweep, bad input.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <sstream>
#include <thread>
#include <vector>

#include "cli_fixture.hpp"

namespace {
// Four tiny cases: flat block, L = 1, dx = H/4, two bulk slips each (mu_S = 0.3
// slides steadily at P_ext = 0.003: that case stops on steady sliding).
const char* kSweep = R"([sweep]
mode = "grid"
out = "sw"
[base]
L = 1.0
dx = 0.25
phi = 0.0
cycles = 2
u-max = 0.1
[grid]
pext = [0.003, 0.006]
mu-s = [0.38, 0.3]
)";

std::vector<std::vector<std::string>> readCsv(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(f, line);) {
    std::vector<std::string> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}
int column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return int(i);
  return -1;
}
int count(const std::string& text, const std::string& word) {
  int n = 0;
  for (auto p = text.find(word); p != std::string::npos; p = text.find(word, p + 1)) ++n;
  return n;
}
}  // namespace

TEST_F(Cli, SweepWriteConfigSpellsOutTheBaseAndReadsBackAsTheSameCases) {
  write("sw.toml", kSweep);
  const Result w = run("sweep --config sw.toml --write-config t.toml");
  ASSERT_EQ(w.status, 0) << w.err;
  EXPECT_FALSE(fs::exists(dir_ / "sw")) << "--write-config runs nothing";
  const std::string t = slurp((dir_ / "t.toml").string());
  // the base's values set, every other simulate parameter as a commented default
  for (const char* line : {"\nL = 1.0\n", "\ndx = 0.25\n", "\nu-max = 0.1\n", "\n# mu-k = 0.1\n",
                           "\n# grading = 1.0\n", "\n# mirror-output = false\n", "[grid]"})
    EXPECT_NE(t.find(line), std::string::npos) << line << " missing:\n" << t;
  EXPECT_EQ(t.find("\nout = \"\""), std::string::npos) << "the sweep sets out per case";
  const Result a = run("sweep --config sw.toml --dry-run"), b = run("sweep --config t.toml --dry-run");
  ASSERT_EQ(b.status, 0) << b.err << t;
  EXPECT_EQ(a.out, b.out);
  EXPECT_EQ(count(a.out, "to run"), 4) << a.out;
  // without a file: an example that is a sweep
  ASSERT_EQ(run("sweep --write-config e.toml").status, 0);
  EXPECT_EQ(run("sweep --config e.toml --dry-run").status, 0);
}

TEST_F(Cli, SweepRunsTheGridAndWritesAnIndex) {
  write("sw.toml", kSweep);
  const Result r = run("sweep --config sw.toml");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = readCsv(dir_ / "sw" / "index.csv");
  ASSERT_EQ(rows.size(), 5u);
  const int mu = column(rows[0], "mu_M"), st = column(rows[0], "status"), p = column(rows[0], "pext");
  ASSERT_GE(mu, 0);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i][st], "done");
    const double m = std::stod(rows[i][mu]);
    if (std::isnan(m)) continue;  // steady sliding: no stick-slip, no mu_M
    EXPECT_GT(m, 0.1);  // between mu_K and mu_S of the case
    EXPECT_LT(m, 0.38);
  }
  EXPECT_EQ(rows[1][p], "0.003");
  EXPECT_TRUE(fs::exists(dir_ / "sw" / "index.h5"));
  // A second sweep finds everything in the cache and runs nothing.
  const Result again = run("sweep --config sw.toml");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(count(again.err, ": cached"), 4) << again.err;
}

TEST_F(Cli, KilledSweepStartedAgainRunsOnlyTheMissingCases) {
  write("sw.toml", std::string(kSweep));
  const std::string cmd = "cd '" + dir_.string() + "' && exec '" GROOVE_BINARY
                          "' sweep --config sw.toml >/dev/null 2>&1";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), (char*)nullptr);
    _exit(127);
  }
  // Kill it (SIGKILL: no clean-up) as soon as the first case is finished.
  const fs::path runs = dir_ / "sw" / "runs";
  auto finished = [&] {
    int n = 0;
    if (fs::exists(runs))
      for (auto& e : fs::directory_iterator(runs)) n += e.path().extension() == ".h5";
    return n;
  };
  const auto t0 = std::chrono::steady_clock::now();
  while (finished() < 1 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(pid, SIGKILL);
  int status;
  waitpid(pid, &status, 0);
  const int k = finished();
  ASSERT_GE(k, 1);
  ASSERT_LT(k, 4) << "the sweep finished before it could be killed";
  const Result r = run("sweep --config sw.toml");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(count(r.err, ": cached"), k) << r.err;
  EXPECT_EQ(count(r.err, ": done"), 4 - k) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "sw" / "index.csv.tmp"));
}

TEST_F(Cli, MpiSweepEqualsTheSerialSweep) {
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  write("sw.toml", kSweep);
  // The same thread counts on both sides: then the same digits (the reductions
  // are deterministic for a given thread count).
  setenv("OMP_NUM_THREADS", "1", 1);
  setenv("OPENBLAS_NUM_THREADS", "1", 1);
  const Result serial = run("sweep --config sw.toml --out serial");
  ASSERT_EQ(serial.status, 0) << serial.err;
  // Two ranks on loopback: rank 0 hands the cases to rank 1 one by one.
  const std::string mpi = "OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                          "OMPI_MCA_btl=self,tcp OMPI_MCA_btl_tcp_if_include=lo "
                          "OMPI_MCA_oob_tcp_if_include=lo mpirun --oversubscribe -x OMP_NUM_THREADS -x "
                          "OPENBLAS_NUM_THREADS -n 2 '" GROOVE_BINARY
                          "' sweep --config sw.toml --out mpi";
  const std::string cmd = "cd '" + dir_.string() + "' && " + mpi + " > mpi.log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp((dir_ / "mpi.log").string());
  EXPECT_NE(slurp((dir_ / "mpi.log").string()).find("on 2 rank(s)"), std::string::npos);
  const auto a = readCsv(dir_ / "serial" / "index.csv"), b = readCsv(dir_ / "mpi" / "index.csv");
  ASSERT_EQ(a.size(), b.size());
  const int key = column(a[0], "key"), mu = column(a[0], "mu_M"), sc = column(a[0], "S_c");
  for (std::size_t i = 1; i < a.size(); ++i) {
    EXPECT_EQ(a[i][key], b[i][key]);
    EXPECT_EQ(a[i][mu], b[i][mu]);  // the same digits: the same computation
    EXPECT_EQ(a[i][sc], b[i][sc]);
  }
}

TEST_F(Cli, MpiSweepStopsCleanlyOnSigintAndResumes) {
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  // Two cases of several seconds (uniform H/6, 6 bulk slips), checkpoints every 0.1 s.
  write("sw.toml", "[sweep]\nmode = \"grid\"\nout = \"sw\"\n[base]\nnx = 1\ndepth = 0.5\n"
                   "dx = 0.16666666666666666\ncycles = 6\ncheckpoint-every = 0.1\n[grid]\nphi = [0.5, 0.4]\n");
  const std::string mpi = "OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                          "OMPI_MCA_btl=self,tcp OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo "
                          "exec mpirun --oversubscribe -x OMP_NUM_THREADS -n 3 '" GROOVE_BINARY
                          "' sweep --config sw.toml";
  const std::string cmd = "cd '" + dir_.string() + "' && " + mpi + " > mpi.log 2>&1";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), (char*)nullptr);
    _exit(127);
  }
  auto checkpoints = [&] {
    int n = 0;
    if (fs::exists(dir_ / "sw" / "runs"))
      for (auto& e : fs::directory_iterator(dir_ / "sw" / "runs")) n += e.path().extension() == ".ckpt";
    return n;
  };
  const auto t0 = std::chrono::steady_clock::now();
  while (checkpoints() < 2 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::string log = slurp((dir_ / "mpi.log").string());
  ASSERT_EQ(count(log, "interrupted (checkpoint"), 2) << "both workers stop with a checkpoint: " << log;
  EXPECT_EQ(checkpoints(), 2);
  EXPECT_FALSE(fs::exists(dir_ / "sw" / "index.csv"));
  const Result resumed = run("sweep --config sw.toml --threads 1");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(count(resumed.err, ": done"), 2) << resumed.err;
  EXPECT_EQ(checkpoints(), 0);
}

TEST_F(Cli, SweepRefusesBadCasesBeforeRunningAny) {
  write("bad.toml", "[sweep]\nout = \"sw\"\n[grid]\nphi = [0.0, 0.5]\nbogus = [1]\n");
  Result r = run("sweep --config bad.toml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bogus"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "sw"));
  write("bad2.toml", "[sweep]\nout = \"sw\"\n[grid]\nphi = [0.0, 1.5]\n");
  r = run("sweep --config bad2.toml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("phi"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "sw"));
  write("bad3.toml", "[sweep]\nmode = \"random\"\n");
  r = run("sweep --config bad3.toml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("sweep.mode"), std::string::npos) << r.err;
}
