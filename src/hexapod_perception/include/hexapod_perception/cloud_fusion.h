#pragma once
/// @file cloud_fusion.h
/// @brief One cloud through the whole core pipeline (filter -> insert), with per-stage timings.
///        The same two stages ElevationMapper::insert runs (which takes the map lock for the insertion
///        only); used by the tests and hexapod_perception_bench on a TerrainMap of their own.
#include <cstddef>
#include <vector>

#include "hexapod_perception/cloud_filter.h"
#include "hexapod_perception/terrain_map.h"

namespace hexapod_perception {

/// Result of CloudFusion::process.
struct FusionStats {
  FilterCounts counts;
  InsertStats insert;
  double filter_ms = 0.0;  ///< NaN removal + depth limits + transform + crop + voxel grid [ms]
};

/// Filters a sensor-frame cloud and inserts it into a TerrainMap (not owned).
class CloudFusion {
 public:
  explicit CloudFusion(const CloudFilterConfig& filter_config) : filter_(filter_config) {}

  /// @param cloud          raw cloud in the optical frame [m]
  /// @param map_T_sensor   sensor pose in the map frame at the cloud's stamp
  /// @param robot          base_link position in the map frame at the cloud's stamp [m]
  FusionStats process(const Cloud& cloud, const Eigen::Isometry3f& map_T_sensor,
                      const Eigen::Vector3f& robot, TerrainMap& map);

  const Cloud& filtered() const { return filtered_; }
  /// Robot parts (map frame) removed from the following clouds (CloudFilter::setSelfCapsules).
  void setSelfCapsules(const std::vector<SelfCapsule>& capsules) { filter_.setSelfCapsules(capsules); }

 private:
  CloudFilter filter_;
  Cloud filtered_;
};

/// Rolling window of samples with median / p95 / max (for diagnostics and the benchmark).
class RollingStats {
 public:
  explicit RollingStats(std::size_t capacity = 300) : capacity_(capacity) {}
  void add(double v);
  std::size_t count() const { return samples_.size(); }
  double last() const { return last_; }
  double mean() const;
  /// q in [0, 1] (hexapod_description::percentile, nearest rank); 0 if empty.
  double quantile(double q) const;
  double max() const;
  void clear() { samples_.clear(); next_ = 0; }

 private:
  std::size_t capacity_;
  std::vector<double> samples_;
  std::size_t next_ = 0;
  double last_ = 0.0;
};

}  // namespace hexapod_perception
