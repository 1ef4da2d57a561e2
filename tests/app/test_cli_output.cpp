// What the command line writes besides results: --write-config templates that read
// back as the same inputs, -q and -v, and the time stamps of log lines when stderr is
// not a terminal (none on a terminal).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "cli_fixture.hpp"

namespace {
const std::string kShort = "simulate --phi 0 --dx 0.25 --cycles 1";
const std::regex kStamp(R"(^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}[+-]\d\d:\d\d \S)");

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) v.push_back(l);
  return v;
}
}  // namespace

TEST_F(Cli, WriteConfigWritesEveryParameterAndReadsBackAsTheSameInputs) {
  for (const std::string args : {std::string("--phi 0.3 --depth 0.25 --mu-s 0.4 --cycles 4 --full"),
                                 std::string("--groove-width 0.2 --nx 2 --integrator explicit"),
                                 std::string("--pext 0.006 --snapshot-u 0.01,0.02 --out r.h5")}) {
    const Result w = run("simulate " + args + " --write-config t.toml");
    ASSERT_EQ(w.status, 0) << args << "\n" << w.err;
    EXPECT_TRUE(w.out.empty()) << w.out;
    const std::string toml = slurp((dir_ / "t.toml").string());
    // every parameter of --help, in its group's table, after a comment with its unit
    const Result help = run("simulate --help");
    const std::regex flag(R"(\n  --([a-z][\w-]*))");
    for (auto it = std::sregex_iterator(help.out.begin(), help.out.end(), flag);
         it != std::sregex_iterator(); ++it) {
      const std::string name = (*it)[1];
      if (name == "help" || name == "config" || name == "write-config" || name == "threads") continue;
      EXPECT_TRUE(std::regex_search(toml, std::regex("\n#? ?" + name + " = "))) << name << " missing:\n" << toml;
    }
    EXPECT_NE(toml.find("[length]\ndx = "), std::string::npos) << toml;
    EXPECT_NE(toml.find("\n[friction]\n"), std::string::npos) << toml;
    EXPECT_EQ(files(), 1u) << "--write-config runs nothing";
    const Result a = run("simulate " + args + " --check"), b = run("simulate --config t.toml --check");
    ASSERT_EQ(b.status, 0) << b.err << toml;
    EXPECT_EQ(nlohmann::json::parse(a.out), nlohmann::json::parse(b.out)) << args;
    fs::remove(dir_ / "t.toml");
  }
  // the other commands that take --config
  for (const std::string cmd : {std::string("theory --pext 0.006 --depth 0.3 --json"),
                                std::string("optimize --target-mu 0.25 --json --out d.json")}) {
    ASSERT_EQ(run(cmd + " --write-config t.toml").status, 0) << cmd;
    EXPECT_FALSE(fs::exists(dir_ / "d.json"));
    const std::string verb = cmd.substr(0, cmd.find(' '));
    const Result a = run(cmd), b = run(verb + " --config t.toml --json" + (verb == "optimize" ? " --out e.json" : ""));
    ASSERT_EQ(b.status, 0) << b.err << slurp((dir_ / "t.toml").string());
    auto j1 = nlohmann::json::parse(a.out), j2 = nlohmann::json::parse(b.out);
    for (auto* j : {&j1, &j2}) j->erase("reduced_seconds"), j->erase("out");
    EXPECT_EQ(j1, j2) << cmd;
    fs::remove(dir_ / "t.toml");
  }
}

TEST_F(Cli, QuietLeavesOnlyTheResult) {
  for (const std::string q : {"-q " + kShort, kShort + " --quiet"}) {
    const Result r = run(q);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << q << ":\n" << r.err;
    EXPECT_NE(r.out.find("mu_M"), std::string::npos) << r.out;
  }
  const Result bad = run("-q " + kShort + " --pext -1");  // errors still come
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("pext"), std::string::npos);
  EXPECT_EQ(run("-q -v " + kShort).status, 2) << "-q and -v exclude one another";
}

TEST_F(Cli, LogLinesAreStampedInALogAndVerboseSaysMore) {
  const Result r = run(kShort);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto normal = lines(r.err);
  ASSERT_GE(normal.size(), 3u) << r.err;  // mesh, relaxation, integrator
  for (const auto& l : normal) EXPECT_TRUE(std::regex_search(l, kStamp)) << l;
  const Result v = run("-v " + kShort);
  ASSERT_EQ(v.status, 0) << v.err;
  const auto verbose = lines(v.err);
  EXPECT_GT(verbose.size(), normal.size() + 20) << v.err;  // the resolved inputs, the counters
  EXPECT_NE(v.err.find("input mu_s = 0.38"), std::string::npos) << v.err;
  EXPECT_NE(v.err.find("implicit: {\"accepted\""), std::string::npos) << v.err;
  for (const auto& l : verbose) EXPECT_TRUE(std::regex_search(l, kStamp)) << l;
  EXPECT_EQ(r.out.substr(r.out.find("mu_M")), v.out.substr(v.out.find("mu_M"))) << "-v changes stderr only";
}

TEST_F(Cli, ATerminalGetsNoTimeStamps) {
  if (std::system("command -v script >/dev/null") != 0) GTEST_SKIP() << "no script(1) for a terminal";
  // script(1) runs the command on a pseudo-terminal (stdout and stderr both).
  const std::string cmd = "cd '" + dir_.string() + "' && script -qec \"'" GROOVE_BINARY "' " + kShort +
                          "\" /dev/null > tty.txt 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string out = slurp((dir_ / "tty.txt").string());
  EXPECT_NE(out.find("relaxation:"), std::string::npos) << out;
  for (const auto& l : lines(out)) EXPECT_FALSE(std::regex_search(l, kStamp)) << l;
}
