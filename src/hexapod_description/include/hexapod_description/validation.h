/**
 * @file validation.h
 * @brief The stack's one parameter-validation helper (ROS-free, header-only). Every package's core
 *        `Config::validate()` and every `ros/params.h` reports a bad value through it, with one error type
 *        that names the parameter, its value and the allowed range:
 *          "controller.max_vx = 5 is out of range: allowed [0, 0.5] m/s"
 */
#pragma once

#include <cmath>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexapod_description {

/// A parameter outside its allowed range. what() reads "<name> = <value> is out of range: allowed <allowed>".
class ParameterError : public std::invalid_argument {
 public:
  ParameterError(const std::string& name, const std::string& value, const std::string& allowed)
      : std::invalid_argument(name + " = " + value + " is out of range: allowed " + allowed),
        name_(name),
        value_(value),
        allowed_(allowed) {}
  const std::string& name() const { return name_; }        ///< the parameter, e.g. "grid.rows"
  const std::string& value() const { return value_; }      ///< its value as text
  const std::string& allowed() const { return allowed_; }  ///< the allowed range or set, with units

 private:
  std::string name_, value_, allowed_;
};

namespace validation {

template <typename T>
std::string toText(const T& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
inline std::string withUnit(std::string range, const std::string& unit) {
  return unit.empty() ? range : range + " " + unit;
}

/// lo <= v <= hi (NaN fails).
template <typename T>
void requireRange(const std::string& name, T v, T lo, T hi, const std::string& unit = "") {
  if (!(v >= lo && v <= hi))
    throw ParameterError(name, toText(v), withUnit("[" + toText(lo) + ", " + toText(hi) + "]", unit));
}
/// lo < v <= hi (NaN fails).
template <typename T>
void requireRangeOpenLow(const std::string& name, T v, T lo, T hi, const std::string& unit = "") {
  if (!(v > lo && v <= hi))
    throw ParameterError(name, toText(v), withUnit("(" + toText(lo) + ", " + toText(hi) + "]", unit));
}
/// v > 0 and finite.
template <typename T>
void requirePositive(const std::string& name, T v, const std::string& unit = "") {
  if (!(v > T(0) && std::isfinite(static_cast<double>(v))))
    throw ParameterError(name, toText(v), withUnit("(0, inf)", unit));
}
/// v >= 0 and finite.
template <typename T>
void requireNonNegative(const std::string& name, T v, const std::string& unit = "") {
  if (!(v >= T(0) && std::isfinite(static_cast<double>(v))))
    throw ParameterError(name, toText(v), withUnit("[0, inf)", unit));
}
/// A finite number.
inline void requireFinite(const std::string& name, double v, const std::string& unit = "") {
  if (!std::isfinite(v)) throw ParameterError(name, toText(v), withUnit("a finite number", unit));
}
/// lo < hi, both finite: e.g. a height band [lo, hi].
inline void requireOrdered(const std::string& name_lo, double lo, const std::string& name_hi, double hi) {
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi))
    throw ParameterError(name_lo, toText(lo), "finite and < " + name_hi + " = " + toText(hi));
}
/// v is one of `options`.
inline void requireOneOf(const std::string& name, const std::string& v, const std::vector<std::string>& options) {
  for (const auto& o : options)
    if (v == o) return;
  std::string set = "{";
  for (size_t i = 0; i < options.size(); ++i) set += (i ? ", " : "") + options[i];
  throw ParameterError(name, "\"" + v + "\"", set + "}");
}
/// A list of exactly `n` values.
inline void requireSize(const std::string& name, size_t size, size_t n) {
  if (size != n) throw ParameterError(name, toText(size) + " values", "exactly " + toText(n) + " values");
}
/// A non-empty string.
inline void requireNonEmpty(const std::string& name, const std::string& v) {
  if (v.empty()) throw ParameterError(name, "\"\"", "a non-empty string");
}

}  // namespace validation
}  // namespace hexapod_description
