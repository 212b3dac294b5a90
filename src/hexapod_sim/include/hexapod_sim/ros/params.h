// The one place where bullet_sim reads its ROS parameters (config/sim.yaml), with
// hexapod_description::ros_params: every value is validated at start-up and a bad one stops the node with
// a hexapod_description::ParameterError giving its name, value and allowed range.
#pragma once

#include <hexapod_description/ros/param_reader.h>
#include <hexapod_description/validation.h>
#include <hexapod_sim/depth_camera.h>
#include <hexapod_sim/sensor_model.h>
#include <hexapod_sim/simulator.h>

#include <ros/node_handle.h>

#include <cmath>
#include <string>
#include <vector>

namespace hexapod_sim {
namespace ros_params {

struct NodeParams {
  SimConfig sim;
  CameraConfig camera;
  bool camera_enabled = true;
  std::string urdf_path;        ///< "" -> the /robot_description parameter
  std::string robot_yaml;
  std::string terrain_path;
  std::vector<double> spawn_joint_positions;  ///< empty -> nominal stance
  double stance_reach = 0.24;   ///< [m] nominal stance (docs/launch convention)
  double stance_depth = 0.23;   ///< [m]
  bool lockstep = false;
  double lockstep_timeout = 1.0;   ///< [s] wall time before a tick goes ahead holding the last command
  bool real_time = true;           ///< pace at (free-running) / cap at (lockstep) real_time_factor x wall time
  double real_time_factor = 1.0;
  double clock_rate = 1000.0;      ///< [Hz] sim time, /clock (every tick at most)
  double joint_states_rate = 1000.0;  ///< [Hz] sim time, /joint_states (/low_state carries every tick)
  double odom_rate = 200.0;        ///< [Hz] sim time, /ground_truth/odom and TF
  double imu_rate = 1000.0;        ///< [Hz]
  double camera_rate = 30.0;       ///< [Hz]
  SensorProfile sensors = SensorProfile::realistic();  ///< sensors/profile + sensors/<profile>/... (sim.actuators = its actuators)
  uint64_t sensor_seed = 1;        ///< sensors/seed: draws the IMU biases and every noise sample
  bool publish_ground_truth_tf = false;  ///< TF odom -> base_link from the true pose (tests without an estimator)
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
};

namespace detail {
namespace rp = hexapod_description::ros_params;
namespace v = hexapod_description::validation;

/// A list of exactly 3 numbers, each in [lo, hi]; `fallback` when unset.
inline Eigen::Vector3d vector3InRange(const ros::NodeHandle& nh, const std::string& name, const Eigen::Vector3d& fallback,
                                      double lo, double hi, const std::string& unit) {
  const Eigen::Vector3d x = rp::readVector3(nh, name, fallback);
  for (int k = 0; k < 3; ++k) v::requireRange(rp::fullName(nh, name) + "[" + std::to_string(k) + "]", x[k], lo, hi, unit);
  return x;
}
}  // namespace detail

/// Reads and validates every parameter from the private node handle; throws
/// hexapod_description::ParameterError naming the resolved parameter. The core configs' validate() runs
/// again in the Simulator and DepthCamera constructors.
inline NodeParams load(const ros::NodeHandle& pnh) {
  namespace rp = hexapod_description::ros_params;
  namespace v = hexapod_description::validation;
  NodeParams p;
  p.urdf_path = rp::read<std::string>(pnh, "urdf_path", "");
  p.robot_yaml = rp::read<std::string>(pnh, "robot_yaml", "");
  v::requireNonEmpty(rp::fullName(pnh, "robot_yaml"), p.robot_yaml);  // hexapod_description/config/robot.yaml
  p.terrain_path = rp::read<std::string>(pnh, "terrain", "");
  v::requireNonEmpty(rp::fullName(pnh, "terrain"), p.terrain_path);  // a terrain YAML file

  SimConfig& s = p.sim;
  s.dt = rp::readInRange(pnh, "physics/dt", s.dt, 1e-4, 1e-2, "s");
  s.substeps = rp::readInRange(pnh, "physics/substeps", s.substeps, 1, 20);
  s.gravity = detail::vector3InRange(pnh, "physics/gravity", s.gravity, -100.0, 100.0, "m/s^2");
  s.foot_friction = rp::readInRange(pnh, "physics/foot_friction", s.foot_friction, 0.0, 10.0);
  s.link_friction = rp::readInRange(pnh, "physics/link_friction", s.link_friction, 0.0, 10.0);
  s.ground_friction = rp::readInRange(pnh, "physics/ground_friction", s.ground_friction, 0.0, 10.0);
  s.solver_iterations = rp::readInRange(pnh, "physics/solver_iterations", s.solver_iterations, 1, 1000);
  s.linear_damping = rp::readInRange(pnh, "physics/linear_damping", s.linear_damping, 0.0, 10.0);
  s.angular_damping = rp::readInRange(pnh, "physics/angular_damping", s.angular_damping, 0.0, 10.0);
  s.use_urdf_joint_damping = rp::read(pnh, "physics/use_urdf_joint_damping", s.use_urdf_joint_damping);

  s.spawn_position = detail::vector3InRange(pnh, "spawn/position", s.spawn_position, -1e4, 1e4, "m");
  s.spawn_yaw = rp::readInRange(pnh, "spawn/yaw", 0.0, -M_PI, M_PI, "rad");
  s.spawn_above_terrain = rp::read(pnh, "spawn/above_terrain", true);
  p.spawn_joint_positions = rp::read(pnh, "spawn/joint_positions", std::vector<double>{});
  for (size_t k = 0; k < p.spawn_joint_positions.size(); ++k)
    v::requireRange(rp::fullName(pnh, "spawn/joint_positions") + "[" + std::to_string(k) + "]", p.spawn_joint_positions[k],
                    -10.0, 10.0, "rad");
  p.stance_reach = rp::readInRange(pnh, "spawn/stance_reach", p.stance_reach, 0.0, 2.0, "m");
  p.stance_depth = rp::readInRange(pnh, "spawn/stance_depth", p.stance_depth, 0.0, 2.0, "m");
  s.default_kp = rp::readInRange(pnh, "spawn/kp", 150.0, 0.0, 2000.0, "N m/rad");
  s.default_kd = rp::readInRange(pnh, "spawn/kd", 3.0, 0.0, 50.0, "N m s/rad");

  s.max_kp = rp::readInRange(pnh, "command/max_kp", s.max_kp, 0.0, 1e6, "N m/rad");
  s.max_kd = rp::readInRange(pnh, "command/max_kd", s.max_kd, 0.0, 1e4, "N m s/rad");
  s.max_effort_factor = rp::readInRange(pnh, "command/max_effort_factor", s.max_effort_factor, 1.0, 100.0);

  p.lockstep = rp::read(pnh, "mode/lockstep", false);
  p.lockstep_timeout = rp::readInRange(pnh, "mode/lockstep_timeout", p.lockstep_timeout, 1e-3, 60.0, "s");
  p.real_time = rp::read(pnh, "mode/real_time", true);
  p.real_time_factor = rp::readInRange(pnh, "mode/real_time_factor", 1.0, 0.01, 100.0);

  p.clock_rate = rp::readInRange(pnh, "rates/clock", p.clock_rate, 1.0, 1.0 / s.dt, "Hz");
  p.joint_states_rate = rp::readInRange(pnh, "rates/joint_states", p.joint_states_rate, 1.0, 1.0 / s.dt, "Hz");
  p.odom_rate = rp::readInRange(pnh, "rates/odom", p.odom_rate, 1.0, 1.0 / s.dt, "Hz");
  p.imu_rate = rp::readInRange(pnh, "rates/imu", p.imu_rate, 1.0, 1.0 / s.dt, "Hz");
  p.camera_rate = rp::readInRange(pnh, "rates/camera", p.camera_rate, 0.1, 200.0, "Hz");
  p.publish_ground_truth_tf = rp::read(pnh, "publish_ground_truth_tf", false);

  // sensor profile: the named defaults (sensor_model.cpp), each value overridable in sensors/<profile>/
  const std::string profile = rp::readChoice(pnh, "sensors/profile", "realistic", {"ideal", "realistic"});
  p.sensors = SensorProfile::byName(profile, rp::fullName(pnh, "sensors/profile"));
  p.sensor_seed = static_cast<uint64_t>(rp::readInRange(pnh, "sensors/seed", 1, 0, 2000000000));
  {
    const std::string b = "sensors/" + profile + "/";
    SensorProfile& sp = p.sensors;
    ImuModel& imu = sp.imu;
    imu.gyro_noise_density = rp::readInRange(pnh, b + "imu/gyro_noise_density", imu.gyro_noise_density, 0.0, 0.1, "rad/s/sqrt(Hz)");
    imu.accel_noise_density = rp::readInRange(pnh, b + "imu/accel_noise_density", imu.accel_noise_density, 0.0, 1.0, "m/s^2/sqrt(Hz)");
    imu.gyro_bias_max = rp::readInRange(pnh, b + "imu/gyro_bias_max", imu.gyro_bias_max, 0.0, 0.5, "rad/s");
    imu.gyro_bias_walk = rp::readInRange(pnh, b + "imu/gyro_bias_walk", imu.gyro_bias_walk, 0.0, 0.1, "rad/s/sqrt(s)");
    imu.accel_bias_max = rp::readInRange(pnh, b + "imu/accel_bias_max", imu.accel_bias_max, 0.0, 2.0, "m/s^2");
    imu.accel_bias_walk = rp::readInRange(pnh, b + "imu/accel_bias_walk", imu.accel_bias_walk, 0.0, 1.0, "m/s^2/sqrt(s)");
    imu.provides_orientation = rp::read(pnh, b + "imu/provides_orientation", imu.provides_orientation);
    EncoderModel& enc = sp.encoders;
    enc.bits_per_turn = rp::readInRange(pnh, b + "encoders/bits_per_turn", enc.bits_per_turn, 0, 32);
    enc.finite_difference_velocity = rp::read(pnh, b + "encoders/finite_difference_velocity", enc.finite_difference_velocity);
    enc.velocity_window_ticks = rp::readInRange(pnh, b + "encoders/velocity_window_ticks", enc.velocity_window_ticks, 1, 100, "ticks");
    sp.effort_noise = rp::readInRange(pnh, b + "effort_noise", sp.effort_noise, 0.0, 0.5, "fraction of the effort limit");
    FootSwitchModel& fs = sp.foot_switches;
    fs.enabled = rp::read(pnh, b + "foot_switches/enabled", fs.enabled);
    fs.threshold = rp::readInRange(pnh, b + "foot_switches/threshold", fs.threshold, 0.0, 1000.0, "N");
    fs.noise = rp::readInRange(pnh, b + "foot_switches/noise", fs.noise, 0.0, 100.0, "N");
    fs.latency_ticks = rp::readInRange(pnh, b + "foot_switches/latency_ticks", fs.latency_ticks, 0, 100, "ticks");
    ActuatorConfig& act = sp.actuators;
    act.time_constant = rp::readInRange(pnh, b + "actuators/time_constant", act.time_constant, 0.0, 0.1, "s");
    act.delay_ticks = rp::readInRange(pnh, b + "actuators/delay_ticks", act.delay_ticks, 0, 100, "ticks");
    act.coulomb_friction = rp::readInRange(pnh, b + "actuators/coulomb_friction", act.coulomb_friction, 0.0, 20.0, "N m");
    act.viscous_friction = rp::readInRange(pnh, b + "actuators/viscous_friction", act.viscous_friction, 0.0, 20.0, "N m s/rad");
    sp.validate();
    s.actuators = act;
  }
  p.odom_frame = rp::read<std::string>(pnh, "frames/odom", "odom");
  p.base_frame = rp::read<std::string>(pnh, "frames/base", "base_link");

  CameraConfig& c = p.camera;
  p.camera_enabled = rp::read(pnh, "camera/enabled", true);
  c.optical_frame = rp::read<std::string>(pnh, "camera/optical_frame", c.optical_frame);
  c.width = rp::readInRange(pnh, "camera/width", c.width, 1, 4096, "px");
  c.height = rp::readInRange(pnh, "camera/height", c.height, 1, 4096, "px");
  c.hfov = rp::readInRange(pnh, "camera/hfov_deg", 87.0, 1.0, 179.0, "deg") * M_PI / 180.0;
  c.min_range = rp::readInRange(pnh, "camera/min_range", c.min_range, 0.0, 100.0, "m");
  c.max_range = rp::readInRange(pnh, "camera/max_range", c.max_range, c.min_range + 1e-3, 1000.0, "m");
  c.noise_sigma0 = rp::readInRange(pnh, "camera/noise_sigma0", 0.0, 0.0, 1.0, "m");
  c.noise_sigma_quadratic = rp::readInRange(pnh, "camera/noise_sigma_quadratic", 0.0, 0.0, 1.0, "1/m");
  c.dropout_probability = rp::readInRange(pnh, "camera/dropout_probability", 0.0, 0.0, 1.0);
  c.see_robot = rp::read(pnh, "camera/see_robot", true);
  c.seed = static_cast<uint64_t>(rp::readInRange(pnh, "camera/seed", 1, 0, 1000000000));
  return p;
}

}  // namespace ros_params
}  // namespace hexapod_sim
