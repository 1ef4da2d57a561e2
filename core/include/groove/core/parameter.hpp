#pragma once
// Validated parameters: every input is range-checked where it enters, and a bad
// value raises ParameterError naming the parameter and its allowed range. The CLI
// turns that into exit status 2 before anything is written.
#include <stdexcept>
#include <string>

namespace groove {

class ParameterError : public std::runtime_error {
 public:
  ParameterError(std::string parameter, const std::string& message)
      : std::runtime_error(message), parameter_(std::move(parameter)) {}
  const std::string& parameter() const { return parameter_; }

 private:
  std::string parameter_;
};

/// An interval with open or closed ends; infinite ends are written as +-inf.
struct Range {
  double lo, hi;
  bool lo_open = true, hi_open = true;
  bool contains(double v) const;
  /// "0 < nu < 0.5" style text for messages and --help.
  std::string describe(const std::string& name) const;
};

Range positive();                      // 0 < x
Range nonNegative();                   // 0 <= x
Range openInterval(double lo, double hi);
Range closedInterval(double lo, double hi);
Range halfOpen(double lo, double hi);  // lo <= x < hi

/// Throws ParameterError unless v is finite and inside r.
void require(const std::string& name, double v, const Range& r);
/// Throws ParameterError with `message` unless `ok`.
void require(const std::string& name, bool ok, const std::string& message);

}  // namespace groove
