// groove sweep --config SWEEP.toml: a grid, a list or a Latin hypercube of
// `groove simulate` cases; one run file per case plus an index (CSV and HDF5).
// Finished cases are cached (sweep.hpp), so a killed sweep started again runs
// only what is missing. Without MPI the cases run side by side in this process
// (--jobs, each on its share of the threads: the same digits as one at a time);
// under mpirun, rank 0 hands cases out to the other ranks as they become free
// (master-worker).
//
//   [sweep]  mode = "grid" | "list" | "lhs", out = "DIR", samples = N, seed = S
//   [base]   simulate parameters shared by every case (dx = 0.0833, cycles = 6, ...)
//   [grid]   phi = [0, 0.25], depth = [0.1, 0.5]       (the cartesian product)
//   [[case]] phi = 0.5                                  (one table per case)
//   [lhs]    phi = [0, 0.75], depth = [0.1, 0.5]        ([min, max] per parameter)
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <thread>

#ifdef GROOVE_HAVE_MPI
#include <mpi.h>
#endif

#include "command.hpp"
#include "common.hpp"
#include "groove/core/parameter.hpp"
#include "case_progress.hpp"
#include "log.hpp"
#include "groove/solver/run_scheduler.hpp"
#include "stop_signals.hpp"
#include "simulate_command.hpp"
#include "sweep.hpp"
#include "threads.hpp"

namespace groove::app {
namespace {

namespace fs = std::filesystem;

std::string valueText(const toml::node& n, const std::string& where) {
  if (auto v = n.value<bool>(); v && n.is_boolean()) return *v ? "true" : "false";
  if (n.is_integer()) return std::to_string(*n.value<long long>());
  if (n.is_floating_point()) return shortest(*n.value<double>());
  if (n.is_string()) return *n.value<std::string>();
  throw ParameterError(where, "'" + where + "' must be a number, a boolean or a string");
}

struct Sweep {
  std::string mode = "grid", out = "sweep";
  int samples = 0;
  long long seed = 1;
  std::vector<CaseInputs> cases;
};

// A CSV field, quoted when it holds a comma, a quote or a line break (RFC 4180):
// a list such as snapshot-u = "0.1,0.2" stays one field.
std::string csvField(const std::string& v) {
  if (v.find_first_of(",\"\n") == std::string::npos) return v;
  std::string q = "\"";
  for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// [sweep]: mode, out, samples, seed.
void readHeader(const toml::table* sw, Sweep& s) {
  if (sw)
    for (const auto& [k, v] : *sw) {
      const std::string key(k.str());
      if (key == "mode") {
        s.mode = valueText(v, "sweep.mode");
      } else if (key == "out") {
        s.out = valueText(v, "sweep.out");
      } else if (key == "samples") {
        require("sweep.samples", v.is_integer(), "must be an integer");
        s.samples = int(*v.value<long long>());
      } else if (key == "seed") {
        require("sweep.seed", v.is_integer(), "must be an integer");
        s.seed = *v.value<long long>();
      } else {
        throw ParameterError("sweep." + key,
                             "unknown key 'sweep." + key + "' (allowed: mode, out, samples, seed)");
      }
    }
  require("sweep.mode", s.mode == "grid" || s.mode == "list" || s.mode == "lhs",
          "must be 'grid', 'list' or 'lhs'");
}

// [grid]: the cartesian product of the value lists, over the base.
std::vector<CaseInputs> gridCases(const toml::table* g, const CaseInputs& base) {
  require("grid", g && !g->empty(), "mode 'grid' needs a [grid] table of value lists");
  std::vector<CaseInputs> cases = {base};
  for (const auto& [k, v] : *g) {
    const std::string name(k.str());
    auto* arr = v.as_array();
    require("grid." + name, arr && !arr->empty(), "must be a non-empty list of values");
    std::vector<CaseInputs> next;
    for (const auto& c : cases)
      for (const auto& x : *arr) {
        CaseInputs n = c;
        n[name] = valueText(x, "grid." + name);
        next.push_back(n);
      }
    cases = std::move(next);
  }
  return cases;
}

// [[case]]: one table per case, over the base.
std::vector<CaseInputs> listCases(const toml::array* arr, const CaseInputs& base) {
  require("case", arr && !arr->empty(), "mode 'list' needs [[case]] tables");
  std::vector<CaseInputs> cases;
  for (const auto& c : *arr) {
    auto* ct = c.as_table();
    require("case", ct != nullptr, "every [[case]] must be a table");
    CaseInputs n = base;
    for (const auto& [k, v] : *ct) n[std::string(k.str())] = valueText(v, "case." + std::string(k.str()));
    cases.push_back(n);
  }
  return cases;
}

// [lhs]: a Latin hypercube of `samples` cases over the [min, max] ranges: one
// sample per stratum, the strata shuffled independently per parameter.
std::vector<CaseInputs> lhsCases(const toml::table* l, const CaseInputs& base, int samples, long long seed) {
  require("lhs", l && !l->empty(), "mode 'lhs' needs an [lhs] table of [min, max] ranges");
  require("sweep.samples", samples >= 1 && samples <= 100000, "must be in [1, 100000]");
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  std::vector<CaseInputs> cases(samples, base);
  for (const auto& [k, v] : *l) {
    const std::string name(k.str());
    auto* arr = v.as_array();
    require("lhs." + name, arr && arr->size() == 2 && (*arr)[0].is_number() && (*arr)[1].is_number(),
            "must be [min, max]");
    const double lo = *(*arr)[0].value<double>(), hi = *(*arr)[1].value<double>();
    require("lhs." + name, std::isfinite(lo) && std::isfinite(hi) && lo <= hi, "needs finite min <= max");
    const bool integer = (*arr)[0].is_integer() && (*arr)[1].is_integer();
    std::vector<int> strata(samples);
    for (int i = 0; i < samples; ++i) strata[i] = i;
    std::shuffle(strata.begin(), strata.end(), rng);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < samples; ++i) {
      const double x = lo + (hi - lo) * (strata[i] + u(rng)) / samples;
      char buf[32];
      if (integer) std::snprintf(buf, sizeof buf, "%lld", (long long)std::llround(x));
      cases[i][name] = integer ? std::string(buf) : shortest(x);
    }
  }
  return cases;
}

Sweep readSweep(const std::string& path) {
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << "cannot read '" << path << "': " << e.description() << " (line " << e.source().begin.line
      << ")";
    throw ParameterError("config", s.str());
  }
  for (const auto& [k, v] : t)
    require("config", k == "sweep" || k == "base" || k == "grid" || k == "case" || k == "lhs",
            "unknown table '" + std::string(k.str()) + "' (allowed: sweep, base, grid, case, lhs)");
  Sweep s;
  readHeader(t["sweep"].as_table(), s);
  CaseInputs base;
  if (auto* b = t["base"].as_table())
    for (const auto& [k, v] : *b) base[std::string(k.str())] = valueText(v, "base." + std::string(k.str()));
  require("base", !base.count("out"), "'out' is set per case by the sweep");
  if (s.mode == "grid")
    s.cases = gridCases(t["grid"].as_table(), base);
  else if (s.mode == "list")
    s.cases = listCases(t["case"].as_array(), base);
  else
    s.cases = lhsCases(t["lhs"].as_table(), base, s.samples, s.seed);
  require("sweep", !s.cases.empty(), "no cases");
  return s;
}

#ifdef GROOVE_HAVE_MPI
bool launchedByMpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
}
#endif

class SweepCommand : public Command {
 public:
  void setup(CLI::App& cmd) override {
    cmd.add_option("--config", config_, "SWEEP.toml: [sweep], [base], and [grid] | [[case]] | [lhs]")
        ->type_name("SWEEP.toml");
    cmd.add_option("--write-config", write_config_,
                   "write the sweep file (--config's, or an example grid) with its [base] spelled out: "
                   "every simulate parameter with its help and unit, the ones set as values, the "
                   "others as commented defaults; and exit without running")
        ->type_name("FILE.toml");
    cmd.add_option("--out", out_, "output directory (overrides sweep.out)");
    cmd.add_flag("--dry-run", dry_, "list the cases and their cache state, run nothing");
    cmd.add_option("--shard", shard_,
                   "K/N: run only the cases i with i mod N = K (Slurm job arrays); a final "
                   "sweep without --shard then finds them all cached and writes the index");
    cmd.add_option("--jobs", jobs_,
                   "cases run side by side in this process, each on its share of the threads "
                   "(0: one per thread; under mpirun each rank runs one case at a time)")
        ->check(CLI::Range(0, 4096));
    addThreadsOption(cmd, threads_);
    cmd.add_flag("--json", json_, "print the index as one JSON object on stdout");
  }

  int run() override {
    require("config", !config_.empty() || !write_config_.empty(), "--config SWEEP.toml is required");
    if (!write_config_.empty()) {
      writeTemplate();
      return 0;
    }
    applyThreads(threads_);
    // SIGINT / SIGTERM: every running case stops with its checkpoint, no new case
    // starts, and the same command continues the sweep (on every rank under MPI).
    StopSignals signals;
    int rank = 0, size = 1;
#ifdef GROOVE_HAVE_MPI
    const bool mpi = launchedByMpirun();
    if (mpi) {
      MPI_Init(nullptr, nullptr);
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
      MPI_Comm_size(MPI_COMM_WORLD, &size);
    }
    struct Finalize {
      bool on;
      ~Finalize() { if (on) MPI_Finalize(); }
    } finalize{mpi};
#endif
    const auto [shard_k, shard_n] = shard();
    // Every rank validates every case before any work (a bad case: exit 2, nothing run).
    Sweep s = readSweep(config_);
    if (!out_.empty()) s.out = out_;
    const fs::path dir(s.out);
    checkOut(dir);
    RunCache cache(s.out);
    const std::vector<std::string> keys = caseKeys(cache, s);
    if (dry_) {
      if (rank == 0)
        for (std::size_t i = 0; i < s.cases.size(); ++i)
          std::printf("%4zu %s %s\n", i, keys[i].c_str(), cache.lookup(keys[i]) ? "cached" : "to run");
      return 0;
    }
    fs::create_directories(dir / "runs");
    std::vector<CaseResult> results(s.cases.size());
    const auto t0 = std::chrono::steady_clock::now();
    CaseProgress progress(size > 1 ? "sweep [rank " + std::to_string(rank) + "]" : "sweep", false);
    auto runCase = [&](std::size_t i) {
      if (StopSignals::received()) {  // stopping: the case waits for the next start
        results[i] = CaseResult{keys[i], "", "interrupted", "not started", NAN, NAN, 0, 0, 0};
        return;
      }
      const std::string label = "case " + std::to_string(i + 1) + "/" + std::to_string(s.cases.size());
      results[i] = cache.run(s.cases[i], &progress.observer(label));
      progress.finish(label);
      progress.say(label + " " + keys[i] + ": " + results[i].status + " mu_M " + shortest(results[i].mu_M) +
                   " S_c " + shortest(results[i].S_c) +
                   (results[i].message.empty() ? "" : " -- " + results[i].message));
    };
    if (size == 1) {
      std::vector<std::size_t> mine;  // every case, or the shard's
      for (std::size_t i = shard_k; i < s.cases.size(); i += shard_n) mine.push_back(i);
      const RunScheduler scheduler;
      scheduler.run(int(mine.size()), [&](int k) { runCase(mine[std::size_t(k)]); }, jobs_);
      if (const int status = interrupted(results)) return status;
      if (shard_n > 1) return 0;  // the index is the unsharded sweep's job
    } else {
#ifdef GROOVE_HAVE_MPI
      masterWorker(rank, size, s.cases.size(), runCase);
      if (const int status = interrupted(results)) return status;
#endif
    }
    if (rank != 0) return 0;
    return report(dir, s, keys, cache, results, t0, size);
  }

 private:
  // --shard K/N (0/1 without it).
  std::pair<int, int> shard() const {
    if (shard_.empty()) return {0, 1};
    int k = 0, n = 1;
    const auto slash = shard_.find('/');
    try {
      require("shard", slash != std::string::npos, "must be K/N");
      k = std::stoi(shard_.substr(0, slash));
      n = std::stoi(shard_.substr(slash + 1));
    } catch (const std::logic_error&) {
      throw ParameterError("shard", "parameter 'shard' = '" + shard_ + "' must be K/N");
    }
    require("shard", n >= 1 && k >= 0 && k < n, "must be K/N with 0 <= K < N");
    return {k, n};
  }

  // The output directory exists, or can be created with its parents.
  static void checkOut(const fs::path& dir) {
    require("out", !fs::exists(dir) || fs::is_directory(dir), "'" + dir.string() + "' is not a directory");
    if (fs::exists(dir)) return;
    fs::path up = fs::absolute(dir).parent_path();
    while (!fs::exists(up)) up = up.parent_path();
    require("out", fs::is_directory(up) && access(up.c_str(), W_OK) == 0,
            "'" + up.string() + "' is not a writable directory");
  }

  // Each case's cache key, which also validates its inputs.
  static std::vector<std::string> caseKeys(const RunCache& cache, const Sweep& s) {
    std::vector<std::string> keys;
    for (std::size_t i = 0; i < s.cases.size(); ++i) {
      try {
        keys.push_back(cache.key(s.cases[i]));
      } catch (const ParameterError& e) {
        throw ParameterError(e.parameter(), "case " + std::to_string(i) + ": " + e.what());
      }
    }
    return keys;
  }

  // A stop request, or a case stopped by one: the exit status that says so (0: none).
  static int interrupted(const std::vector<CaseResult>& results) {
    const auto stopped = [](const CaseResult& r) { return r.status == "interrupted"; };
    if (!StopSignals::received() && std::none_of(results.begin(), results.end(), stopped)) return 0;
    std::fprintf(stderr, "sweep: interrupted; the same command continues it\n");
    return 128 + (StopSignals::received() ? StopSignals::received() : 2);
  }

  // The index from the run files (the workers' results live there), the summary
  // line, and the JSON with --json.
  int report(const fs::path& dir, const Sweep& s, const std::vector<std::string>& keys, const RunCache& cache,
             std::vector<CaseResult>& results, std::chrono::steady_clock::time_point t0, int ranks) const {
    for (std::size_t i = 0; i < s.cases.size(); ++i)
      if (results[i].key.empty()) {
        if (auto r = cache.lookup(keys[i]))
          results[i] = *r;
        else
          results[i] = CaseResult{keys[i], "", "failed", "no run file", NAN, NAN, 0, 0, 0};
        if (results[i].status == "cached") results[i].status = "done";
      }
    writeIndex(dir, s, keys, results);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    int failed = 0;
    for (const auto& r : results) failed += r.status == "failed";
    logLine("sweep: %zu cases (%d failed) in %.1f s on %d rank(s); index %s", s.cases.size(), failed, wall,
            ranks, (dir / "index.csv").c_str());
    if (json_) {
      nlohmann::json j;
      j["out"] = s.out;
      j["wall_s"] = wall;
      j["ranks"] = ranks;
      for (std::size_t i = 0; i < results.size(); ++i)
        j["cases"].push_back({{"key", keys[i]}, {"status", results[i].status},
                              {"mu_M", nan2null(results[i].mu_M)}, {"S_c", nan2null(results[i].S_c)},
                              {"run_file", results[i].run_file}, {"inputs", s.cases[i]}});
      std::cout << j.dump(2) << "\n";
    }
    return failed ? kExitFailure : 0;
  }

  // sweep --write-config: [sweep] with its values, [base] spelled out (baseTemplate),
  // and the file's [grid], [[case]] or [lhs] as they are (an example grid without a file).
  void writeTemplate() const {
    Sweep s;
    toml::table t;
    if (!config_.empty()) {
      s = readSweep(config_);  // validated first: a bad file writes nothing
      t = toml::parse_file(config_);
    }
    if (!out_.empty()) s.out = out_;
    CaseInputs base;
    if (auto* b = t["base"].as_table())
      for (const auto& [k, v] : *b) base[std::string(k.str())] = valueText(v, "base." + std::string(k.str()));
    std::ostringstream o;
    const toml::table sweep{{"sweep", toml::table{{"mode", s.mode}, {"out", s.out}, {"samples", s.samples},
                                                  {"seed", s.seed}}}};
    o << "# groove sweep file (read with groove sweep --config FILE.toml).\n"
      << "# Units are consistent and user-chosen; [-] is dimensionless.\n\n"
      << "# mode: grid, list or lhs; out: the output directory; samples, seed: lhs only\n"
      << toml::toml_formatter{sweep} << "\n\n# simulate parameters shared by every case\n[base]\n"
      << baseTemplate(base) << "\n";
    toml::table rest;
    for (const char* k : {"grid", "case", "lhs"})
      if (t.contains(k)) rest.insert(k, *t.get(k));
    if (rest.empty()) o << "# the values to sweep: the cartesian product of these lists\n[grid]\nphi = [0.0, 0.5]\n";
    else o << toml::toml_formatter{rest} << "\n";
    writeTextFile(write_config_, o.str(), "write-config");
  }

  static nlohmann::json nan2null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

#ifdef GROOVE_HAVE_MPI
  // Rank 0 answers each free worker with the next case index (-1: stop; also
  // once a signal came, so that every rank ends cleanly). It polls instead of
  // blocking so that it does not spin a core.
  template <typename F>
  static void masterWorker(int rank, int size, std::size_t n, F&& runCase) {
    enum { kReady = 1, kWork = 2 };
    if (rank == 0) {
      std::size_t next = 0;
      int stopped = 0;
      while (stopped < size - 1) {
        int dummy, flag = 0;
        MPI_Status st;
        MPI_Request req;
        MPI_Irecv(&dummy, 1, MPI_INT, MPI_ANY_SOURCE, kReady, MPI_COMM_WORLD, &req);
        while (!flag) {
          MPI_Test(&req, &flag, &st);
          if (!flag) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        int job = next < n && !StopSignals::received() ? int(next++) : -1;
        if (job < 0) ++stopped;
        MPI_Send(&job, 1, MPI_INT, st.MPI_SOURCE, kWork, MPI_COMM_WORLD);
      }
    } else {
      while (true) {
        int ready = rank, job = -1;
        MPI_Send(&ready, 1, MPI_INT, 0, kReady, MPI_COMM_WORLD);
        MPI_Recv(&job, 1, MPI_INT, 0, kWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (job < 0) break;
        runCase(std::size_t(job));
      }
    }
    MPI_Barrier(MPI_COMM_WORLD);
  }
#endif

  static void writeIndex(const fs::path& dir, const Sweep& s, const std::vector<std::string>& keys,
                         const std::vector<CaseResult>& results) {
    std::vector<std::string> names;  // every parameter any case sets
    for (const auto& c : s.cases)
      for (const auto& [k, v] : c)
        if (std::find(names.begin(), names.end(), k) == names.end()) names.push_back(k);
    const fs::path csv = dir / "index.csv", tmp = dir / "index.csv.tmp";
    {
      std::ofstream f(tmp);
      f << "case,key";
      for (const auto& n : names) f << ',' << fileKey(n);
      f << ",mu_M,S_c,cycles,periodic,wall_s,status,run_file\n";
      for (std::size_t i = 0; i < results.size(); ++i) {
        f << i << ',' << keys[i];
        for (const auto& n : names) f << ',' << csvField(s.cases[i].count(n) ? s.cases[i].at(n) : "");
        char buf[128];
        std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%lld,%lld,%.3f,", results[i].mu_M, results[i].S_c,
                      results[i].cycles, results[i].periodic, results[i].wall_s);
        f << buf << results[i].status << ','
          << fs::relative(results[i].run_file.empty() ? dir : fs::path(results[i].run_file), dir).string()
          << '\n';
      }
    }
    fs::rename(tmp, csv);
    // The same table in HDF5: /cases, one 1-D dataset per column, one row per case.
    Table t;
    std::vector<long long> row(results.size());
    std::vector<std::string> key(results.size()), status(results.size()), file(results.size());
    std::vector<double> mu(results.size()), sc(results.size()), wall(results.size());
    std::vector<long long> cycles(results.size()), periodic(results.size());
    for (std::size_t i = 0; i < results.size(); ++i) {
      const CaseResult& r = results[i];
      row[i] = (long long)i;
      key[i] = keys[i];
      status[i] = r.status;
      file[i] = fs::relative(r.run_file.empty() ? dir : fs::path(r.run_file), dir).string();
      mu[i] = r.mu_M;
      sc[i] = r.S_c;
      wall[i] = r.wall_s;
      cycles[i] = r.cycles;
      periodic[i] = r.periodic;
    }
    t.columns = {{"case", row}, {"key", key}, {"status", status}, {"run_file", file}, {"mu_M", mu},
                 {"S_c", sc}, {"wall_s", wall}, {"cycles", cycles}, {"periodic", periodic}};
    const UnitMap units = SimulateCommand::units();
    t.units = {{"mu_M", "-"}, {"S_c", "-"}, {"wall_s", "s"}};
    for (const auto& n : names) {
      std::vector<std::string> v;
      for (const auto& c : s.cases) v.push_back(c.count(n) ? c.at(n) : "");
      const std::string k = fileKey(n);
      t.columns[k] = typedColumn(v);
      if (units.count(k) && std::holds_alternative<std::vector<double>>(t.columns[k])) t.units[k] = units.at(k);
    }
    writeTableFile((dir / "index.h5").string(),
                   {{"code", std::string("groove")}, {"version", std::string(version())},
                    {"model", std::string("sweep-index")}, {"cases", (long long)results.size()},
                    {"csv", std::string("index.csv")}},
                   "cases", t);
  }

  // A column of case inputs as the values they are: integers (booleans as 0/1) when
  // every case gives one, else numbers (NaN where a case gives none), else text.
  static Column typedColumn(const std::vector<std::string>& v) {
    auto all = [&](auto parse) { return std::all_of(v.begin(), v.end(), parse); };
    auto whole = [](const std::string& x, auto conv) {
      char* end = nullptr;
      conv(x.c_str(), &end);
      return !x.empty() && *end == '\0';
    };
    auto integer = [&](const std::string& x) { return whole(x, [](const char* c, char** e) { return std::strtoll(c, e, 10); }); };
    auto real = [&](const std::string& x) { return whole(x, [](const char* c, char** e) { return std::strtod(c, e); }); };
    auto boolean = [](const std::string& x) { return x == "true" || x == "false"; };
    if (all(boolean)) {
      std::vector<long long> c;
      for (const auto& x : v) c.push_back(x == "true");
      return c;
    }
    if (all(integer)) {
      std::vector<long long> c;
      for (const auto& x : v) c.push_back(std::strtoll(x.c_str(), nullptr, 10));
      return c;
    }
    if (all([&](const std::string& x) { return x.empty() || real(x); })) {
      std::vector<double> c;
      for (const auto& x : v) c.push_back(x.empty() ? NAN : std::strtod(x.c_str(), nullptr));
      return c;
    }
    return v;
  }

  std::string config_, out_, shard_, write_config_;
  int jobs_ = 0, threads_ = 0;
  bool dry_ = false, json_ = false;
};

}  // namespace

std::unique_ptr<Command> makeSweepCommand() { return std::make_unique<SweepCommand>(); }

}  // namespace groove::app
