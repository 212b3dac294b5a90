#pragma once
/// @file params.h
/// @brief The one place where rosparams become the core's Config structs (voxblox's ros_params.h
///        pattern). ElevationMappingNodelet calls loadParams() once on its private handle
///        (config/perception.yaml); every value is validated and a bad one throws
///        hexapod_description::ParameterError naming the parameter, its value and the allowed range.
#include <initializer_list>
#include <string>
#include <utility>

#include <hexapod_description/ros/param_reader.h>
#include <ros/node_handle.h>

#include "hexapod_perception/elevation_mapper.h"

namespace hexapod_perception {
namespace ros_layer {

/// Everything the perception nodelet reads from the parameter server.
struct PerceptionParams {
  ElevationMapperConfig mapper;            ///< validated by ElevationMapperConfig::validate()
  std::string map_frame = "odom";          ///< fixed frame of the map and the grid
  std::string robot_frame = "base_link";   ///< the window follows this frame
  std::string cloud_topic = "/camera/depth/points";
  int cloud_queue_size = 10;               ///< tf2 MessageFilter queue [clouds] (10 = 0.33 s at 30 Hz)
  double tf_wait_warn = 0.2;               ///< warn when a cloud waited this long for its TF [s]
  double idle_publish_rate = 2.0;          ///< re-publish rate when no cloud arrives [Hz]
  double stale_timeout = 0.5;              ///< no cloud for this long = camera stale [s]
  double points_rate = 5.0;                ///< /elevation_map/points and /edges rate limit [Hz]
  double markers_rate = 1.0;               ///< /octomap/occupied rate limit [Hz]
  double diagnostics_rate = 1.0;           ///< /diagnostics rate [Hz]
  /// Self-filter: for each leg of the robot description, capsules of radius self_filter_radius along
  /// its thigh -> shank -> foot link origins (TF); points inside are removed.
  bool self_filter = true;
  double self_filter_radius = 0.04;        ///< [m] (shank 0.015, thigh 0.025, foot 0.02 + margin)
  double self_filter_wait = 2.0;           ///< [s] hold clouds this long after the first one for the legs' TF
};

/// Reads each `prefix + name` into its field, keeping the field's value when the parameter is unset.
template <typename T>
void readAll(const ros::NodeHandle& nh, const std::string& prefix, std::initializer_list<std::pair<const char*, T*>> fields) {
  for (const auto& f : fields) *f.second = hexapod_description::ros_params::read(nh, prefix + f.first, *f.second);
}

/// Reads all parameters below `nh` (private handle) over the defaults and validates them.
inline PerceptionParams loadParams(const ros::NodeHandle& nh) {
  using hexapod_description::ros_params::read;
  using hexapod_description::ros_params::readInRange;
  using hexapod_description::validation::requireNonEmpty;
  PerceptionParams p;
  p.map_frame = read(nh, "map_frame", p.map_frame);
  requireNonEmpty(hexapod_description::ros_params::fullName(nh, "map_frame"), p.map_frame);
  p.robot_frame = read(nh, "robot_frame", p.robot_frame);
  requireNonEmpty(hexapod_description::ros_params::fullName(nh, "robot_frame"), p.robot_frame);
  p.cloud_topic = read(nh, "cloud_topic", p.cloud_topic);
  p.cloud_queue_size = readInRange(nh, "cloud_queue_size", p.cloud_queue_size, 1, 1000, "clouds");
  p.tf_wait_warn = readInRange(nh, "tf_wait_warn", p.tf_wait_warn, 0.0, 10.0, "s");
  p.idle_publish_rate = readInRange(nh, "idle_publish_rate", p.idle_publish_rate, 0.1, 100.0, "Hz");
  p.stale_timeout = readInRange(nh, "stale_timeout", p.stale_timeout, 0.05, 60.0, "s");
  p.points_rate = readInRange(nh, "points_rate", p.points_rate, 0.0, 100.0, "Hz");
  p.markers_rate = readInRange(nh, "markers_rate", p.markers_rate, 0.0, 100.0, "Hz");
  p.diagnostics_rate = readInRange(nh, "diagnostics_rate", p.diagnostics_rate, 0.1, 100.0, "Hz");
  p.self_filter = read(nh, "self_filter/enabled", p.self_filter);
  p.self_filter_radius = readInRange(nh, "self_filter/radius", p.self_filter_radius, 0.0, 0.3, "m");
  p.self_filter_wait = readInRange(nh, "self_filter/wait", p.self_filter_wait, 0.0, 60.0, "s");

  // The core's ranges live in ElevationMapperConfig::validate(); here the values are only read.
  CloudFilterConfig& f = p.mapper.filter;
  readAll<double>(nh, "cloud_filter/", {{"min_depth", &f.min_depth}, {"max_depth", &f.max_depth},
                                        {"voxel_size", &f.voxel_size}});
  TerrainMapConfig& m = p.mapper.map;
  readAll<double>(nh, "terrain_map/",
                  {{"resolution", &m.resolution}, {"prob_hit", &m.prob_hit}, {"prob_miss", &m.prob_miss},
                   {"clamp_min", &m.clamp_min}, {"clamp_max", &m.clamp_max},
                   {"occupancy_threshold", &m.occupancy_threshold}, {"max_range", &m.max_range},
                   {"keep_half_size", &m.keep_half_size}, {"band_min", &m.band_min}, {"band_max", &m.band_max},
                   {"crop_distance", &m.crop_distance}, {"height_gain", &m.height_gain}});
  readAll<int>(nh, "terrain_map/", {{"merge_stop_voxels", &m.merge_stop_voxels},
                                    {"carve_interleave", &m.carve_interleave}, {"crop_every", &m.crop_every}});
  readAll<bool>(nh, "terrain_map/", {{"carve_free_space", &m.carve_free_space}, {"free_cache", &m.free_cache},
                                     {"deferred_crop", &m.deferred_crop}, {"prune_on_crop", &m.prune_on_crop}});
  ElevationGridConfig& g = p.mapper.grid;
  readAll<int>(nh, "elevation_grid/", {{"rows", &g.rows}, {"cols", &g.cols}});
  readAll<double>(nh, "elevation_grid/", {{"resolution", &g.resolution}, {"offset_ahead", &g.offset_ahead},
                                          {"band_min", &g.band_min}, {"band_max", &g.band_max}});
  readAll<int>(nh, "edge_detector/", {{"radius", &p.mapper.edge.radius}});
  p.mapper.validate();
  return p;
}

}  // namespace ros_layer
}  // namespace hexapod_perception
