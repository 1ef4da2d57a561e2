// Independent runs side by side: the two meshes of --error-estimate, the cases of
// a sweep (--jobs) and the runs of a round of optimize --verify give the digits of
// the same runs one at a time, on any thread count; SIGINT stops every running run
// with its checkpoint, and the same command resumes them to the uninterrupted result.
#include <signal.h>

#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_fixture.hpp"

namespace {

nlohmann::json json(const Result& r) { return nlohmann::json::parse(r.out); }

std::string readIndex(const fs::path& csv) {
  std::ifstream f(csv);
  return {std::istreambuf_iterator<char>(f), {}};
}

// The index without the wall-time column: what was computed, not how fast.
std::string computed(const fs::path& csv) {
  std::stringstream in(readIndex(csv)), out;
  int wall = -1;
  for (std::string line; std::getline(in, line);) {
    std::stringstream cells(line);
    int k = 0;
    for (std::string cell; std::getline(cells, cell, ','); ++k) {
      if (wall < 0 && cell == "wall_s") wall = k;
      if (k != wall) out << cell << ',';
    }
    out << '\n';
  }
  return out.str();
}

// Two cases of a few seconds each (the grooved H/4 block, 3 bulk slips), with
// checkpoints every 0.1 s so that a test can see that both are stepping.
const char* kTwoCases = R"([sweep]
mode = "grid"
out = "sw"
[base]
nx = 1
depth = 0.5
dx = 0.25
cycles = 3
checkpoint-every = 0.1
[grid]
phi = [0.5, 0.4]
)";

int countFiles(const fs::path& dir, const std::string& ending) {
  int n = 0;
  if (fs::exists(dir))
    for (auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      n += name.size() >= ending.size() && name.compare(name.size() - ending.size(), ending.size(), ending) == 0;
    }
  return n;
}

}  // namespace

TEST_F(Cli, ErrorEstimateMeshesSideBySideGiveTheDigitsOfOneAtATime) {
  const std::string est = "simulate --phi 0 --dx 0.25 --cycles 3 --error-estimate --json";
  const Result one = run(est + " --threads 1"), two = run(est + " --threads 2");
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(two.status, 0) << two.err;
  const auto a = json(one), b = json(two);
  ASSERT_TRUE(a["mu_M"].is_number() && a["mu_M_error"].is_number());
  for (const char* k : {"mu_M", "S_c", "mu_M_error", "S_c_error", "steps"}) EXPECT_EQ(a[k], b[k]) << k;
  EXPECT_EQ(a["error_estimate"]["mu_M_second"], b["error_estimate"]["mu_M_second"]);
  // On two threads the meshes ran side by side, one thread each.
  EXPECT_EQ(a["threads"]["openmp"].get<int>(), 1);
  EXPECT_EQ(b["threads"]["openmp"].get<int>(), 1);
  EXPECT_EQ(b["threads"]["limit"].get<int>(), 2);
}

TEST_F(Cli, SweepJobsGiveTheDigitsOfTheSerialSweep) {
  write("sw.toml", kTwoCases);
  const Result serial = run("sweep --config sw.toml --out serial --jobs 1 --threads 1");
  ASSERT_EQ(serial.status, 0) << serial.err;
  for (const char* jobs : {"--jobs 2 --threads 2", "--jobs 0 --threads 3", "--jobs 1 --threads 2"}) {
    fs::remove_all(dir_ / "side");
    const Result side = run(std::string("sweep --config sw.toml --out side ") + jobs);
    ASSERT_EQ(side.status, 0) << side.err;
    EXPECT_EQ(computed(dir_ / "serial" / "index.csv"), computed(dir_ / "side" / "index.csv")) << jobs;
  }
  EXPECT_NE(readIndex(dir_ / "serial" / "index.csv").find(",done,"), std::string::npos);
}

TEST_F(Cli, SigintInAConcurrentSweepResumesToTheUninterruptedResult) {
  write("sw.toml", kTwoCases);
  ASSERT_EQ(run("sweep --config sw.toml --out ref --jobs 1").status, 0);
  const pid_t pid = spawn(dir_, "sweep --config sw.toml --jobs 2 --threads 2");
  ASSERT_GT(pid, 0);
  // Both cases step once both have written a checkpoint.
  const auto t0 = std::chrono::steady_clock::now();
  while (countFiles(dir_ / "sw" / "runs", ".h5.ckpt") < 2 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "SIGINT must end the sweep cleanly";
  ASSERT_EQ(WEXITSTATUS(status), 128 + SIGINT) << "the sweep finished before SIGINT came: "
                                               << slurp((dir_ / "spawn.log").string());
  EXPECT_EQ(countFiles(dir_ / "sw" / "runs", ".h5.ckpt"), 2) << "both running cases keep a checkpoint";
  EXPECT_EQ(countFiles(dir_ / "sw" / "runs", ".h5"), 0);
  EXPECT_FALSE(fs::exists(dir_ / "sw" / "index.csv"));

  const Result resumed = run("sweep --config sw.toml --jobs 2 --threads 2");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(countFiles(dir_ / "sw" / "runs", ".h5.ckpt"), 0);
  EXPECT_EQ(computed(dir_ / "ref" / "index.csv"), computed(dir_ / "sw" / "index.csv"));
}

// optimize --verify on a fast mesh (uniform H/6, error bar from H/8): the design,
// its FEM mu_M and error bar do not depend on the threads; SIGINT during a round
// leaves runs that the same command finishes into the same design.
const std::string kVerify = "optimize --verify --target-mu 0.27 --dx 0.16666666666666666 --grading 1 "
                            "--error-dx 0.125 --cycles 4 --json";
const std::string kVerifyLog = kVerify.substr(0, kVerify.size() - 7);  // progress lines on stderr

TEST_F(Cli, OptimizeVerifyFindsTheSameDesignOnAnyThreadCount) {
  const Result one = run(kVerify + " --threads 1 --cache-dir c1 --out d1.json");
  const Result two = run(kVerify + " --threads 2 --cache-dir c2 --out d2.json");
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(two.status, 0) << two.err;
  const auto a = json(one), b = json(two);
  for (const char* k : {"design", "mu_M_fem", "mu_M_fem_error", "evaluations", "rounds", "converged"})
    EXPECT_EQ(a[k], b[k]) << k;
  EXPECT_TRUE(a["mu_M_fem_error"].is_number());
  EXPECT_GE(a["evaluations"].get<int>(), 2) << "round 1 evaluates a bracketing pair";
}

TEST_F(Cli, SigintInOptimizeVerifyResumesToTheUninterruptedDesign) {
  const Result ref = run(kVerify + " --threads 2 --cache-dir ref --out ref.json");
  ASSERT_EQ(ref.status, 0) << ref.err;
  // -v: the cases' stage lines; their memory plans come just before their pushes, so a
  // SIGINT then finds round 1's runs pushing (earlier, under load, it found them
  // still meshing, with nothing to checkpoint yet).
  const pid_t pid = spawn(dir_, kVerifyLog + " -v --threads 2 --cache-dir run --out run.json");
  ASSERT_GT(pid, 0);
  waitFor(dir_, {"memory: about"}, 400);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "SIGINT must end optimize cleanly";
  ASSERT_EQ(WEXITSTATUS(status), 128 + SIGINT) << "optimize finished before SIGINT came";
  EXPECT_FALSE(fs::exists(dir_ / "run.json")) << "no design before the loop is done";
  EXPECT_GE(countFiles(dir_ / "run" / "runs", ".h5.ckpt"), 1) << "the running runs keep checkpoints";

  const Result resumed = run(kVerify + " --threads 2 --cache-dir run --out run.json");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  const auto a = json(ref), b = json(resumed);
  for (const char* k : {"design", "mu_M_fem", "mu_M_fem_error", "evaluations", "rounds"}) EXPECT_EQ(a[k], b[k]) << k;
}
