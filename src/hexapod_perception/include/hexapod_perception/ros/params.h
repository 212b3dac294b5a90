#pragma once
/// @file params.h
/// @brief The one place where rosparams become the core's Config structs (voxblox's ros_params.h
///        pattern). Both nodelets call loadParams() on their private handle with the same YAML
///        (config/perception.yaml); every value is validated and a bad one throws ConfigError
///        naming the parameter, its value and the allowed range.
#include <string>
#include <vector>

#include <ros/node_handle.h>

#include "hexapod_perception/cloud_filter.h"
#include "hexapod_perception/config_error.h"
#include "hexapod_perception/elevation_grid.h"
#include "hexapod_perception/terrain_map.h"

namespace hexapod_perception {
namespace ros_layer {

/// Everything the perception nodelets read from the parameter server.
struct PerceptionParams {
  TerrainMapConfig map;
  CloudFilterConfig filter;
  ElevationGridConfig grid;
  EdgeDetectorConfig edge;
  std::string map_frame = "odom";          ///< fixed frame of the map and the grid
  std::string robot_frame = "base_link";   ///< the window follows this frame
  std::string cloud_topic = "/camera/depth/points";
  std::string map_name = "default";        ///< key of the shared map in the in-process registry
  std::string update_topic = "/perception/map_updated";  ///< fusion -> elevation trigger (intra-process)
  int cloud_queue_size = 10;               ///< tf2 MessageFilter queue [clouds] (10 = 0.33 s at 30 Hz)
  double tf_wait_warn = 0.2;               ///< warn when a cloud waited this long for its TF [s]
  double idle_publish_rate = 2.0;          ///< re-publish rate when no cloud arrives [Hz]
  double stale_timeout = 0.5;              ///< no cloud for this long = camera stale [s]
  double points_rate = 5.0;                ///< /elevation_map/points and /edges rate limit [Hz]
  double markers_rate = 1.0;               ///< /octomap/occupied rate limit [Hz]
  double diagnostics_rate = 1.0;           ///< /diagnostics rate [Hz]
  /// Self-filter: for each leg prefix, capsules along the TF chain prefix+suffix[0] -> [1] -> ...
  /// (default thigh -> shank -> foot origins) of radius self_filter_radius; points inside are removed.
  bool self_filter = true;
  std::vector<std::string> self_filter_legs{"rf", "rm", "rr", "lr", "lm", "lf"};
  std::vector<std::string> self_filter_chain{"_thigh", "_shank", "_foot"};
  double self_filter_radius = 0.04;        ///< [m] (shank 0.015, thigh 0.025, foot 0.02 + margin)
  double self_filter_wait = 2.0;           ///< [s] hold clouds this long after the first one for the legs' TF
  void validate() const;
};

namespace detail_params {
template <typename T>
void get(const ros::NodeHandle& nh, const std::string& name, T& value) {
  nh.param(name, value, value);
}
inline void getInt(const ros::NodeHandle& nh, const std::string& name, int& value) { nh.param(name, value, value); }
}  // namespace detail_params

inline void PerceptionParams::validate() const {
  map.validate();
  filter.validate();
  grid.validate(map.resolution);
  edge.validate();
  if (filter.voxel_size != 0.0 && std::abs(filter.voxel_size - map.resolution) > 1e-9)
    throw ConfigError("cloud_filter.voxel_size", hexapod_perception::detail::toString(filter.voxel_size),
                      "0 (off) or equal to terrain_map.resolution = " +
                          hexapod_perception::detail::toString(map.resolution));
  if (map_frame.empty()) throw ConfigError("map_frame", "''", "a non-empty frame id");
  if (robot_frame.empty()) throw ConfigError("robot_frame", "''", "a non-empty frame id");
  hexapod_perception::detail::requireRange("cloud_queue_size", cloud_queue_size, 1, 1000);
  hexapod_perception::detail::requireRange("tf_wait_warn", tf_wait_warn, 0.0, 10.0);
  hexapod_perception::detail::requireRange("idle_publish_rate", idle_publish_rate, 0.1, 100.0);
  hexapod_perception::detail::requireRange("stale_timeout", stale_timeout, 0.05, 60.0);
  hexapod_perception::detail::requireRange("points_rate", points_rate, 0.0, 100.0);
  hexapod_perception::detail::requireRange("markers_rate", markers_rate, 0.0, 100.0);
  hexapod_perception::detail::requireRange("diagnostics_rate", diagnostics_rate, 0.1, 100.0);
  hexapod_perception::detail::requireRange("self_filter.radius", self_filter_radius, 0.0, 0.3);
  hexapod_perception::detail::requireRange("self_filter.wait", self_filter_wait, 0.0, 60.0);
  if (self_filter && self_filter_chain.size() < 2)
    throw ConfigError("self_filter.chain", std::to_string(self_filter_chain.size()) + " frames",
                      "at least 2 frame suffixes (one capsule per consecutive pair)");
  // The map must hold the grid's band (nothing outside the map band is ever inserted).
  if (grid.band_min < map.band_min || grid.band_max > map.band_max)
    throw ConfigError("elevation_grid.band_min/band_max",
                      "[" + hexapod_perception::detail::toString(grid.band_min) + ", " +
                          hexapod_perception::detail::toString(grid.band_max) + "]",
                      "inside terrain_map.band_min/band_max");
}

/// Reads all parameters below `nh` (private handle) over the defaults and validates them.
inline PerceptionParams loadParams(const ros::NodeHandle& nh) {
  using detail_params::get;
  using detail_params::getInt;
  PerceptionParams p;
  get(nh, "map_frame", p.map_frame);
  get(nh, "robot_frame", p.robot_frame);
  get(nh, "cloud_topic", p.cloud_topic);
  get(nh, "map_name", p.map_name);
  get(nh, "update_topic", p.update_topic);
  getInt(nh, "cloud_queue_size", p.cloud_queue_size);
  get(nh, "tf_wait_warn", p.tf_wait_warn);
  get(nh, "idle_publish_rate", p.idle_publish_rate);
  get(nh, "stale_timeout", p.stale_timeout);
  get(nh, "points_rate", p.points_rate);
  get(nh, "markers_rate", p.markers_rate);
  get(nh, "diagnostics_rate", p.diagnostics_rate);

  get(nh, "cloud_filter/min_depth", p.filter.min_depth);
  get(nh, "cloud_filter/max_depth", p.filter.max_depth);
  get(nh, "cloud_filter/voxel_size", p.filter.voxel_size);
  get(nh, "self_filter/enabled", p.self_filter);
  get(nh, "self_filter/legs", p.self_filter_legs);
  get(nh, "self_filter/chain", p.self_filter_chain);
  get(nh, "self_filter/radius", p.self_filter_radius);
  get(nh, "self_filter/wait", p.self_filter_wait);

  TerrainMapConfig& m = p.map;
  get(nh, "terrain_map/resolution", m.resolution);
  get(nh, "terrain_map/prob_hit", m.prob_hit);
  get(nh, "terrain_map/prob_miss", m.prob_miss);
  get(nh, "terrain_map/clamp_min", m.clamp_min);
  get(nh, "terrain_map/clamp_max", m.clamp_max);
  get(nh, "terrain_map/occupancy_threshold", m.occupancy_threshold);
  std::string mode = toString(m.mode);
  get(nh, "terrain_map/insert_mode", mode);
  m.mode = insertModeFromString(mode);
  get(nh, "terrain_map/carve_free_space", m.carve_free_space);
  getInt(nh, "terrain_map/merge_stop_voxels", m.merge_stop_voxels);
  getInt(nh, "terrain_map/carve_interleave", m.carve_interleave);
  get(nh, "terrain_map/free_cache", m.free_cache);
  get(nh, "terrain_map/max_range", m.max_range);
  get(nh, "terrain_map/keep_half_size", m.keep_half_size);
  get(nh, "terrain_map/band_min", m.band_min);
  get(nh, "terrain_map/band_max", m.band_max);
  get(nh, "terrain_map/crop_distance", m.crop_distance);
  getInt(nh, "terrain_map/crop_every", m.crop_every);
  get(nh, "terrain_map/deferred_crop", m.deferred_crop);
  get(nh, "terrain_map/prune_on_crop", m.prune_on_crop);
  get(nh, "terrain_map/height_gain", m.height_gain);

  getInt(nh, "elevation_grid/rows", p.grid.rows);
  getInt(nh, "elevation_grid/cols", p.grid.cols);
  get(nh, "elevation_grid/resolution", p.grid.resolution);
  get(nh, "elevation_grid/offset_ahead", p.grid.offset_ahead);
  get(nh, "elevation_grid/band_min", p.grid.band_min);
  get(nh, "elevation_grid/band_max", p.grid.band_max);
  getInt(nh, "edge_detector/radius", p.edge.radius);
  p.validate();
  return p;
}

}  // namespace ros_layer
}  // namespace hexapod_perception
