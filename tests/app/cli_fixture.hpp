#pragma once
// Running the `groove` binary in a fresh temporary directory per test.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string>
#include <thread>

namespace fs = std::filesystem;

namespace {
struct Result {
  int status;
  std::string out, err;
};

// Starts `groove ARGS` in dir without waiting (its stderr in dir/spawn.log); returns its pid.
[[maybe_unused]] pid_t spawn(const fs::path& dir, const std::string& args) {
  const std::string cmd =
      "cd '" + dir.string() + "' && exec '" GROOVE_BINARY "' " + args + " >/dev/null 2>spawn.log";
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), (char*)nullptr);
    _exit(127);
  }
  return pid;
}

// Returns once the spawned run's stderr shows one of `texts` and then `ms` more
// milliseconds.
[[maybe_unused]] void waitFor(const fs::path& dir, std::initializer_list<const char*> texts, int ms) {
  const auto t0 = std::chrono::steady_clock::now();
  auto seen = [&] {
    std::ifstream log(dir / "spawn.log");
    const std::string got((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    for (const char* t : texts)
      if (got.find(t) != std::string::npos) return true;
    return false;
  };
  while (!seen() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  std::this_thread::sleep_for(std::chrono::milliseconds(ms));
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("groove_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Result run(const std::string& args) {
    const std::string out = (dir_ / ".stdout").string(), err = (dir_ / ".stderr").string();
    const std::string cmd = "cd '" + dir_.string() + "' && '" GROOVE_BINARY "' " + args + " >'" +
                            out + "' 2>'" + err + "'";
    const int rc = std::system(cmd.c_str());
    Result r{WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(out), slurp(err)};
    fs::remove(out);
    fs::remove(err);
    return r;
  }
  static std::string slurp(const std::string& p) {
    std::ifstream f(p);
    return {std::istreambuf_iterator<char>(f), {}};
  }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir_ / name) << text; }
  std::size_t files() const {
    std::size_t n = 0;
    for (auto& e : fs::directory_iterator(dir_)) n += e.path().filename().string()[0] != '.';
    return n;
  }
  fs::path dir_;
};
}  // namespace
