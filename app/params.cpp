#include "params.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "groove/core/parameter.hpp"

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
// Why `s` is not a value of real parameter `name` ("" when it is one).
std::string realError(const std::string& name, const std::string& s) {
  const std::string p = "parameter '" + name + "': ";
  if (s.empty()) return p + "an empty value is not a number";
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0') return p + "'" + s + "' is not a number";
  if (!std::isfinite(x)) return p + "'" + s + "' is not a finite number";
  const std::string m = magnitudeError(x);
  return m.empty() ? m : p + s + ": " + m;
}
CLI::Validator finiteNumber(const std::string& name) {
  return CLI::Validator([name](std::string& s) { return realError(name, s); }, "", "finite number");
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
  CLI::Option* o = nullptr;
  if (cmd_)
    o = cmd_->add_option("--" + name, *value, withUnit(help, unit))
            ->capture_default_str()
            ->type_name("FLOAT")
            ->check(finiteNumber(name))
            ->group(section);
  entries_.push_back({section, name, value, o, withUnit(help, unit), unit, *value});
  return o;
}

CLI::Option* ParamRegistry::add(const std::string& section, const std::string& name, int* value,
                                const std::string& help) {
  CLI::Option* o = nullptr;
  if (cmd_)
    o = cmd_->add_option("--" + name, *value, help)
            ->capture_default_str()
            ->type_name("INT")
            ->check(nonEmpty(name))
            ->group(section);
  entries_.push_back({section, name, value, o, help, "", (long long)*value});
  return o;
}

CLI::Option* ParamRegistry::add(const std::string& section, const std::string& name,
                                std::string* value, const std::string& help) {
  CLI::Option* o = nullptr;
  if (cmd_) o = cmd_->add_option("--" + name, *value, help)->capture_default_str()->group(section);
  entries_.push_back({section, name, value, o, help, "", *value});
  return o;
}

CLI::Option* ParamRegistry::addFlag(const std::string& section, const std::string& name,
                                    bool* value, const std::string& help) {
  CLI::Option* o = nullptr;
  if (cmd_) o = cmd_->add_flag("--" + name, *value, help)->group(section);
  entries_.push_back({section, name, value, o, help, "", (long long)*value});
  return o;
}

void ParamRegistry::assign(const std::string& raw_key, const std::string& text) {
  const std::string key = normalise(raw_key);
  Entry* e = find(key);
  if (!e)
    throw ParameterError(key, "parameter '" + key + "' is not a parameter of this command (see --help)");
  auto wrong = [&](const std::string& why) {
    throw ParameterError(key, "parameter '" + key + "': '" + text + "' " + why);
  };
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) {
          const std::string why = realError(key, text);
          if (!why.empty()) throw ParameterError(key, why);
          *p = std::strtod(text.c_str(), nullptr);
        } else if constexpr (std::is_same_v<T, int>) {
          char* end = nullptr;
          errno = 0;
          const long long i = std::strtoll(text.c_str(), &end, 10);
          if (text.empty() || *end != '\0') wrong("is not an integer");
          if (errno == ERANGE || i < INT32_MIN || i > INT32_MAX) wrong("is not an integer of moderate size");
          *p = int(i);
        } else if constexpr (std::is_same_v<T, std::string>) {
          *p = text;
        } else {
          if (text != "true" && text != "false") wrong("must be true or false");
          *p = text == "true";
        }
      },
      e->target);
  // a switch left off is not given, as on the command line
  e->assigned = !std::holds_alternative<bool*>(e->target) || text == "true";
}

void ParamRegistry::addConfigOption() {
  cmd_->add_option("--config", config_path_,
                  "TOML file with any of these parameters (top level or in a table named after "
                  "the group: [material], [friction], ...); flags override it")
      ->type_name("FILE.toml");
  cmd_->add_option("--write-config", write_config_path_,
                  "write every parameter of this command with its value (defaults, the config's "
                  "and the flags') as a TOML file for --config, and exit without running")
      ->type_name("FILE.toml");
}

ParamRegistry::Entry* ParamRegistry::find(const std::string& key) {
  for (auto& e : entries_)
    if (e.name == key) return &e;
  return nullptr;
}

bool ParamRegistry::given(const std::string& name) const {
  asked_.insert(name);
  for (const auto& e : entries_)
    if (e.name == name) return e.onCommandLine() || e.assigned;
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
    if (e->onCommandLine()) return;  // the flag wins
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
    e->assigned = true;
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

ParamRegistry::Values ParamRegistry::values() const {
  Values m;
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

std::map<std::string, std::string> ParamRegistry::units() const {
  std::map<std::string, std::string> m;
  for (const auto& e : entries_)
    if (!e.unit.empty()) m[e.name] = e.unit;
  return m;
}

}  // namespace groove::app

namespace groove::app {

void ParamRegistry::adopt(const Values& m, const std::function<bool(const std::string&)>& skip) {
  for (auto& e : entries_) {
    if (e.onCommandLine() || e.assigned) continue;  // given: the caller checks it
    std::string key = e.name;
    std::replace(key.begin(), key.end(), '-', '_');
    auto it = m.find(key);
    if (skip(key) || it == m.end()) continue;
    bool differs = false;
    std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::string>) {
            if (const auto* v = std::get_if<T>(&it->second)) {
              differs = *p != *v;
              *p = *v;
            }
          } else if (const auto* v = std::get_if<long long>(&it->second)) {
            differs = static_cast<long long>(*p) != *v;
            *p = static_cast<T>(*v);
          }
        },
        e.target);
    // (an input such as groove-width or grading changes what its default would have been)
    e.assigned = differs;
  }
}

namespace {
std::string tomlString(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      q += buf;
    } else {
      q += c;
    }
  }
  return q + "\"";
}
std::string tomlReal(double x) {
  char buf[32];
  for (int p = 6; p <= 17; ++p) {  // the shortest text that reads back as x
    std::snprintf(buf, sizeof buf, "%.*g", p, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  std::string t = buf;
  return t.find_first_of(".e") == std::string::npos ? t + ".0" : t;  // a TOML float
}
}  // namespace

std::string ParamRegistry::entryText(const Entry& e, bool commented) const {
  const std::string value = std::visit(
      [](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) return tomlReal(*p);
        else if constexpr (std::is_same_v<T, std::string>) return tomlString(*p);
        else if constexpr (std::is_same_v<T, bool>) return *p ? "true" : "false";
        else return std::to_string(*p);
      },
      e.target);
  return "# " + e.help + "\n" + (commented ? "# " : "") + e.name + " = " + value + "\n";
}

void ParamRegistry::writeConfig(const std::set<std::string>& commented) const {
  std::ostringstream out;
  out << "# groove " << (cmd_ ? cmd_->get_name() : std::string("command")) << " parameters (read with --config FILE.toml; flags override it).\n"
      << "# Units are consistent and user-chosen; [-] is dimensionless.\n";
  const Values now = values();
  std::vector<std::string> sections;
  for (const auto& e : entries_)
    if (std::find(sections.begin(), sections.end(), e.section) == sections.end()) sections.push_back(e.section);
  for (const auto& section : sections) {
    out << "\n[" << section << "]\n";
    for (const auto& e : entries_) {
      if (e.section != section) continue;
      const bool unset = asked_.count(e.name) && !given(e.name) && now.at(e.name) == e.initial;
      out << entryText(e, unset || commented.count(e.name));
    }
  }
  writeTextFile(write_config_path_, out.str(), "write-config");
}

std::string ParamRegistry::flatConfigText(const std::set<std::string>& active,
                                          const std::set<std::string>& skip) const {
  std::string out, section;
  for (const auto& e : entries_) {
    if (skip.count(e.name)) continue;
    if (e.section != section) out += "# -- " + (section = e.section) + " --\n";
    out += entryText(e, !active.count(e.name));
  }
  return out;
}

void writeTextFile(const std::string& path, const std::string& text, const std::string& parameter) {
  namespace fs = std::filesystem;
  const fs::path target(path), dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string tmp = path + ".part";
  bool ok = fs::is_directory(dir) && !fs::is_directory(target);
  if (ok) {
    std::ofstream f(tmp);
    f << text;
    f.close();
    ok = bool(f);
  }
  if (!ok) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw ParameterError(parameter, "parameter '" + parameter + "': cannot write '" + path + "'");
  }
  fs::rename(tmp, target);
}

}  // namespace groove::app
