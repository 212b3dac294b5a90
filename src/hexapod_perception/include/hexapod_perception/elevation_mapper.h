#pragma once
/// @file elevation_mapper.h
/// @brief The one owner of the perception map (voxblox's TsdfServer pattern, without ROS): holds
///        the TerrainMap and the cloud filter, and runs insertion (filter + OctoMap update),
///        extraction (elevation + edge grid around the robot) and maintenance (crop + prune).
///        Thread-safe: one thread may insert while others extract; insertion filters the cloud
///        outside the map lock and holds the lock only for the tree update, extraction shares it.
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <shared_mutex>
#include <vector>

#include <Eigen/Geometry>

#include "hexapod_perception/cloud_filter.h"
#include "hexapod_perception/cloud_fusion.h"
#include "hexapod_perception/elevation_grid.h"
#include "hexapod_perception/terrain_map.h"

namespace hexapod_perception {

/// Everything the mapper needs: the map, the filter chain, the grid window and the edge detector.
struct ElevationMapperConfig {
  TerrainMapConfig map;
  CloudFilterConfig filter;
  ElevationGridConfig grid;
  EdgeDetectorConfig edge;
  /// Validates each part and their consistency (voxel size = map resolution, grid band inside the
  /// map band); throws the first error naming the parameter.
  void validate() const;
};

/// The robot pose a map state refers to: base_link position [m] and heading [rad] in the map frame.
struct RobotPose {
  Eigen::Vector3d position{0, 0, 0};
  double yaw = 0.0;
  std::uint64_t stamp_ns = 0;  ///< time stamp of the cloud this pose belongs to [ns] (0: none)
};

/// Size of the map, for diagnostics.
struct MapSize {
  std::size_t tree_nodes = 0;
  std::size_t bytes = 0;
};

class ElevationMapper {
 public:
  /// Validates `config` (throws on a bad parameter).
  explicit ElevationMapper(const ElevationMapperConfig& config);

  /// Filters one raw cloud (sensor optical frame) and integrates it; records `robot` as the pose of
  /// the latest map state. Safe against concurrent extract()/markers; one inserting thread at a time
  /// (a second one waits). With deferred_crop the caller runs maintain() after publishing.
  /// @param cloud         raw cloud in the optical frame [m]
  /// @param map_T_sensor  sensor pose in the map frame at the cloud's stamp
  /// @param robot         base_link pose at the cloud's stamp
  /// @param self          robot parts (map frame) removed from this cloud; empty = none
  FusionStats insert(const Cloud& cloud, const Eigen::Isometry3f& map_T_sensor, const RobotPose& robot,
                     const std::vector<SelfCapsule>& self);

  /// The elevation + edge grid of the window around `robot` (the published grid).
  ElevationGrid extract(const RobotPose& robot) const;
  /// Pose (and stamp) of the newest inserted cloud, read together; false if nothing was inserted yet.
  bool latestPose(RobotPose& robot) const;
  /// Crops (and prunes) the map around the latest pose if due; returns the time it took [ms]
  /// (0 if nothing was due or nothing was inserted).
  double maintain();
  /// Forgets the map (the latest pose is kept, so the grid window still follows the robot).
  void clear();
  /// Calls f(centre) for every occupied voxel, centre in the map frame [m], under the shared lock.
  template <typename F>
  void forEachOccupied(F&& f) const {
    std::shared_lock<std::shared_mutex> lock(map_mutex_);
    map_.columns().forEach([&](std::uint16_t kx, std::uint16_t ky, const ColumnCell& c) {
      f(Eigen::Vector3d(map_.keyToCoord(kx), map_.keyToCoord(ky), map_.keyToCoord(c.kz)));
    });
  }
  MapSize size() const;
  const ElevationMapperConfig& config() const { return config_; }

 private:
  ElevationMapperConfig config_;
  std::mutex insert_mutex_;  ///< one inserter at a time: guards filter_ and filtered_
  CloudFilter filter_;
  Cloud filtered_;
  mutable std::shared_mutex map_mutex_;  ///< unique: tree update, crop, clear; shared: reads
  TerrainMap map_;
  RobotPose latest_;     ///< guarded by map_mutex_
  bool has_data_ = false;  ///< guarded by map_mutex_
};

}  // namespace hexapod_perception
