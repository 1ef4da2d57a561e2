#include "sweep.hpp"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "command.hpp"
#include "simulate_command.hpp"
#include "groove/core/parameter.hpp"

namespace groove::app {

namespace fs = std::filesystem;

std::string canonicalInputs(const AttributeMap& resolved) {
  std::ostringstream s;
  for (const auto& [k, v] : resolved) {
    // where it goes (or resumes from), not what it is
    if (SimulateCommand::whereNotWhat(k)) continue;
    s << k << '=';
    std::visit(
        [&](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, double>) {
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.17g", x);
            s << buf;
          } else {
            s << x;
          }
        },
        v);
    s << '\n';
  }
  return s.str();
}

namespace {
// The simulate parameters of a case, set by name (no command line is built).
std::unique_ptr<SimulateCommand> caseCommand(const CaseInputs& c, const std::string& out, bool resume = false) {
  auto cmd = std::make_unique<SimulateCommand>();
  cmd->declareWithoutCommandLine();
  ParamRegistry& reg = cmd->registry();
  for (const auto& [k, v] : c)
    if (k != "label") reg.assign(k, v);  // the index's name for the case, not an input
  if (!out.empty()) reg.assign("out", out);
  if (resume) reg.assign("resume", out);
  return cmd;
}
}  // namespace

std::string baseTemplate(const CaseInputs& base) {
  auto cmd = caseCommand(base, "");
  std::set<std::string> active;
  for (const auto& kv : base) {
    std::string k = kv.first;
    std::replace(k.begin(), k.end(), '_', '-');
    active.insert(k);
  }
  return cmd->registry().flatConfigText(active, {"out", "json", "resume", "checkpoint", "check"});
}

RunCache::RunCache(std::string dir) : dir_(std::move(dir)) {}

std::string RunCache::key(const CaseInputs& c) const {
  auto cmd = caseCommand(c, "");
  return fnv1a64(canonicalInputs(cmd->resolve()));
}

std::optional<CaseResult> RunCache::lookup(const std::string& key) const {
  const std::string path = (fs::path(dir_) / "runs" / (key + ".h5")).string();
  if (!fs::exists(path)) return std::nullopt;
  try {
    checkRunFile(path, "run");
    CaseResult r;
    r.key = key;
    r.run_file = path;
    r.status = "cached";
    auto num = [&](const char* name) { return std::get<double>(readAttribute(path, "/summary", name)); };
    auto integer = [&](const char* name) {
      return std::get<long long>(readAttribute(path, "/summary", name));
    };
    r.mu_M = num("mu_M");
    r.S_c = num("S_c");
    r.wall_s = num("wall_s");
    r.cycles = integer("cycles");
    r.periodic = integer("periodic");
    const auto why = std::get<std::string>(readAttribute(path, "/summary", "stop_reason"));
    if (why.find("diverged") != std::string::npos) {
      r.status = "failed";
      r.message = why;
    }
    return r;
  } catch (const std::exception&) {
    return std::nullopt;  // not a complete run file: run the case again
  }
}

CaseResult RunCache::run(const CaseInputs& c, RunObserver* observer) const {
  fs::create_directories(fs::path(dir_) / "runs");
  const std::string k = key(c);
  if (auto hit = lookup(k)) return *hit;
  const std::string path = (fs::path(dir_) / "runs" / (k + ".h5")).string();
  // A case killed or interrupted earlier continues from its checkpoint.
  const bool resume = fs::exists(path + ".ckpt");
  std::unique_ptr<SimulateCommand> cmd;
  try {
    cmd = caseCommand(c, path, resume);
    cmd->resolve();
  } catch (const ParameterError&) {
    if (!resume) throw;
    fs::remove(path + ".ckpt");  // of another code version: start afresh
    return run(c, observer);
  }
  CaseResult r;
  r.key = k;
  r.run_file = path;
  RunResult done;
  try {
    done = simulate(cmd->spec(), observer);
  } catch (const std::exception& e) {
    r.status = "failed";
    r.message = e.what();
    return r;
  }
  if (done.interrupted || done.stopped_before_push) {  // the checkpoint is written, the case stops
    r.status = "interrupted";
    r.message = done.stopped_before_push ? "interrupted before its push started"
                                         : "interrupted (checkpoint " + path + ".ckpt)";
    return r;
  }
  if (auto finished = lookup(k)) {
    r = *finished;
    r.status = done.diverged ? "failed" : "done";
    if (done.diverged) r.message = "the run diverged (see its run file)";
  } else {
    r.status = "failed";
    r.message = "no run file written";
  }
  return r;
}

}  // namespace groove::app
