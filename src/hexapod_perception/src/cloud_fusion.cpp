#include "hexapod_perception/cloud_fusion.h"

#include <hexapod_description/statistics.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

namespace hexapod_perception {

FusionStats CloudFusion::process(const Cloud& cloud, const Eigen::Isometry3f& map_T_sensor,
                                 const Eigen::Vector3f& robot, TerrainMap& map) {
  FusionStats s;
  const auto t0 = std::chrono::steady_clock::now();
  s.counts = filter_.apply(cloud, map_T_sensor, map.keepBox(robot), filtered_);
  s.filter_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  s.insert = map.insert(filtered_, map_T_sensor.translation(), robot);
  return s;
}

void RollingStats::add(double v) {
  last_ = v;
  if (samples_.size() < capacity_) {
    samples_.push_back(v);
  } else {
    samples_[next_] = v;
    next_ = (next_ + 1) % capacity_;
  }
}

double RollingStats::mean() const {
  if (samples_.empty()) return 0.0;
  return std::accumulate(samples_.begin(), samples_.end(), 0.0) / static_cast<double>(samples_.size());
}

double RollingStats::quantile(double q) const {
  return samples_.empty() ? 0.0 : hexapod_description::percentile(samples_, q);
}

double RollingStats::max() const {
  return samples_.empty() ? 0.0 : *std::max_element(samples_.begin(), samples_.end());
}

}  // namespace hexapod_perception
