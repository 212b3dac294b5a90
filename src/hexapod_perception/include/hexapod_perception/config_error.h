#pragma once
/// @file config_error.h
/// @brief Exception thrown by every Config::validate() of the core: names the parameter, its value
///        and the allowed range, so a bad YAML entry is reported at start-up, not as a wrong map.
#include <sstream>
#include <stdexcept>
#include <string>

namespace hexapod_perception {

/// Thrown by Config::validate(); what() reads "<param> = <value> is invalid: must be <range>".
class ConfigError : public std::invalid_argument {
 public:
  ConfigError(const std::string& param, const std::string& value, const std::string& allowed)
      : std::invalid_argument(param + " = " + value + " is invalid: must be " + allowed),
        param_(param) {}
  const std::string& param() const { return param_; }

 private:
  std::string param_;
};

namespace detail {
template <typename T>
std::string toString(const T& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
/// Throws ConfigError unless lo <= v <= hi (inclusive).
template <typename T>
void requireRange(const std::string& name, T v, T lo, T hi) {
  if (!(v >= lo && v <= hi))
    throw ConfigError(name, toString(v), "in [" + toString(lo) + ", " + toString(hi) + "]");
}
/// Throws ConfigError unless lo < v <= hi.
template <typename T>
void requireRangeOpenLow(const std::string& name, T v, T lo, T hi) {
  if (!(v > lo && v <= hi))
    throw ConfigError(name, toString(v), "in (" + toString(lo) + ", " + toString(hi) + "]");
}
}  // namespace detail
}  // namespace hexapod_perception
