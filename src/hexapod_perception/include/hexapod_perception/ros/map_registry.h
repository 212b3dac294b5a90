#pragma once
/// @file map_registry.h
/// @brief In-process registry through which CloudFusionNodelet (writer) and ElevationMapNodelet
///        (reader) share one TerrainMap without copying it. Both nodelets live in one manager
///        (one process, one loaded plugin library), so a function-local static is shared; the map
///        is created by whichever nodelet starts first, with the same validated config.
///        Why a registry rather than one nodelet with two timers: the issue asks for two nodelets
///        (ingest vs. publish), and keeping them apart lets the manager run insertion and
///        extraction on different worker threads, guarded by a reader/writer lock, so a slow
///        insertion never delays a read of the previous map more than one lock hand-over.
#include <atomic>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <string>

#include <Eigen/Core>
#include <ros/time.h>

#include "hexapod_perception/terrain_map.h"

namespace ros {
class NodeHandle;
}
namespace tf2_ros {
class Buffer;
}

namespace hexapod_perception {
namespace ros_layer {

/// The shared map and the pose it was last updated at.
struct SharedMap {
  explicit SharedMap(const TerrainMapConfig& c) : map(c) {}
  mutable std::shared_mutex mutex;  ///< unique: insert/clear; shared: extraction, markers
  TerrainMap map;
  // Guarded by mutex:
  ros::Time stamp;                        ///< newest cloud fused
  Eigen::Vector3d robot{0, 0, 0};         ///< base_link at that cloud's stamp [m]
  double yaw = 0.0;                       ///< base_link heading at that stamp [rad]
  bool has_data = false;
  std::atomic<unsigned> clears{0};        ///< number of clear_map calls
};

/// Returns the map registered under `name`, creating it with `config` if absent.
/// Throws std::invalid_argument if it exists with a different resolution.
std::shared_ptr<SharedMap> acquireSharedMap(const std::string& name, const TerrainMapConfig& config);

/// One TF buffer (10 s) and listener (its own spin thread) for the nodelets of this process, so /tf is received
/// and stored once, not once per nodelet. Created by the first caller with its node handle.
std::shared_ptr<tf2_ros::Buffer> acquireTfBuffer(ros::NodeHandle& nh);

}  // namespace ros_layer
}  // namespace hexapod_perception
