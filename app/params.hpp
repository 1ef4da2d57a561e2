#pragma once
// ParamRegistry: one table of every parameter a subcommand takes. On a command
// line it creates the CLI11 flags (with units and defaults in --help) and reads
// --config FILE.toml (flags override the file; unknown keys and wrong types are
// refused); without one, a program sets values by name (assign) with the same
// checks. Either way it records which values were given explicitly.
#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <variant>
#include <vector>

namespace groove::app {

/// Writes text to path atomically (a temporary name, then renamed); throws
/// ParameterError(parameter) when it cannot.
void writeTextFile(const std::string& path, const std::string& text, const std::string& parameter);

class ParamRegistry {
 public:
  /// The parameters of the command line `cmd`: each add() creates its flag.
  explicit ParamRegistry(CLI::App& cmd) : cmd_(&cmd) {}
  /// The parameters without a command line: values come from assign().
  ParamRegistry() = default;

  /// Adds --name for *value (the flag, or nullptr without a command line); `section`
  /// is the TOML table the key may live in.
  CLI::Option* add(const std::string& section, const std::string& name, double* value,
                   const std::string& help, const std::string& unit);
  CLI::Option* add(const std::string& section, const std::string& name, int* value,
                   const std::string& help);
  CLI::Option* add(const std::string& section, const std::string& name, std::string* value,
                   const std::string& help);
  CLI::Option* addFlag(const std::string& section, const std::string& name, bool* value,
                       const std::string& help);
  /// Adds --config FILE.toml and --write-config FILE.toml.
  void addConfigOption();
  using Values = std::map<std::string, std::variant<double, long long, std::string>>;

  /// Sets a parameter from its text, as its flag would (key with '-' or '_'): a
  /// number is finite and of moderate magnitude, an integer whole, a switch
  /// "true" or "false". It counts as given (a switch only when true). Throws
  /// ParameterError naming the key when it is not a parameter or the text is wrong.
  void assign(const std::string& key, const std::string& text);
  /// After CLI parsing: applies the config file to every value not given as a
  /// flag. Throws ParameterError on unknown keys, wrong types, unreadable files.
  void applyConfig();
  /// True when the value was given on the command line or in the config file.
  bool given(const std::string& name) const;
  /// Every registered value as (name, value) for /parameters and --json.
  Values values() const;
  /// Takes every value not given from `m` (keyed with underscores, as /parameters),
  /// except the keys `skip` names; one that differs from the default counts as given.
  void adopt(const Values& m, const std::function<bool(const std::string& key)>& skip);
  /// True when --write-config was given.
  bool writeConfigRequested() const { return !write_config_path_.empty(); }
  /// Writes --write-config's TOML: every parameter with its current value in the table
  /// of its group, each after a comment with its help (unit, allowed range). An input
  /// whose presence the command asked about (given()) and that was neither given nor
  /// changed is written as a comment (groove-width against phi, theory's target-mu:
  /// the file read back must not give it), and so are those named in `commented`.
  /// Throws ParameterError("write-config") when the file cannot be written.
  void writeConfig(const std::set<std::string>& commented = {}) const;
  /// One flat list for a sweep's [base]: every parameter but those in `skip`, after its
  /// help; the ones in `active` with their values, the others as commented defaults.
  std::string flatConfigText(const std::set<std::string>& active, const std::set<std::string>& skip) const;
  /// The unit of every real-valued parameter, by name ("-": dimensionless).
  std::map<std::string, std::string> units() const;

 private:
  struct Entry {
    std::string section, name;
    std::variant<double*, int*, std::string*, bool*> target;
    CLI::Option* option;  ///< its flag (nullptr without a command line)
    std::string help, unit;
    std::variant<double, long long, std::string> initial;  ///< the default, as added
    bool assigned = false;  ///< set by the config file, assign(), or adopted from a checkpoint
    bool onCommandLine() const { return option && option->count() > 0; }
  };
  Entry* find(const std::string& key);
  std::string entryText(const Entry& e, bool commented) const;
  CLI::App* cmd_ = nullptr;
  std::vector<Entry> entries_;
  std::string config_path_, write_config_path_;
  mutable std::set<std::string> asked_;  ///< the names given() was asked about
};

}  // namespace groove::app
