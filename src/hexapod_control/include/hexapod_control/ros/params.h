/**
 * @file params.h
 * @brief The one place where TripodControllerNodelet reads its ROS parameters (private namespace, defaults in
 *        config/control.yaml) and validates them. Errors name the parameter, its value and the allowed range.
 */
#pragma once

#include "hexapod_control/controller.h"

#include <ros/node_handle.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexapod_control {
namespace ros_layer {

struct NodeParams {
  std::string urdf_path, robot_yaml;
  Controller::Config controller;
  double stale_timeout = 0.1;
  double low_state_timeout = 0.5;
  /// "low_state": one hexapod_msgs/LowState per tick; "sensor_topics": /joint_states + /imu/data +
  /// /foot_contacts of one stamp (a driver that publishes the standard topics at the control rate).
  std::string input = "low_state";
  int odom_period_ticks = 5;
  double sync_wait = 0.02;
  double plan_deadline = 0.15;
  double max_adjustment = 0.0;
  bool use_elevation_map = true;
  double elevation_map_timeout = 1.0;
  double gait_state_rate = 100.0;
  double marker_rate = 10.0;
};

namespace detail {
inline void fail(const std::string& name, const std::string& value, const std::string& why) {
  throw std::invalid_argument("hexapod_control: parameter " + name + " = " + value + ": " + why);
}
template <typename T>
T read(const ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  T v = fallback;
  nh.param<T>(name, v, fallback);
  return v;
}
inline double num(const ros::NodeHandle& nh, const std::string& name, double fallback, double lo, double hi) {
  const double v = read(nh, name, fallback);
  if (!(v >= lo && v <= hi)) {
    std::ostringstream s;
    s << "outside the allowed range [" << lo << ", " << hi << "]";
    fail(name, std::to_string(v), s.str());
  }
  return v;
}
inline Eigen::Vector3d vec3(const ros::NodeHandle& nh, const std::string& name, const Eigen::Vector3d& fallback) {
  std::vector<double> v;
  if (!nh.getParam(name, v)) return fallback;
  if (v.size() != 3) fail(name, "[" + std::to_string(v.size()) + " values]", "needs exactly 3 values");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}
}  // namespace detail

/// Reads and validates every parameter. Throws std::invalid_argument naming the parameter.
inline NodeParams loadNodeParams(const ros::NodeHandle& pnh, int num_legs) {
  using detail::num;
  using detail::read;
  using detail::vec3;
  NodeParams p;
  p.urdf_path = read<std::string>(pnh, "urdf_path", "");
  p.robot_yaml = read<std::string>(pnh, "robot_yaml", "");
  Controller::Config& c = p.controller;
  c.gait.swing_duration = num(pnh, "gait/swing_duration", c.gait.swing_duration, 0.05, 5.0);
  c.gait.stance_duration = num(pnh, "gait/stance_duration", c.gait.stance_duration, 0.0, 10.0);
  std::vector<double> table;
  if (pnh.getParam("gait/lift_off_phase", table)) {
    if (static_cast<int>(table.size()) != num_legs)
      detail::fail("gait/lift_off_phase", "[" + std::to_string(table.size()) + " values]",
                   "needs one value per leg (" + std::to_string(num_legs) + ")");
    c.gait.lift_off_phase = table;
  } else if (static_cast<int>(c.gait.lift_off_phase.size()) != num_legs) {
    detail::fail("gait/lift_off_phase", "(default)", "the default tripod table has 6 entries; set one per leg");
  }
  c.gait.wait_for_touchdown = read(pnh, "gait/wait_for_touchdown", c.gait.wait_for_touchdown);
  c.gait.max_touchdown_wait = num(pnh, "gait/max_touchdown_wait", c.gait.max_touchdown_wait, 0.0, 2.0);
  c.swing.step_height = num(pnh, "swing/step_height", c.swing.step_height, 0.0, 0.4);
  c.swing.search_speed = num(pnh, "swing/search_speed", c.swing.search_speed, 0.0, 5.0);
  c.swing.max_search_depth = num(pnh, "swing/max_search_depth", c.swing.max_search_depth, 0.0, 1.0);
  c.impedance.kp = vec3(pnh, "swing/impedance_kp", c.impedance.kp);
  c.impedance.kd = vec3(pnh, "swing/impedance_kd", c.impedance.kd);
  c.cbc.kp_pos = vec3(pnh, "cbc/kp_pos", c.cbc.kp_pos);
  c.cbc.kd_pos = vec3(pnh, "cbc/kd_pos", c.cbc.kd_pos);
  c.cbc.kp_att = vec3(pnh, "cbc/kp_att", c.cbc.kp_att);
  c.cbc.kd_att = vec3(pnh, "cbc/kd_att", c.cbc.kd_att);
  std::vector<double> w;
  if (pnh.getParam("cbc/weights", w)) {
    if (w.size() != 6) detail::fail("cbc/weights", "[" + std::to_string(w.size()) + " values]", "needs 6 values");
    for (int k = 0; k < 6; ++k) c.cbc.weights[k] = w[k];
  }
  c.cbc.delta = num(pnh, "cbc/delta", c.cbc.delta, 1e-9, 10.0);
  c.cbc.mu = num(pnh, "cbc/mu", c.cbc.mu, 0.01, 2.0);
  c.cbc.fz_min = num(pnh, "cbc/fz_min", c.cbc.fz_min, 0.0, 1e4);
  c.cbc.fz_max = num(pnh, "cbc/fz_max", c.cbc.fz_max, 0.0, 1e4);
  c.cbc.solver = read(pnh, "cbc/solver", c.cbc.solver);
  c.body.body_height = num(pnh, "body/body_height", c.body.body_height, 0.05, 0.45);
  c.body.max_accel = num(pnh, "body/max_accel", c.body.max_accel, 1e-3, 20.0);
  c.body.max_yaw_accel = num(pnh, "body/max_yaw_accel", c.body.max_yaw_accel, 1e-3, 50.0);
  c.body.max_lead = num(pnh, "body/max_lead", c.body.max_lead, 1e-3, 1.0);
  c.body.max_yaw_lead = num(pnh, "body/max_yaw_lead", c.body.max_yaw_lead, 1e-3, 1.5);
  c.body.height_time_constant = num(pnh, "body/height_time_constant", c.body.height_time_constant, 0.0, 10.0);
  c.joints.swing_kp = num(pnh, "joints/swing_kp", c.joints.swing_kp, 0.0, 5000.0);
  c.joints.swing_kd = num(pnh, "joints/swing_kd", c.joints.swing_kd, 0.0, 200.0);
  c.joints.stance_kp = num(pnh, "joints/stance_kp", c.joints.stance_kp, 0.0, 5000.0);
  c.joints.stance_kd = num(pnh, "joints/stance_kd", c.joints.stance_kd, 0.0, 200.0);
  c.joints.stand_up_kp = num(pnh, "joints/stand_up_kp", c.joints.stand_up_kp, 0.0, 5000.0);
  c.joints.stand_up_kd = num(pnh, "joints/stand_up_kd", c.joints.stand_up_kd, 0.0, 200.0);
  c.joints.damping_kd = num(pnh, "joints/damping_kd", c.joints.damping_kd, 0.0, 200.0);
  c.joints.torque_limit = num(pnh, "joints/torque_limit", c.joints.torque_limit, 0.1, 1000.0);
  c.nominal_reach = num(pnh, "controller/nominal_reach", c.nominal_reach, 0.05, 1.0);
  c.stand_up_duration = num(pnh, "controller/stand_up_duration", c.stand_up_duration, 0.0, 20.0);
  c.contact_min_normal_z = num(pnh, "controller/contact_min_normal_z", c.contact_min_normal_z, 0.0, 1.0);
  c.contact_min_force = num(pnh, "controller/contact_min_force", c.contact_min_force, 0.0, 1000.0);
  c.contact_debounce = num(pnh, "controller/contact_debounce", c.contact_debounce, 0.0, 1.0);
  c.early_touchdown_phase = num(pnh, "controller/early_touchdown_phase", c.early_touchdown_phase, 0.0, 1.0);
  c.dls_lambda = num(pnh, "controller/dls_lambda", c.dls_lambda, 0.0, 1.0);
  c.max_vx = num(pnh, "controller/max_vx", c.max_vx, 0.0, 2.0);
  c.max_vy = num(pnh, "controller/max_vy", c.max_vy, 0.0, 2.0);
  c.max_yaw_rate = num(pnh, "controller/max_yaw_rate", c.max_yaw_rate, 0.0, 5.0);
  c.stop_delay = num(pnh, "controller/stop_delay", c.stop_delay, 0.0, 5.0);
  c.preplanner.max_step = num(pnh, "controller/max_step", c.preplanner.max_step, 1e-3, 1.0);
  c.fit_stance_plane_tilt = read(pnh, "controller/fit_stance_plane_tilt", c.fit_stance_plane_tilt);
  c.teleport_distance = num(pnh, "controller/teleport_distance", c.teleport_distance, 0.01, 100.0);
  p.stale_timeout = num(pnh, "node/stale_timeout", p.stale_timeout, 1e-3, 10.0);
  p.low_state_timeout = num(pnh, "node/low_state_timeout", p.low_state_timeout, 1e-3, 60.0);
  p.input = read<std::string>(pnh, "node/input", p.input);
  if (p.input != "low_state" && p.input != "sensor_topics")
    detail::fail("node/input", p.input, "must be low_state or sensor_topics");
  p.odom_period_ticks = static_cast<int>(num(pnh, "node/odom_period_ticks", p.odom_period_ticks, 0, 1000));
  p.sync_wait = num(pnh, "node/sync_wait", p.sync_wait, 1e-3, 10.0);
  p.plan_deadline = num(pnh, "node/plan_deadline", p.plan_deadline, 0.0, 10.0);
  p.max_adjustment = num(pnh, "node/max_adjustment", p.max_adjustment, -1.0, 1.0);
  p.use_elevation_map = read(pnh, "node/use_elevation_map", p.use_elevation_map);
  p.elevation_map_timeout = num(pnh, "node/elevation_map_timeout", p.elevation_map_timeout, 1e-3, 3600.0);
  p.gait_state_rate = num(pnh, "node/gait_state_rate", p.gait_state_rate, 0.0, 10000.0);
  p.marker_rate = num(pnh, "node/marker_rate", p.marker_rate, 0.0, 1000.0);
  try {
    c.validate();
    c.gait.validate(num_legs);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("hexapod_control: ") + e.what());
  }
  return p;
}

}  // namespace ros_layer
}  // namespace hexapod_control
