/// @file statistics.h
/// @brief Order statistics for benchmarks, tests and run reports (ROS-free, header-only).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace hexapod_description {

/// The q-quantile (q in [0, 1]) of `values`, nearest rank: the order statistic of rank
/// round(q (n - 1)), so q = 0.5 is the median and 0.99 the p99 (a value that occurred). NaN if empty.
inline double percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const size_t k = std::min(values.size() - 1, static_cast<size_t>(pos + 0.5));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

}  // namespace hexapod_description
