// Checkpoint and restart, determinism: a run killed with SIGKILL and resumed
// gives the run that was never killed; SIGTERM writes a checkpoint and stops;
// the same inputs give the same bytes; the thread count does not change mu_M, and
// the solver runs on the threads asked for.
#include <hdf5.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_fixture.hpp"
#include "groove/core/parameter.hpp"
#include "groove/runfile/checkpoint.hpp"
#include "groove/runfile/run_file.hpp"

namespace {

// A tiny grooved run: ~4,000 implicit steps, a few seconds; checkpoints every 0.1 s.
const std::string kBase = "simulate --phi 0.5 --depth 0.5 --nx 1 --dx 0.25 --cycles 3";
const std::string kRun = kBase + " --checkpoint-every 0.1";

double summary(const fs::path& f, const char* name) {
  return std::get<double>(groove::readAttribute(f.string(), "/summary", name));
}

// Returns once the spawned run steps (it has named its integrator on stderr; stepping
// follows within microseconds) and then `ms` more milliseconds: a signal sent at a
// fixed time after the start raced the meshing and relaxation (where a signal ends
// the run with nothing to resume) on a loaded machine, and the end of a fast run.
void waitUntilStepping(const fs::path& dir, int ms) { waitFor(dir, {"TR-BDF2", "explicit dt"}, ms); }

// The steps a checkpoint holds; every time it exists it must be a complete one.
long checkpointSteps(const fs::path& f) {
  if (!fs::exists(f)) return -1;
  try {
    return long(groove::readCheckpoint(f.string()).integer("loop.steps"));
  } catch (const groove::ParameterError& e) {
    if (!fs::exists(f)) return -1;  // removed at the end of the run, between the two calls
    ADD_FAILURE() << "a checkpoint a reader could see is not complete: " << e.what();
    return -1;
  }
}

void zeroWallTime(const fs::path& f) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t file = H5Fopen(f.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  // Through the group: HDF5 1.10 cannot write an attribute in dense storage
  // opened with H5Aopen_by_name ("can't locate open attribute").
  const hid_t group = H5Gopen2(file, "/summary", H5P_DEFAULT);
  const hid_t attr = H5Aopen(group, "wall_s", H5P_DEFAULT);
  ASSERT_GE(attr, 0);
  const double zero = 0;
  EXPECT_GE(H5Awrite(attr, H5T_NATIVE_DOUBLE, &zero), 0);
  H5Aclose(attr);
  H5Gclose(group);
  H5Fclose(file);
}

}  // namespace

// Runs `args` whole, and killed after 900 steps then resumed: the same trace.
class KilledRun : public Cli {
 protected:
  void expectResumesExactly(const std::string& args);
};

void KilledRun::expectResumesExactly(const std::string& args) {
  const Result ref = run(args + " --out ref.h5");
  ASSERT_EQ(ref.status, 0) << ref.err;
  EXPECT_FALSE(fs::exists(dir_ / "ref.h5.ckpt")) << "a finished run removes its checkpoint";

  const pid_t pid = spawn(dir_, args + " --out run.h5");
  ASSERT_GT(pid, 0);
  const fs::path ckpt = dir_ / "run.h5.ckpt";
  const auto t0 = std::chrono::steady_clock::now();
  while (checkpointSteps(ckpt) < 900 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed";
  ASSERT_FALSE(fs::exists(dir_ / "run.h5")) << "no run file before the run is complete";
  const long at = checkpointSteps(ckpt);
  ASSERT_GE(at, 900);

  const Result resumed = run(args + " --resume run.h5");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming"), std::string::npos) << resumed.err;
  EXPECT_FALSE(fs::exists(ckpt));
  const double mu_ref = summary(dir_ / "ref.h5", "mu_M"), mu = summary(dir_ / "run.h5", "mu_M");
  ASSERT_TRUE(std::isfinite(mu_ref));
  EXPECT_LE(std::abs(mu - mu_ref), 1e-10 * std::abs(mu_ref)) << "resumed from step " << at;
  // Not only mu_M: the whole trace, sample for sample.
  for (const char* d : {"/timeseries/t", "/timeseries/FT_FN", "/timeseries/S_tilde", "/events/mu_peak"}) {
    const auto a = groove::readDataset((dir_ / "ref.h5").string(), d);
    const auto b = groove::readDataset((dir_ / "run.h5").string(), d);
    EXPECT_EQ(a, b) << d;
  }
}

TEST_F(KilledRun, ResumedEqualsTheRunNeverKilled) { expectResumesExactly(kRun); }

// With the cache full the run reaches rungs from their neighbours' factorizations;
// the checkpoint keeps what each rung has spent, so the resumed run decides alike.
TEST_F(KilledRun, ThatReachesRungsResumesExactly) { expectResumesExactly(kRun + " --cache 3 --reach 2"); }

TEST_F(Cli, SigtermWritesACheckpointAndStops) {
  const Result ref = run(kRun + " --out ref.h5");
  ASSERT_EQ(ref.status, 0) << ref.err;
  const pid_t pid = spawn(dir_, kBase + " --checkpoint-every 0 --out run.h5");
  ASSERT_GT(pid, 0);
  waitUntilStepping(dir_, 150);  // the run steps for about a second
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "SIGTERM must end the run cleanly";
  ASSERT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << "the run finished before SIGTERM came";
  EXPECT_FALSE(fs::exists(dir_ / "run.h5"));
  ASSERT_GT(checkpointSteps(dir_ / "run.h5.ckpt"), 0);
  const Result resumed = run(kBase + " --checkpoint-every 0 --resume run.h5");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  // The checkpoint waits for the next boundary (100 steps at most), so this too is
  // the run that was never stopped.
  const double mu_ref = summary(dir_ / "ref.h5", "mu_M"), mu = summary(dir_ / "run.h5", "mu_M");
  EXPECT_LE(std::abs(mu - mu_ref), 1e-10 * mu_ref);
}

TEST_F(Cli, ResumeAloneTakesEveryInputFromTheCheckpoint) {
  const Result ref = run(kRun + " --out ref.h5");
  ASSERT_EQ(ref.status, 0) << ref.err;
  const pid_t pid = spawn(dir_, kBase + " --checkpoint-every 0 --out run.h5");
  waitUntilStepping(dir_, 150);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_EQ(WEXITSTATUS(status), 128 + SIGINT) << "the run finished before SIGINT came";
  // A flag given must still be the checkpoint's; one that is changes nothing.
  const Result other = run("simulate --resume run.h5 --depth 0.25");
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("depth"), std::string::npos) << other.err;
  EXPECT_FALSE(fs::exists(dir_ / "run.h5"));
  const Result resumed = run("simulate --resume run.h5");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming"), std::string::npos) << resumed.err;
  const double mu_ref = summary(dir_ / "ref.h5", "mu_M"), mu = summary(dir_ / "run.h5", "mu_M");
  ASSERT_TRUE(std::isfinite(mu_ref));
  EXPECT_EQ(mu, mu_ref) << "the run never stopped: every digit";
  // The report's digits too (the wall time aside).
  EXPECT_EQ(ref.out.substr(ref.out.find("cycles")), resumed.out.substr(resumed.out.find("cycles")));
  for (const char* p : {"phi", "depth", "nx", "dx", "cycles"})
    EXPECT_EQ(groove::readAttribute((dir_ / "ref.h5").string(), "/parameters", p),
              groove::readAttribute((dir_ / "run.h5").string(), "/parameters", p)) << p;
}

TEST_F(Cli, ResumeRefusesAnotherRunsInputs) {
  const pid_t pid = spawn(dir_, kBase + " --checkpoint-every 0 --out run.h5");
  waitUntilStepping(dir_, 150);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_EQ(WEXITSTATUS(status), 128 + SIGINT);
  const Result other = run(kBase + " --checkpoint-every 0 --pext 0.006 --resume run.h5");
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("resume"), std::string::npos) << other.err;
  EXPECT_NE(other.err.find("pext"), std::string::npos) << other.err;
  EXPECT_FALSE(fs::exists(dir_ / "run.h5"));
  const Result missing = run(kRun + " --resume nothing.h5");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("resume"), std::string::npos) << missing.err;
  write("junk.h5.ckpt", "not a checkpoint");
  const Result junk = run(kRun + " --resume junk.h5");
  EXPECT_EQ(junk.status, 2);
  EXPECT_NE(junk.err.find("not an HDF5 file"), std::string::npos) << junk.err;
  EXPECT_FALSE(fs::exists(dir_ / "junk.h5"));
}

TEST_F(Cli, SameInputsGiveTheSameBytes) {
  ASSERT_EQ(run(kRun + " --out run.h5").status, 0);
  fs::rename(dir_ / "run.h5", dir_ / "first.h5");
  ASSERT_EQ(run(kRun + " --out run.h5").status, 0);
  zeroWallTime(dir_ / "first.h5");
  zeroWallTime(dir_ / "run.h5");
  const std::string a = slurp((dir_ / "first.h5").string()), b = slurp((dir_ / "run.h5").string());
  ASSERT_GT(a.size(), 1000u);
  std::size_t first = 0;
  while (first < std::min(a.size(), b.size()) && a[first] == b[first]) ++first;
  EXPECT_TRUE(a == b) << "run files of the same inputs differ beyond the wall time (sizes "
                      << a.size() << ", " << b.size() << "; first difference at byte " << first << ")";
}

TEST_F(Cli, ThreadCountDoesNotChangeMuM) {
  // OpenMP and BLAS thread counts both vary (the solver pins BLAS to one thread).
  const std::string args = "' simulate --phi 0.5 --depth 0.5 --nx 1 --dx 0.25 --cycles 3 --out ";
  const std::string cmd = "cd '" + dir_.string() + "' && OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 '" +
                          GROOVE_BINARY + args + "t1.h5 >/dev/null 2>&1 && OMP_NUM_THREADS=2 '" +
                          GROOVE_BINARY + args + "t2.h5 >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const double m1 = summary(dir_ / "t1.h5", "mu_M"), m2 = summary(dir_ / "t2.h5", "mu_M");
  ASSERT_TRUE(std::isfinite(m1));
  EXPECT_LE(std::abs(m1 - m2), 1e-9 * std::abs(m1)) << m1 << " vs " << m2;
}

TEST_F(Cli, TheSolverRunsOnTheRequestedThreads) {
  // gmsh sets OpenMP's thread count to its own (1) when it meshes: every solver loop
  // after the mesh then ran on one thread. And main() caps every OpenMP team
  // (CHOLMOD asks for 4 whatever OMP_NUM_THREADS says) at the thread count.
  for (const int n : {1, 2, 3}) {
    const std::string cmd = "cd '" + dir_.string() + "' && env -u OMP_THREAD_LIMIT OMP_NUM_THREADS=" +
                            std::to_string(n) + " '" + GROOVE_BINARY +
                            "' simulate --phi 0 --dx 0.5 --max-steps 3 --json > t.json 2>/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const auto j = nlohmann::json::parse(slurp((dir_ / "t.json").string()));
    EXPECT_EQ(j["threads"]["openmp"].get<int>(), n);
    EXPECT_EQ(j["threads"]["limit"].get<int>(), n);
  }
}

// main() starts the process again with malloc asking for transparent huge pages
// (fine meshes fault their factorizations in a third as fast without), unless the
// caller's GLIBC_TUNABLES says otherwise.
TEST_F(Cli, HugePagesAreAskedForUnlessTheCallerSaysNo) {
  for (const std::string tunables : {"", "glibc.malloc.hugetlb=0"}) {
    const std::string cmd = "cd '" + dir_.string() + "' && env -u GLIBC_TUNABLES " +
                            (tunables.empty() ? "" : "GLIBC_TUNABLES=" + tunables + " ") + "'" + GROOVE_BINARY +
                            "' simulate --phi 0 --dx 0.5 --max-steps 3 --json > t.json 2>/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const auto j = nlohmann::json::parse(slurp((dir_ / "t.json").string()));
    EXPECT_EQ(j["huge_pages"].get<bool>(), tunables.empty()) << tunables;
  }
}

TEST_F(Cli, ExplicitRunResumesExactly) {
  // The reference integrator checkpoints every step's state the same way.
  const std::string ex = "simulate --integrator explicit --phi 0 --dx 0.25 --max-steps 40000 --checkpoint-every 0";
  ASSERT_EQ(run(ex + " --out ref.h5").status, 0);
  const pid_t pid = spawn(dir_, ex + " --out run.h5");
  waitUntilStepping(dir_, 300);  // 40,000 steps take a few seconds
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << "the run finished before SIGTERM came";
  ASSERT_EQ(run(ex + " --resume run.h5").status, 0);
  EXPECT_EQ(groove::readDataset((dir_ / "ref.h5").string(), "/timeseries/FT_FN"),
            groove::readDataset((dir_ / "run.h5").string(), "/timeseries/FT_FN"));
}

TEST_F(Cli, ErrorEstimateResumesItsSecondMesh) {
  // dx 0.375: its coarser partner would be too coarse, so the second mesh is the finer
  // dx 0.25, the longer run (about 1.5 s), which SIGTERM interrupts; on one thread it
  // runs after the first mesh, on two beside it.
  const std::string est = "simulate --phi 0 --dx 0.375 --cycles 3 --error-estimate --checkpoint-every 0";
  const Result ref = run(est + " --out ref.h5");
  ASSERT_EQ(ref.status, 0) << ref.err;
  const pid_t pid = spawn(dir_, est + " --out run.h5");
  waitFor(dir_, {"[error-estimate mesh] implicit TR-BDF2"}, 300);
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << "the run finished before SIGTERM came";
  EXPECT_FALSE(fs::exists(dir_ / "run.h5"));
  const long first = checkpointSteps(dir_ / "run.h5.ckpt"), second = checkpointSteps(dir_ / "run.h5.ckpt.second");
  EXPECT_GT(first, 0) << "the first mesh's finished run is kept";
  ASSERT_GT(second, 0) << "the second mesh stopped with a checkpoint";

  const Result resumed = run(est + " --resume run.h5");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_FALSE(fs::exists(dir_ / "run.h5.ckpt"));
  EXPECT_FALSE(fs::exists(dir_ / "run.h5.ckpt.second"));
  for (const char* k : {"mu_M", "mu_M_second", "mu_M_error", "steps"})
    EXPECT_TRUE(groove::readAttribute((dir_ / "ref.h5").string(), "/summary", k) ==
                groove::readAttribute((dir_ / "run.h5").string(), "/summary", k)) << k;
  EXPECT_TRUE(std::isfinite(summary(dir_ / "run.h5", "mu_M_second")));
  EXPECT_EQ(groove::readDataset((dir_ / "ref.h5").string(), "/timeseries/FT_FN"),
            groove::readDataset((dir_ / "run.h5").string(), "/timeseries/FT_FN"));
}

TEST_F(Cli, SignalDuringTheRelaxationEndsTheRunCleanly) {
  // Uniform H/12: the relaxation takes about 1.5 s after the mesh line.
  const pid_t pid = spawn(dir_, "simulate --phi 0 --dx 0.0833333 --out run.h5");
  waitFor(dir_, {"mesh:"}, 0);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "SIGINT must end the run cleanly, not kill it";
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT);
  std::ifstream log(dir_ / "spawn.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("before the push started"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(dir_ / "run.h5"));
  EXPECT_FALSE(fs::exists(dir_ / "run.h5.ckpt"));
}
