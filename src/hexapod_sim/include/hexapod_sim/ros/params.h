// The one place where bullet_sim reads its ROS parameters (config/sim.yaml): every value is validated
// at start-up and a bad one stops the node with its name, value and allowed range.
#pragma once

#include <hexapod_sim/depth_camera.h>
#include <hexapod_sim/simulator.h>

#include <ros/node_handle.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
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
  double imu_gyro_noise = 0.0;     ///< [rad/s] standard deviation
  double imu_accel_noise = 0.0;    ///< [m/s^2]
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
};

class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
template <typename T>
std::string str(const T& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
inline void range(const std::string& name, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi))
    throw ParamError("parameter ~" + name + " = " + str(v) + " is outside [" + str(lo) + ", " + str(hi) + "]");
}
template <typename T>
T get(const ros::NodeHandle& nh, const std::string& name, const T& def) {
  T v = def;
  nh.param(name, v, def);
  return v;
}
inline double num(const ros::NodeHandle& nh, const std::string& name, double def, double lo, double hi) {
  const double v = get(nh, name, def);
  range(name, v, lo, hi);
  return v;
}
}  // namespace detail

/// Reads and validates every parameter from the private node handle; throws ParamError.
inline NodeParams load(const ros::NodeHandle& pnh) {
  using detail::get;
  using detail::num;
  NodeParams p;
  p.urdf_path = get<std::string>(pnh, "urdf_path", "");
  p.robot_yaml = get<std::string>(pnh, "robot_yaml", "");
  if (p.robot_yaml.empty()) throw ParamError("parameter ~robot_yaml is empty (path of hexapod_description/config/robot.yaml)");
  p.terrain_path = get<std::string>(pnh, "terrain", "");
  if (p.terrain_path.empty()) throw ParamError("parameter ~terrain is empty (path of a terrain YAML file)");

  SimConfig& s = p.sim;
  s.dt = num(pnh, "physics/dt", s.dt, 1e-4, 1e-2);
  s.substeps = static_cast<int>(num(pnh, "physics/substeps", s.substeps, 1, 20));
  std::vector<double> g = get(pnh, "physics/gravity", std::vector<double>{0, 0, -9.81});
  if (g.size() != 3) throw ParamError("parameter ~physics/gravity must have 3 values, has " + detail::str(g.size()));
  for (double x : g) detail::range("physics/gravity", x, -100, 100);
  s.gravity = Eigen::Vector3d(g[0], g[1], g[2]);
  s.foot_friction = num(pnh, "physics/foot_friction", s.foot_friction, 0.0, 10.0);
  s.link_friction = num(pnh, "physics/link_friction", s.link_friction, 0.0, 10.0);
  s.ground_friction = num(pnh, "physics/ground_friction", s.ground_friction, 0.0, 10.0);
  s.solver_iterations = static_cast<int>(num(pnh, "physics/solver_iterations", s.solver_iterations, 1, 1000));
  s.linear_damping = num(pnh, "physics/linear_damping", s.linear_damping, 0.0, 10.0);
  s.angular_damping = num(pnh, "physics/angular_damping", s.angular_damping, 0.0, 10.0);
  s.use_urdf_joint_damping = get(pnh, "physics/use_urdf_joint_damping", s.use_urdf_joint_damping);

  std::vector<double> pos = get(pnh, "spawn/position", std::vector<double>{0, 0, 0.30});
  if (pos.size() != 3) throw ParamError("parameter ~spawn/position must have 3 values, has " + detail::str(pos.size()));
  for (double x : pos) detail::range("spawn/position", x, -1e4, 1e4);
  s.spawn_position = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  s.spawn_yaw = num(pnh, "spawn/yaw", 0.0, -M_PI, M_PI);
  s.spawn_above_terrain = get(pnh, "spawn/above_terrain", true);
  p.spawn_joint_positions = get(pnh, "spawn/joint_positions", std::vector<double>{});
  for (double x : p.spawn_joint_positions) detail::range("spawn/joint_positions", x, -10, 10);
  p.stance_reach = num(pnh, "spawn/stance_reach", p.stance_reach, 0.0, 2.0);
  p.stance_depth = num(pnh, "spawn/stance_depth", p.stance_depth, 0.0, 2.0);
  s.default_kp = num(pnh, "spawn/kp", 150.0, 0.0, 2000.0);
  s.default_kd = num(pnh, "spawn/kd", 3.0, 0.0, 50.0);

  s.max_kp = num(pnh, "command/max_kp", s.max_kp, 0.0, 1e6);
  s.max_kd = num(pnh, "command/max_kd", s.max_kd, 0.0, 1e4);
  s.max_effort_factor = num(pnh, "command/max_effort_factor", s.max_effort_factor, 1.0, 100.0);

  p.lockstep = get(pnh, "mode/lockstep", false);
  p.lockstep_timeout = num(pnh, "mode/lockstep_timeout", p.lockstep_timeout, 1e-3, 60.0);
  p.real_time = get(pnh, "mode/real_time", true);
  p.real_time_factor = num(pnh, "mode/real_time_factor", 1.0, 0.01, 100.0);

  p.clock_rate = num(pnh, "rates/clock", p.clock_rate, 1.0, 1.0 / s.dt);
  p.joint_states_rate = num(pnh, "rates/joint_states", p.joint_states_rate, 1.0, 1.0 / s.dt);
  p.odom_rate = num(pnh, "rates/odom", p.odom_rate, 1.0, 1.0 / s.dt);
  p.imu_rate = num(pnh, "rates/imu", p.imu_rate, 1.0, 1.0 / s.dt);
  p.camera_rate = num(pnh, "rates/camera", p.camera_rate, 0.1, 200.0);
  p.imu_gyro_noise = num(pnh, "imu/gyro_noise", 0.0, 0.0, 10.0);
  p.imu_accel_noise = num(pnh, "imu/accel_noise", 0.0, 0.0, 100.0);
  p.odom_frame = get<std::string>(pnh, "frames/odom", "odom");
  p.base_frame = get<std::string>(pnh, "frames/base", "base_link");

  CameraConfig& c = p.camera;
  p.camera_enabled = get(pnh, "camera/enabled", true);
  c.optical_frame = get<std::string>(pnh, "camera/optical_frame", c.optical_frame);
  c.width = static_cast<int>(num(pnh, "camera/width", c.width, 1, 4096));
  c.height = static_cast<int>(num(pnh, "camera/height", c.height, 1, 4096));
  c.hfov = num(pnh, "camera/hfov_deg", 87.0, 1.0, 179.0) * M_PI / 180.0;
  c.min_range = num(pnh, "camera/min_range", c.min_range, 0.0, 100.0);
  c.max_range = num(pnh, "camera/max_range", c.max_range, c.min_range + 1e-3, 1000.0);
  c.noise_sigma0 = num(pnh, "camera/noise_sigma0", 0.0, 0.0, 1.0);
  c.noise_sigma_quadratic = num(pnh, "camera/noise_sigma_quadratic", 0.0, 0.0, 1.0);
  c.dropout_probability = num(pnh, "camera/dropout_probability", 0.0, 0.0, 1.0);
  c.see_robot = get(pnh, "camera/see_robot", true);
  c.seed = static_cast<uint64_t>(num(pnh, "camera/seed", 1, 0, 1e9));
  const std::string backend = get<std::string>(pnh, "camera/backend", "embree");
  if (backend == "embree") c.backend = CameraConfig::kEmbree;
  else if (backend == "bullet") c.backend = CameraConfig::kBullet;
  else throw ParamError("parameter ~camera/backend = '" + backend + "' is not one of {embree, bullet}");
  return p;
}

}  // namespace ros_params
}  // namespace hexapod_sim
