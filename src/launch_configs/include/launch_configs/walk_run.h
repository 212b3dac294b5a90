/**
 * @file walk_run.h
 * @brief One run of the walking experiment in the deterministic lockstep mode (ROS-free): the
 *        experimenter of walk_experiment (stand, walk a distance, stop) on the simulated timeline of the
 *        in-process closed loop (hexapod_integration::run with its PerceptionTimeline), recording the same
 *        metrics every tick. The run's end and every sample are decided in sim time, so the same terrain,
 *        seed and settings give the same report bit for bit (apart from the keys under "wall").
 */
#pragma once

#include <hexapod_integration/closed_loop_harness.h>
#include <launch_configs/run_report.h>

#include <string>

namespace launch_configs {

struct WalkRunConfig {
  double speed = 0.15;          ///< [m/s] forward command while walking
  double lateral_speed = 0.0;   ///< [m/s]
  double yaw_rate = 0.0;        ///< [rad/s]
  double distance = 2.0;        ///< [m] planar distance to walk
  double walk_duration = 0.0;   ///< [s] > 0: walk this long instead of a distance
  double timeout = 90.0;        ///< [s] sim time allowed for standing up and for the walk, each
  double stand_time = 2.0;      ///< [s] from the start until the walk command, once the controller stands
  double stop_time = 1.0;       ///< [s] zero command after the walk before the run ends
  int map_every = 5;            ///< compare every n-th map with the true terrain
  MapErrorOptions map_options;
  int estimate_every = 5;       ///< pair the estimate with the truth every n ticks (the /odometry rate, 200 Hz)
  std::string label, terrain_path, sensor_profile = "unknown";
  /// Throws hexapod_description::ParameterError naming the field.
  void validate() const;
};

/// Runs `scenario` (its terrain, sensors, controller and, unless blind, its timeline) with the experimenter
/// of `config` as the driver. Fills RunReport (result: completed | fell | timeout | ... ) plus, under
/// extra: "clock": "sim", the timeline's latencies and counters, and "wall" (wall times, real-time factor).
RunReport runWalk(const hexapod_description::RobotDescription& robot, hexapod_integration::Scenario scenario,
                  const WalkRunConfig& config);

}  // namespace launch_configs
