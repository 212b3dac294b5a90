/**
 * @file params.h
 * @brief The one place where TripodControllerNodelet reads its ROS parameters (private namespace, defaults in
 *        config/control.yaml) and validates them. Errors name the parameter, its value and the allowed range.
 */
#pragma once

#include "hexapod_control/controller.h"

#include <hexapod_description/ros/param_reader.h>
#include <hexapod_description/validation.h>

#include <ros/node_handle.h>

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

/// Reads and validates every parameter. Throws hexapod_description::ParameterError naming the parameter, its
/// value and the allowed range.
inline NodeParams loadNodeParams(const ros::NodeHandle& pnh, int num_legs) {
  namespace rp = hexapod_description::ros_params;
  using hexapod_description::validation::requireSize;
  auto num = [&pnh](const std::string& name, double fallback, double lo, double hi) {
    return rp::readInRange(pnh, name, fallback, lo, hi);
  };
  auto vec3 = [&pnh](const std::string& name, const Eigen::Vector3d& fallback) {
    return rp::readVector3(pnh, name, fallback);
  };
  NodeParams p;
  p.urdf_path = rp::read<std::string>(pnh, "urdf_path", "");
  p.robot_yaml = rp::read<std::string>(pnh, "robot_yaml", "");
  Controller::Config& c = p.controller;
  c.gait.swing_duration = num("gait/swing_duration", c.gait.swing_duration, 0.05, 5.0);
  c.gait.stance_duration = num("gait/stance_duration", c.gait.stance_duration, 0.0, 10.0);
  std::vector<double> table;
  if (pnh.getParam("gait/lift_off_phase", table)) {  // unset: the tripod table of robot.yaml's tripod_groups
    requireSize(rp::fullName(pnh, "gait/lift_off_phase"), table.size(), static_cast<size_t>(num_legs));
    c.gait.lift_off_phase = table;
  }
  c.gait.wait_for_touchdown = rp::read(pnh, "gait/wait_for_touchdown", c.gait.wait_for_touchdown);
  c.gait.max_touchdown_wait = num("gait/max_touchdown_wait", c.gait.max_touchdown_wait, 0.0, 2.0);
  c.swing.step_height = num("swing/step_height", c.swing.step_height, 0.0, 0.4);
  c.swing.search_speed = num("swing/search_speed", c.swing.search_speed, 0.0, 5.0);
  c.swing.max_search_depth = num("swing/max_search_depth", c.swing.max_search_depth, 0.0, 1.0);
  c.impedance.kp = vec3("swing/impedance_kp", c.impedance.kp);
  c.impedance.kd = vec3("swing/impedance_kd", c.impedance.kd);
  c.cbc.kp_pos = vec3("cbc/kp_pos", c.cbc.kp_pos);
  c.cbc.kd_pos = vec3("cbc/kd_pos", c.cbc.kd_pos);
  c.cbc.kp_att = vec3("cbc/kp_att", c.cbc.kp_att);
  c.cbc.kd_att = vec3("cbc/kd_att", c.cbc.kd_att);
  std::vector<double> w;
  if (pnh.getParam("cbc/weights", w)) {
    requireSize(rp::fullName(pnh, "cbc/weights"), w.size(), 6);
    for (int k = 0; k < 6; ++k) c.cbc.weights[k] = w[k];
  }
  c.cbc.delta = num("cbc/delta", c.cbc.delta, 1e-9, 10.0);
  c.cbc.mu = num("cbc/mu", c.cbc.mu, 0.01, 2.0);
  c.cbc.fz_min = num("cbc/fz_min", c.cbc.fz_min, 0.0, 1e4);
  c.cbc.fz_max = num("cbc/fz_max", c.cbc.fz_max, 0.0, 1e4);
  c.cbc.solver = rp::readChoice(pnh, "cbc/solver", c.cbc.solver, {"eiquadprog", "nlopt_slsqp"});
  c.body.body_height = num("body/body_height", c.body.body_height, 0.05, 0.45);
  c.body.max_accel = num("body/max_accel", c.body.max_accel, 1e-3, 20.0);
  c.body.max_yaw_accel = num("body/max_yaw_accel", c.body.max_yaw_accel, 1e-3, 50.0);
  c.body.max_lead = num("body/max_lead", c.body.max_lead, 1e-3, 1.0);
  c.body.max_yaw_lead = num("body/max_yaw_lead", c.body.max_yaw_lead, 1e-3, 1.5);
  c.body.height_time_constant = num("body/height_time_constant", c.body.height_time_constant, 0.0, 10.0);
  c.joints.swing_kp = num("joints/swing_kp", c.joints.swing_kp, 0.0, 5000.0);
  c.joints.swing_kd = num("joints/swing_kd", c.joints.swing_kd, 0.0, 200.0);
  c.joints.stance_kp = num("joints/stance_kp", c.joints.stance_kp, 0.0, 5000.0);
  c.joints.stance_kd = num("joints/stance_kd", c.joints.stance_kd, 0.0, 200.0);
  c.joints.stand_up_kp = num("joints/stand_up_kp", c.joints.stand_up_kp, 0.0, 5000.0);
  c.joints.stand_up_kd = num("joints/stand_up_kd", c.joints.stand_up_kd, 0.0, 200.0);
  c.joints.damping_kd = num("joints/damping_kd", c.joints.damping_kd, 0.0, 200.0);
  c.joints.torque_limit = num("joints/torque_limit", c.joints.torque_limit, 0.1, 1000.0);
  c.nominal_reach = num("controller/nominal_reach", c.nominal_reach, 0.05, 1.0);
  c.stand_up_duration = num("controller/stand_up_duration", c.stand_up_duration, 0.0, 20.0);
  c.contact_min_normal_z = num("controller/contact_min_normal_z", c.contact_min_normal_z, 0.0, 1.0);
  c.contact_min_force = num("controller/contact_min_force", c.contact_min_force, 0.0, 1000.0);
  c.contact_debounce = num("controller/contact_debounce", c.contact_debounce, 0.0, 1.0);
  c.early_touchdown_phase = num("controller/early_touchdown_phase", c.early_touchdown_phase, 0.0, 1.0);
  c.dls_lambda = num("controller/dls_lambda", c.dls_lambda, 0.0, 1.0);
  c.max_vx = num("controller/max_vx", c.max_vx, 0.0, 2.0);
  c.max_vy = num("controller/max_vy", c.max_vy, 0.0, 2.0);
  c.max_yaw_rate = num("controller/max_yaw_rate", c.max_yaw_rate, 0.0, 5.0);
  c.stop_delay = num("controller/stop_delay", c.stop_delay, 0.0, 5.0);
  c.preplanner.max_step = num("controller/max_step", c.preplanner.max_step, 1e-3, 1.0);
  c.fit_stance_plane_tilt = rp::read(pnh, "controller/fit_stance_plane_tilt", c.fit_stance_plane_tilt);
  c.teleport_distance = num("controller/teleport_distance", c.teleport_distance, 0.01, 100.0);
  p.stale_timeout = num("node/stale_timeout", p.stale_timeout, 1e-3, 10.0);
  p.low_state_timeout = num("node/low_state_timeout", p.low_state_timeout, 1e-3, 60.0);
  p.input = rp::readChoice(pnh, "node/input", p.input, {"low_state", "sensor_topics"});
  p.odom_period_ticks = rp::readInRange(pnh, "node/odom_period_ticks", p.odom_period_ticks, 0, 1000);
  p.sync_wait = num("node/sync_wait", p.sync_wait, 1e-3, 10.0);
  p.plan_deadline = num("node/plan_deadline", p.plan_deadline, 0.0, 10.0);
  p.max_adjustment = num("node/max_adjustment", p.max_adjustment, -1.0, 1.0);
  p.use_elevation_map = rp::read(pnh, "node/use_elevation_map", p.use_elevation_map);
  p.elevation_map_timeout = num("node/elevation_map_timeout", p.elevation_map_timeout, 1e-3, 3600.0);
  p.gait_state_rate = num("node/gait_state_rate", p.gait_state_rate, 0.0, 10000.0);
  p.marker_rate = num("node/marker_rate", p.marker_rate, 0.0, 1000.0);
  c.validate();  // the cross-field rules (e.g. cbc.fz_min < cbc.fz_max)
  if (!c.gait.lift_off_phase.empty()) c.gait.validate(num_legs);
  return p;
}

}  // namespace ros_layer
}  // namespace hexapod_control
