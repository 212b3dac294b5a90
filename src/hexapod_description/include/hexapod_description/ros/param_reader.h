/**
 * @file param_reader.h
 * @brief Reads one ROS parameter and validates it with validation.h, for every package's `ros/params.h`
 *        (header-only). A bad value throws ParameterError naming the resolved parameter
 *        ("/stack/controller/max_vx = 5 is out of range: allowed [0, 0.5] m/s").
 */
#pragma once

#include "hexapod_description/validation.h"

#include <ros/node_handle.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace hexapod_description {
namespace ros_params {

/// The parameter's full name, as a user would look it up with `rosparam get`.
inline std::string fullName(const ros::NodeHandle& nh, const std::string& name) { return nh.resolveName(name); }

/// `name` or `fallback` when unset, without a range check (strings, booleans).
template <typename T>
T read(const ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  T v = fallback;
  nh.param<T>(name, v, fallback);
  return v;
}

/// A number in [lo, hi].
template <typename T>
T readInRange(const ros::NodeHandle& nh, const std::string& name, T fallback, T lo, T hi, const std::string& unit = "") {
  const T v = read<T>(nh, name, fallback);
  validation::requireRange(fullName(nh, name), v, lo, hi, unit);
  return v;
}

/// A number in (lo, hi].
template <typename T>
T readInRangeOpenLow(const ros::NodeHandle& nh, const std::string& name, T fallback, T lo, T hi,
                     const std::string& unit = "") {
  const T v = read<T>(nh, name, fallback);
  validation::requireRangeOpenLow(fullName(nh, name), v, lo, hi, unit);
  return v;
}

/// A string from `options`.
inline std::string readChoice(const ros::NodeHandle& nh, const std::string& name, const std::string& fallback,
                              const std::vector<std::string>& options) {
  const std::string v = read<std::string>(nh, name, fallback);
  validation::requireOneOf(fullName(nh, name), v, options);
  return v;
}

/// A list of exactly 3 finite numbers (e.g. [x, y, z] gains); `fallback` when unset.
inline Eigen::Vector3d readVector3(const ros::NodeHandle& nh, const std::string& name, const Eigen::Vector3d& fallback) {
  std::vector<double> v;
  if (!nh.getParam(name, v)) return fallback;
  validation::requireSize(fullName(nh, name), v.size(), 3);
  for (int k = 0; k < 3; ++k) validation::requireFinite(fullName(nh, name) + "[" + std::to_string(k) + "]", v[k]);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

}  // namespace ros_params
}  // namespace hexapod_description
