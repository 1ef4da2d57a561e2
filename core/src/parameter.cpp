#include "groove/core/parameter.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace groove {

namespace {
std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}
}  // namespace

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool lo_ok = lo_open ? v > lo : v >= lo;
  const bool hi_ok = hi_open ? v < hi : v <= hi;
  return lo_ok && hi_ok;
}

std::string Range::describe(const std::string& name) const {
  std::string s;
  if (std::isfinite(lo)) s += num(lo) + (lo_open ? " < " : " <= ");
  s += name;
  if (std::isfinite(hi)) s += (hi_open ? " < " : " <= ") + num(hi);
  if (!std::isfinite(lo) && !std::isfinite(hi)) s += " finite";
  return s;
}

Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
Range nonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
Range openInterval(double lo, double hi) { return {lo, hi, true, true}; }
Range closedInterval(double lo, double hi) { return {lo, hi, false, false}; }
Range halfOpen(double lo, double hi) { return {lo, hi, false, true}; }

void require(const std::string& name, double v, const Range& r) {
  if (!r.contains(v))
    throw ParameterError(name, "parameter '" + name + "' = " + num(v) +
                                   " is out of range; allowed: " + r.describe(name));
}

void require(const std::string& name, bool ok, const std::string& message) {
  if (!ok) throw ParameterError(name, "parameter '" + name + "': " + message);
}

}  // namespace groove
