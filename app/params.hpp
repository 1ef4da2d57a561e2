#pragma once
// ParamRegistry: one table of every parameter a subcommand takes. It creates the
// CLI11 flags (with units and defaults in --help), reads --config FILE.toml
// (flags override the file; unknown keys and wrong types are refused), and
// records which values were given explicitly.
#include <CLI/CLI.hpp>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace groove::app {

class ParamRegistry {
 public:
  explicit ParamRegistry(CLI::App& cmd) : cmd_(cmd) {}

  /// Adds --name for *value; `section` is the TOML table the key may live in.
  CLI::Option* add(const std::string& section, const std::string& name, double* value,
                   const std::string& help, const std::string& unit);
  CLI::Option* add(const std::string& section, const std::string& name, int* value,
                   const std::string& help);
  CLI::Option* add(const std::string& section, const std::string& name, std::string* value,
                   const std::string& help);
  CLI::Option* addFlag(const std::string& section, const std::string& name, bool* value,
                       const std::string& help);
  /// Adds --config FILE.toml.
  void addConfigOption();

  /// After CLI parsing: applies the config file to every value not given as a
  /// flag. Throws ParameterError on unknown keys, wrong types, unreadable files.
  void applyConfig();
  /// True when the value was given on the command line or in the config file.
  bool given(const std::string& name) const;
  /// Every registered value as (name, value) for /parameters and --json.
  std::map<std::string, std::variant<double, long long, std::string>> values() const;

 private:
  struct Entry {
    std::string section, name;
    std::variant<double*, int*, std::string*, bool*> target;
    CLI::Option* option;
    bool from_config = false;
  };
  Entry* find(const std::string& key);
  CLI::App& cmd_;
  std::vector<Entry> entries_;
  std::string config_path_;
};

}  // namespace groove::app
