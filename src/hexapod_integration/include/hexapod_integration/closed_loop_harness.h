// ROS-free closed loop: hexapod_sim::Simulator (Bullet) + hexapod_control::Controller in one process,
// lockstep at the simulator's tick. Used by test/closed_loop_test.cpp, the hexapod_closed_loop tool and
// bench/closed_loop_bench.cpp. It lives here, not in hexapod_control, because the controller does not
// depend on the simulator.
#pragma once

#include <hexapod_control/controller.h>
#include <hexapod_integration/perception_timeline.h>

#include <hexapod_description/robot_description.h>
#include <hexapod_sim/sensor_model.h>
#include <hexapod_sim/simulator.h>
#include <hexapod_sim/walk_metrics.h>

#include <functional>
#include <optional>
#include <string>

namespace hexapod_integration {

using hexapod_control::Controller;
using hexapod_control::VelocityCommand;

struct Scenario {
  std::string terrain_file;          ///< hexapod_sim terrain YAML; empty = flat
  int seed = -1;                     ///< >= 0: replaces the generator seeds in the terrain file
  double settle_time = 3.0;          ///< stand-up + standing before the command starts [s]
  double duration = 10.0;            ///< command time [s]
  double tail_time = 1.0;            ///< zero command after it [s]
  VelocityCommand command;           ///< constant command during `duration`
  double stop_at_x = 1e9;            ///< end the command early once the body passes this x [m]
  bool blind = true;                 ///< no height function (the planner is off)
  bool use_true_heights = false;     ///< give Eq. 3 the true terrain heights (a perfect elevation map)
  std::string sensor_profile = "realistic";  ///< hexapod_sim sensor and actuator profile: realistic | ideal
  std::string actuator_profile;      ///< the actuators of this profile instead (ablations); empty: sensor_profile's
  /// Replaces the actuator model altogether when set (tuning and ablations: --set act_*=...).
  std::optional<hexapod_sim::ActuatorConfig> actuators;
  uint64_t sensor_seed = 1;          ///< noise and bias draws of the sensor model
  bool foot_switches = true;         ///< false: the robot has none (contact from the joint torques)
  Controller::Config controller;
  /// The simulator's configuration (physics, actuators, spawn) instead of the defaults; its actuators are
  /// used as they are (actuator_profile / actuators then do not apply). An empty spawn_q is the nominal stance.
  std::optional<hexapod_sim::SimConfig> sim;
  /// The whole sensor profile instead of SensorProfile::byName(sensor_profile) (foot_switches still applies).
  std::optional<hexapod_sim::SensorProfile> sensors;
  /// Perception and planning on the simulated timeline (the deterministic lockstep mode): camera -> map ->
  /// plans with sim-time latencies. Set: the walk is perceptive (blind and use_true_heights are ignored).
  std::optional<TimelineSetup> timeline;
  /// The experimenter: called every tick before the controller's update with the truth; sets the command
  /// and returns false to end the run. Set: `command`, `duration` windows and stop_at_x do not apply (the
  /// run ends when it returns false, on a fall, or after settle_time + duration + tail_time).
  std::function<bool(double t, const hexapod_sim::SimState&, const Controller&, VelocityCommand& cmd)> driver;
};

struct Result {
  bool fell = false;
  std::string error;                 ///< simulator error, if any
  double sim_time = 0.0;             ///< [s]
  double wall_time = 0.0;            ///< [s]
  double rtf = 0.0;                  ///< sim_time / wall_time
  double distance_x = 0.0;           ///< body displacement along x during the command [m]
  double distance = 0.0;             ///< planar displacement during the command [m]
  double mean_speed = 0.0;           ///< along the commanded direction over the steady window [m/s]
  double lateral_speed = 0.0;        ///< perpendicular [m/s]
  double yaw_change = 0.0;           ///< [rad] over the command
  double yaw_change_total = 0.0;     ///< [rad] from the command start to the end of the run (after the
                                     ///< stop ramp: the ramp-up lag and the ramp-down overrun cancel)
  double commanded_yaw = 0.0;        ///< yaw rate x command time [rad]
  double heading_drift = 0.0;        ///< |yaw_change_total - commanded_yaw| [rad]
  double height_err_max = 0.0;       ///< standing window: max |z - z_target| [m]
  double roll_pitch_max = 0.0;       ///< standing window [rad]
  hexapod_sim::WalkMetrics::Totals walk;  ///< during the command (slips, touchdowns, edges, variance)
  int self_collision_samples = 0;    ///< samples (every 10 ticks) with two legs' collision shapes overlapping
  double min_leg_clearance = 1e9;    ///< smallest surface distance between shapes of different legs [m]
  unsigned qp_failures = 0;
  unsigned steps = 0;
  unsigned planned_steps = 0, blind_steps = 0;  ///< swings on a plan's targets / on Eq. 3's
  double final_x = 0.0;
  // The state estimator against ground truth over the command window (from the command start to its end):
  double est_pos_drift = 0.0;        ///< horizontal position error accrued over the walk [m]
  double est_pos_drift_pct = 0.0;    ///< ... per distance walked [%]
  double est_yaw_drift = 0.0;        ///< |yaw error accrued over the walk| [rad]
  double est_rp_rms = 0.0;           ///< RMS of the roll and pitch errors over the walk [rad]
  double est_vel_rms = 0.0;          ///< RMS of the velocity error norm over the walk [m/s]
  double est_z_err = 0.0;            ///< |height error| at the end of the walk [m]
  double tick_us_median = 0.0, tick_us_p99 = 0.0;  ///< controller update() wall time
  TimelineStats timeline;            ///< with Scenario::timeline
};

/// Runs one scenario. `on_tick` (optional) sees every tick.
Result run(const hexapod_description::RobotDescription& robot, const Scenario& s,
           const std::function<void(double t, const hexapod_sim::SimState&, const Controller&)>& on_tick = nullptr);

/// Robot description from the installed hexapod_description share directory.
hexapod_description::RobotDescription loadRobot(const std::string& description_dir);

}  // namespace hexapod_integration
