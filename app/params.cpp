#include "params.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "groove/geometry/parameter.hpp"

namespace groove::app {

namespace {
std::string normalise(std::string k) {
  std::replace(k.begin(), k.end(), '_', '-');
  return k;
}
std::string withUnit(const std::string& help, const std::string& unit) {
  return unit.empty() ? help : help + " [" + unit + "]";
}
// No parameter takes NaN or an infinity (the "no bound" and "default" values are
// 0 or -1), and an empty value is not a number: refused when parsed, before any
// validation (CLI11 reads "" as the default and "inf" as a number). Magnitudes
// are kept in [1e-100, 1e100] (or 0), so that the products and quotients the
// models form of a few parameters stay finite in any consistent units.
constexpr double kLargest = 1e100, kSmallest = 1e-100;
std::string magnitudeError(double x) {
  const double a = std::abs(x);
  if (a != 0 && (a > kLargest || a < kSmallest))
    return "magnitude outside the supported range [1e-100, 1e100] (or 0)";
  return {};
}
CLI::Validator finiteNumber(const std::string& name) {
  return CLI::Validator(
      [name](std::string& s) -> std::string {
        const std::string p = "parameter '" + name + "': ";
        if (s.empty()) return p + "an empty value is not a number";
        char* end = nullptr;
        const double x = std::strtod(s.c_str(), &end);
        if (end == s.c_str() || *end != '\0') return p + "'" + s + "' is not a number";
        if (!std::isfinite(x)) return p + "'" + s + "' is not a finite number";
        const std::string m = magnitudeError(x);
        return m.empty() ? m : p + s + ": " + m;
      },
      "", "finite number");
}
CLI::Validator nonEmpty(const std::string& name) {
  return CLI::Validator(
      [name](std::string& s) -> std::string {
        return s.empty() ? "parameter '" + name + "': an empty value is not an integer" : "";
      },
      "", "non-empty");
}
}  // namespace

CLI::Option* ParamRegistry::add(const std::string& section, const std::string& name,
                                double* value, const std::string& help, const std::string& unit) {
  auto* o = cmd_.add_option("--" + name, *value, withUnit(help, unit))
                ->capture_default_str()
                ->type_name("FLOAT")
                ->check(finiteNumber(name))
                ->group(section);
  entries_.push_back({section, name, value, o});
  return o;
}

CLI::Option* ParamRegistry::add(const std::string& section, const std::string& name, int* value,
                                const std::string& help) {
  auto* o = cmd_.add_option("--" + name, *value, help)
                ->capture_default_str()
                ->type_name("INT")
                ->check(nonEmpty(name))
                ->group(section);
  entries_.push_back({section, name, value, o});
  return o;
}

CLI::Option* ParamRegistry::add(const std::string& section, const std::string& name,
                                std::string* value, const std::string& help) {
  auto* o = cmd_.add_option("--" + name, *value, help)->capture_default_str()->group(section);
  entries_.push_back({section, name, value, o});
  return o;
}

CLI::Option* ParamRegistry::addFlag(const std::string& section, const std::string& name,
                                    bool* value, const std::string& help) {
  auto* o = cmd_.add_flag("--" + name, *value, help)->group(section);
  entries_.push_back({section, name, value, o});
  return o;
}

void ParamRegistry::addConfigOption() {
  cmd_.add_option("--config", config_path_,
                  "TOML file with any of these parameters (top level or in a table named after "
                  "the group: [material], [friction], ...); flags override it")
      ->type_name("FILE.toml");
}

ParamRegistry::Entry* ParamRegistry::find(const std::string& key) {
  for (auto& e : entries_)
    if (e.name == key) return &e;
  return nullptr;
}

bool ParamRegistry::given(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.name == name) return e.option->count() > 0 || e.from_config;
  return false;
}

void ParamRegistry::applyConfig() {
  if (config_path_.empty()) return;
  if (!std::filesystem::is_regular_file(config_path_))
    throw ParameterError("config", "parameter 'config': cannot read '" + config_path_ + "'");
  toml::table root;
  try {
    root = toml::parse_file(config_path_);
  } catch (const toml::parse_error& err) {
    std::ostringstream s;
    s << "parameter 'config': " << config_path_ << ":" << err.source().begin.line << ":"
      << err.source().begin.column << ": malformed TOML: " << err.description();
    throw ParameterError("config", s.str());
  }

  auto apply = [&](const std::string& table, const std::string& raw_key, const toml::node& node) {
    const std::string key = normalise(raw_key);
    if (key.empty())  // found by the fuzz target: '' = 1 is a valid TOML key
      throw ParameterError("config", "parameter 'config': " + config_path_ + " has an empty key");
    const std::string where = table.empty() ? key : table + "." + key;
    Entry* e = find(key);
    if (!e || (!table.empty() && e->section != table) || key == "config" )
      throw ParameterError(key, "parameter '" + where + "' in " + config_path_ +
                                    " is not a parameter of this command (see --help)");
    if (e->option->count() > 0) return;  // the flag wins
    auto wrong = [&](const char* want) {
      throw ParameterError(key, "parameter '" + key + "' in " + config_path_ + " must be " + want);
    };
    std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, double>) {
            if (auto v = node.value_exact<double>()) {
              if (!std::isfinite(*v)) wrong("a finite number");
              if (!magnitudeError(*v).empty()) wrong("of magnitude in [1e-100, 1e100] (or 0)");
              *p = *v;
            } else if (auto i = node.value_exact<int64_t>()) {
              if (!magnitudeError(double(*i)).empty()) wrong("of magnitude in [1e-100, 1e100] (or 0)");
              *p = double(*i);
            } else {
              wrong("a number");
            }
          } else if constexpr (std::is_same_v<T, int>) {
            auto i = node.value_exact<int64_t>();
            if (!i) wrong("an integer");
            if (*i < INT32_MIN || *i > INT32_MAX) wrong("an integer of moderate size");
            *p = int(*i);
          } else if constexpr (std::is_same_v<T, std::string>) {
            auto s = node.value_exact<std::string>();
            if (!s) wrong("a string");
            *p = *s;
          } else {
            auto b = node.value_exact<bool>();
            if (!b) wrong("true or false");
            *p = *b;
          }
        },
        e->target);
    e->from_config = true;
  };

  for (const auto& [k, node] : root) {
    const std::string key(k.str());
    if (key.empty())
      throw ParameterError("config", "parameter 'config': " + config_path_ + " has an empty key");
    if (const auto* tbl = node.as_table()) {
      bool known_section = false;
      for (const auto& e : entries_) known_section |= e.section == key;
      if (!known_section)
        throw ParameterError(key, "table [" + key + "] in " + config_path_ +
                                      " is not a parameter group of this command (see --help)");
      for (const auto& [k2, n2] : *tbl) {
        if (n2.is_table() || n2.is_array())
          throw ParameterError(std::string(k2.str()), "parameter '" + key + "." +
                                                          std::string(k2.str()) + "' in " +
                                                          config_path_ + " must be a single value");
        apply(key, std::string(k2.str()), n2);
      }
    } else if (node.is_array()) {
      throw ParameterError(key, "parameter '" + key + "' in " + config_path_ + " must be a single value");
    } else {
      apply("", key, node);
    }
  }
}

std::map<std::string, std::variant<double, long long, std::string>> ParamRegistry::values() const {
  std::map<std::string, std::variant<double, long long, std::string>> m;
  for (const auto& e : entries_)
    std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, double>) m[e.name] = *p;
          else if constexpr (std::is_same_v<T, std::string>) m[e.name] = *p;
          else m[e.name] = static_cast<long long>(*p);
        },
        e.target);
  return m;
}

}  // namespace groove::app
