/**
 * @file walk_params.h
 * @brief The experimenter's parameters (private namespace), read and validated once for both recorders:
 *        walk_experiment (clock:=wall) and deterministic_walk (clock:=sim). Throws ParameterError naming the
 *        parameter, its value and the allowed range.
 */
#pragma once

#include <hexapod_description/ros/param_reader.h>
#include <launch_configs/walk_run.h>

#include <ros/node_handle.h>

#include <string>

namespace launch_configs {
namespace ros_layer {

inline WalkRunConfig loadWalkRunConfig(const ros::NodeHandle& pnh) {
  using hexapod_description::ros_params::read;
  using hexapod_description::ros_params::readInRange;
  WalkRunConfig c;
  c.speed = readInRange(pnh, "speed", c.speed, -0.5, 0.5, "m/s");
  c.lateral_speed = readInRange(pnh, "lateral_speed", c.lateral_speed, -0.5, 0.5, "m/s");
  c.yaw_rate = readInRange(pnh, "yaw_rate", c.yaw_rate, -1.5, 1.5, "rad/s");
  c.distance = readInRange(pnh, "distance", c.distance, 0.0, 100.0, "m");
  c.walk_duration = readInRange(pnh, "walk_duration", c.walk_duration, 0.0, 1000.0, "s");  // > 0: instead of distance
  c.timeout = readInRange(pnh, "timeout", c.timeout, 1.0, 3600.0, "s");
  c.stand_time = readInRange(pnh, "stand_time", c.stand_time, 0.0, 60.0, "s");
  c.stop_time = readInRange(pnh, "stop_time", c.stop_time, 0.0, 60.0, "s");
  c.map_every = readInRange(pnh, "map_every", c.map_every, 1, 1000, "maps");  // compare every n-th elevation map
  c.map_options.footprint_half_x = readInRange(pnh, "map_footprint_half_x", 0.5, 0.05, 2.0, "m");
  c.map_options.footprint_half_y = readInRange(pnh, "map_footprint_half_y", 0.4, 0.05, 2.0, "m");
  c.map_options.edge_tolerance = readInRange(pnh, "map_edge_tolerance", 0.01, 0.001, 0.2, "m");
  c.map_options.edge_threshold = readInRange(pnh, "map_edge_threshold", 0.06, 0.005, 1.0, "m");
  c.label = read<std::string>(pnh, "label", "");
  return c;
}

}  // namespace ros_layer
}  // namespace launch_configs
