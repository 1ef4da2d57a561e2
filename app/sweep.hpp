#pragma once
// Sweeps: a set of `groove simulate` cases, run in this process (side by side
// through the library's RunScheduler, or one per rank under MPI), with a cache of finished run files keyed by a
// hash of the resolved inputs and the code version. Used by `groove sweep` and
// by `groove optimize --verify`, so every FEM evaluation goes through the cache.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "groove/runfile/run_file.hpp"
#include "groove/solver/run.hpp"
#include "hash.hpp"

namespace groove::app {

/// One case: simulate parameters as (name, value text), e.g. {"phi", "0.5"}.
/// A boolean flag is given as "true" / "false"; "label" names the case in the
/// index and is not an input (it does not enter the cache key).
using CaseInputs = std::map<std::string, std::string>;

struct CaseResult {
  std::string key;       ///< cache key (16 hex digits)
  std::string run_file;  ///< <dir>/runs/<key>.h5
  std::string status;    ///< "done", "cached", "failed"
  std::string message;   ///< why it failed
  double mu_M = NAN, S_c = NAN, wall_s = 0;
  long long cycles = 0, periodic = 0;
};

class RunCache {
 public:
  explicit RunCache(std::string dir);  ///< creates dir/runs when missing
  /// Validates the case (ParameterError names the parameter) and returns its key.
  std::string key(const CaseInputs& c) const;
  /// The cached result, when the case's run file exists and is complete.
  std::optional<CaseResult> lookup(const std::string& key) const;
  /// Runs the case unless cached (the observer sees its progress and may stop it:
  /// status "interrupted", its checkpoint kept for the next call); a failed case
  /// is reported, not thrown. Safe to call from several threads at once.
  CaseResult run(const CaseInputs& c, RunObserver* observer = nullptr) const;
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
};

/// The resolved-input text a key hashes: sorted name=value lines, without the
/// output path, plus the code version.
std::string canonicalInputs(const AttributeMap& resolved);
/// A sweep's [base] spelled out for sweep --write-config: every simulate parameter with
/// its help and unit; those `base` sets as values, the others as commented defaults
/// (defaults such as the mesh are resolved per case, from its phi).
std::string baseTemplate(const CaseInputs& base);

}  // namespace groove::app
