// The bad-input catalogue: every flag of every subcommand (read from its --help,
// so a new flag is covered the day it is added) and every config key, tried with
// values of the wrong type, NaN, infinities, values that overflow, huge values
// and missing values; malformed and truncated TOML; unreadable and unwritable
// paths. Each bad input must give exit status 2 and a message on stderr naming
// the parameter, and create no file. A huge value that is in range may be
// accepted (exit 0), never anything else.
#include <fcntl.h>

#include <cstdio>
#include <iostream>
#include <regex>
#include <set>
#include <sstream>

#include "cli_fixture.hpp"
#include "command.hpp"

namespace {

struct Flag {
  std::string name, type;  // type: FLOAT, INT, TEXT, FILE, RUN, or "" (a boolean flag)
};

// Base arguments that make each subcommand valid and cheap; the flag under test
// is appended (CLI11 refuses a repeated option, so the base sets no flag that is
// tried: the skipped ones).
struct Command {
  std::string name, base;
  std::set<std::string> skip;  // flags that do work rather than take values
};

const Command kCommands[] = {
    {"theory", "theory", {"help", "simulate", "until-periodic", "json"}},
    {"mesh", "mesh --out m.msh", {"help", "half", "json", "out"}},
    {"simulate", "simulate --check", {"help", "full", "no-periodic-stop", "error-estimate", "json", "check"}},
    {"optimize", "optimize", {"help", "verify", "json"}},
    {"calibrate", "calibrate --table t.csv", {"help", "use-errors", "allow-flat", "per-pressure", "json", "table", "runs"}},
    {"sweep", "sweep --dry-run", {"help", "dry-run", "json"}},
};

// Enumerations and paths: the one value each must refuse.
const std::map<std::string, std::string> kTextBad = {
    {"integrator", "bogus"},      {"objective", "bogus"},      {"fit", "bogus"},
    {"loss", "bogus"},            {"msh-version", "9.9"},      {"start", "bogus"},
    {"snapshot-u", "0.1,abc"},    {"shard", "3/2"},          {"face-solver", "bogus"},
    {"relax-plate", "bogus"},     {"relax-friction", "bogus"}, {"normal-contact", "bogus"},
    // under a regular file: no directory can be made there, even by root
    {"out", "t.csv/x"},           {"mesh-out", "t.csv/x.msh"}, {"plot", "t.csv/x.png"},
    {"checkpoint", "t.csv/x.ckpt"}, {"cache-dir", "t.csv/cache"},
    {"calibration", "/no/such/alpha.json"}, {"config", "/no/such/config.toml"},
    {"write-config", "t.csv/x.toml"}, {"mesh", "/no/such/block.msh"},
    {"resume", "/no/such/run.h5"}, {"table", "/no/such/t.csv"}, {"runs", "/no/such/run.h5"}};

std::vector<Flag> flags(const std::string& help) {
  std::vector<Flag> out;
  std::regex re(R"(^\s+(?:-\w,)?--([A-Za-z0-9_-]+)(?: ([A-Z]+))?)");
  std::istringstream in(help);
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, re)) out.push_back({m[1], m[2]});
  }
  return out;
}

// `groove ARGS` in this process (a process start costs 0.35 s of library
// loading; the catalogue makes over a thousand calls): the words of args split
// as a shell would for plain and '...' quoted words, run in dir, stdout and
// stderr captured.
Result callGroove(const fs::path& dir, const std::string& args) {
  std::vector<std::string> words{"groove"};
  std::string w;
  bool quoted = false, any = false;
  for (char c : args) {
    if (c == '\'') { quoted = !quoted; any = true; continue; }
    if (c == ' ' && !quoted) {
      if (any || !w.empty()) words.push_back(w);
      w.clear();
      any = false;
      continue;
    }
    w += c;
  }
  if (any || !w.empty()) words.push_back(w);
  std::vector<char*> argv;
  for (auto& x : words) argv.push_back(x.data());
  argv.push_back(nullptr);

  const fs::path here = fs::current_path();
  fs::current_path(dir);
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const int saved_out = dup(1), saved_err = dup(2);
  const int fo = open(".stdout", O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int fe = open(".stderr", O_WRONLY | O_CREAT | O_TRUNC, 0644);
  dup2(fo, 1);
  dup2(fe, 2);
  int status;
  try {
    status = groove::app::runGroove(int(words.size()), argv.data());
  } catch (...) {
    status = -1;  // an exception out of the command line is a finding too
  }
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  dup2(saved_out, 1);
  dup2(saved_err, 2);
  close(saved_out);
  close(saved_err);
  close(fo);
  close(fe);
  auto slurp = [](const char* p) {
    std::ifstream f(p);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  Result r{status, slurp(".stdout"), slurp(".stderr")};
  fs::current_path(here);
  return r;
}

}  // namespace

class BadInput : public Cli, public ::testing::WithParamInterface<Command> {
 protected:
  void SetUp() override {
    Cli::SetUp();
    write("t.csv", "pext,phi,depth,L,mu_M,S_c\n0.003,0.5,0.5,4,0.25,0.5\n0.003,0.25,0.1,4,0.3,0.7\n"
                   "0.006,0.5,0.5,4,0.22,0.4\n");
    write("sw.toml", "[sweep]\nmode = \"grid\"\n[base]\ndx = 0.25\ncycles = 1\n[grid]\nphi = [0.5]\n");
    if (GetParam().name == "sweep") {
      base_ = GetParam().base + " --config sw.toml";
    } else {
      base_ = GetParam().base;
    }
    before_ = files();
  }

  // One bad input: exit 2, the parameter named, no new file.
  void expectRefused(const std::string& args, const std::string& param) {
    const Result r = callGroove(dir_, base_ + " " + args);
    const std::string what = GetParam().name + " " + args;
    EXPECT_EQ(r.status, 2) << what << "\n" << r.err;
    EXPECT_NE(r.err.find(param), std::string::npos) << what << ": the message does not name '" << param << "':\n" << r.err;
    EXPECT_EQ(files(), before_) << what << " created a file";
    clean();
  }
  void clean() {  // what a wrongly accepted input wrote, so that the next check stands alone
    for (auto& e : fs::directory_iterator(dir_)) {
      const std::string n = e.path().filename().string();
      if (n != "t.csv" && n != "sw.toml" && n != "c.toml" && n[0] != '.') fs::remove_all(e.path());
    }
  }
  // A value that may be in range: accepted or refused, nothing else.
  void expectAcceptedOrRefused(const std::string& args, const std::string& param) {
    const Result r = callGroove(dir_, base_ + " " + args);
    const std::string what = GetParam().name + " " + args;
    EXPECT_TRUE(r.status == 0 || r.status == 2) << what << ": exit " << r.status << "\n" << r.err;
    if (r.status == 2) {
      EXPECT_NE(r.err.find(param), std::string::npos) << what << ":\n" << r.err;
      EXPECT_EQ(files(), before_) << what << " created a file";
    }
    clean();
  }
  std::string base_;
  std::size_t before_ = 0;
};

TEST_P(BadInput, EveryFlag) {
  const Command& c = GetParam();
  const Result help = callGroove(dir_, c.name + " --help");
  ASSERT_EQ(help.status, 0);
  const auto fl = flags(help.out);
  ASSERT_GT(fl.size(), 3u) << help.out;
  for (const Flag& f : fl) {
    if (c.skip.count(f.name)) continue;
    const std::string flag = "--" + f.name;
    if (f.type.empty()) {  // a boolean flag takes no value
      expectRefused(flag + "=maybe", f.name);
      continue;
    }
    expectRefused(flag, f.name);  // the value missing
    if (f.type == "FLOAT") {
      // wrong type, NaN, infinite, overflowing, empty, huge (beyond the supported 1e100)
      for (const char* v : {"abc", "nan", "-inf", "1e999", "''", "1e300"}) expectRefused(flag + " " + v, f.name);
      expectAcceptedOrRefused(flag + " -1e99", f.name);  // huge but representable
    } else if (f.type == "INT") {
      for (const char* v : {"abc", "2.5", "nan", "99999999999999999999", "''"}) expectRefused(flag + " " + v, f.name);
      expectAcceptedOrRefused(flag + " 2147483647", f.name);
    } else {
      auto bad = kTextBad.find(f.name);
      ASSERT_NE(bad, kTextBad.end()) << c.name << " --" << f.name << ": add its bad value to the catalogue";
      expectRefused(flag + " '" + bad->second + "'", f.name);
    }
  }
}

TEST_P(BadInput, EveryConfigKey) {
  const Command& c = GetParam();
  if (c.name == "sweep") GTEST_SKIP() << "sweep files: tests/app/test_sweep.cpp";
  const auto fl = flags(callGroove(dir_, c.name + " --help").out);
  for (const Flag& f : fl) {
    if (c.skip.count(f.name) || f.name == "config" || f.type == "TEXT" || f.type == "FILE" || f.type == "RUN")
      continue;
    auto tryValue = [&](const std::string& v, bool must_refuse) {
      write("c.toml", f.name + " = " + v + "\n");
      ++before_;
      if (must_refuse) expectRefused("--config c.toml", f.name);
      else expectAcceptedOrRefused("--config c.toml", f.name);
      fs::remove(dir_ / "c.toml");
      --before_;
    };
    tryValue("\"abc\"", true);
    tryValue("[1, 2]", true);
    tryValue("{ a = 1 }", true);
    if (f.type == "FLOAT") {
      for (const char* v : {"nan", "inf", "-inf"}) tryValue(v, true);
      tryValue("1e300", false);
    } else if (f.type == "INT") {
      for (const char* v : {"2.5", "1e300", "nan"}) tryValue(v, true);
    } else {
      tryValue("1", true);  // a boolean given as a number
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Commands, BadInput, ::testing::ValuesIn(kCommands),
                         [](const auto& info) { return info.param.name; });

TEST_F(Cli, MalformedAndTruncatedToml) {
  const std::string good = "pext = 0.003\n[design]\nphi = 0.5\ndepth = 0.25\n[material]\nnu = 0.34\n";
  for (const char* bad : {"pext = \n", "[material\nnu = 0.3\n", "pext = 0.003\npext = 0.004\n",
                          "\x01\xff\xfe garbage", "pext = 0.003 0.004\n", "[[design]]\nphi = 0.5\n",
                          "unknown_key = 1\n", "[unknown_table]\nx = 1\n",
                          "'' = 1\n" /* found by the fuzz target */}) {
    write("c.toml", bad);
    const Result r = callGroove(dir_, "simulate --check --config c.toml");
    EXPECT_EQ(r.status, 2) << bad << "\n" << r.err;
    EXPECT_NE(r.err.find("c.toml"), std::string::npos) << bad << ": the message does not name the file\n" << r.err;
  }
  // Every truncation of a good file is either still a good file or refused cleanly.
  for (std::size_t n = 0; n < good.size(); ++n) {
    write("c.toml", good.substr(0, n));
    const Result r = callGroove(dir_, "simulate --check --config c.toml");
    EXPECT_TRUE(r.status == 0 || r.status == 2) << "cut at " << n << ": exit " << r.status;
    if (r.status == 2) {
      EXPECT_NE(r.err.find("parameter"), std::string::npos) << r.err;
    }
  }
}

TEST_F(Cli, UnreadableAndUnwritablePaths) {
  if (::geteuid() == 0) {
    // root reads and writes through permission bits: only missing paths and
    // directories in the way can be tried.
    fs::create_directories(dir_ / "adir");
    const Result d = run("mesh --nx 1 --dx 0.25 --out adir");
    EXPECT_EQ(d.status, 2) << d.err;
    EXPECT_NE(d.err.find("out"), std::string::npos) << d.err;
    return;
  }
  write("c.toml", "pext = 0.003\n");
  fs::permissions(dir_ / "c.toml", fs::perms::none);
  const Result r = run("simulate --check --config c.toml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("config"), std::string::npos) << r.err;
  fs::create_directories(dir_ / "ro");
  fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  const Result w = run("mesh --nx 1 --dx 0.25 --out ro/m.msh");
  EXPECT_EQ(w.status, 2);
  EXPECT_NE(w.err.find("out"), std::string::npos) << w.err;
  fs::permissions(dir_ / "ro", fs::perms::owner_all);
}
