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
  /// "low_state": one hexapod_msgs/LowState per tick; "sensor_topics": /joint_states + /imu/data of one
  /// stamp (a driver that publishes the standard topics at the control rate).
  std::string input = "low_state";
  double max_adjustment = 0.0;
  bool use_elevation_map = true;
  double odometry_rate = 200.0;  ///< [Hz] sim time: TF odom -> base_link and /odometry
  double tick_period = 0.001;    ///< [s] sensor_topics: the tick counter is stamp / tick_period
  double cmd_vel_timeout = 0.5;  ///< [s] wall: no /cmd_vel for this long -> stop (deadman); 0 = off
  std::string odom_frame = "odom", base_frame = "base_link";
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
  c.gait.hold_after_wait = rp::read(pnh, "gait/hold_after_wait", c.gait.hold_after_wait);
  c.swing.step_height = num("swing/step_height", c.swing.step_height, 0.0, 0.4);
  c.swing.search_speed = num("swing/search_speed", c.swing.search_speed, 0.0, 5.0);
  c.swing.max_search_depth = num("swing/max_search_depth", c.swing.max_search_depth, 0.0, 1.0);
  c.swing.terrain_aware = rp::read(pnh, "swing/terrain_aware", c.swing.terrain_aware);
  c.swing.terrain_margin = num("swing/terrain_margin", c.swing.terrain_margin, 0.0, 0.2);
  c.swing.terrain_max_lift = num("swing/terrain_max_lift", c.swing.terrain_max_lift, 0.02, 0.5);
  c.swing.terrain_sample_step = num("swing/terrain_sample_step", c.swing.terrain_sample_step, 1e-4, 0.1);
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
  c.body.follow_terrain = rp::read(pnh, "body/follow_terrain", c.body.follow_terrain);
  c.body.tilt_min_r2 = num("body/tilt_min_r2", c.body.tilt_min_r2, 0.0, 1.0);
  c.body.tilt_min_slope = num("body/tilt_min_slope", c.body.tilt_min_slope, 0.0, 2.0);
  c.body.tilt_min_spread = num("body/tilt_min_spread", c.body.tilt_min_spread, 0.0, 1.0);
  c.body.max_tilt = num("body/max_tilt", c.body.max_tilt, 0.0, 0.6);
  c.body.tilt_time_constant = num("body/tilt_time_constant", c.body.tilt_time_constant, 0.0, 10.0);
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
  c.contact.force_on = num("contact/force_on", c.contact.force_on, 0.0, 1e4);
  c.contact.force_off = num("contact/force_off", c.contact.force_off, 0.0, 1e4);
  c.contact.filter_time_constant = num("contact/filter_time_constant", c.contact.filter_time_constant, 0.0, 1.0);
  c.contact.debounce = num("contact/debounce", c.contact.debounce, 0.0, 1.0);
  auto& e = c.estimator;
  e.gyro_noise_density = num("estimator/gyro_noise_density", e.gyro_noise_density, 1e-7, 1.0);
  e.accel_noise_density = num("estimator/accel_noise_density", e.accel_noise_density, 1e-6, 10.0);
  e.gyro_bias_walk = num("estimator/gyro_bias_walk", e.gyro_bias_walk, 0.0, 1.0);
  e.accel_bias_walk = num("estimator/accel_bias_walk", e.accel_bias_walk, 0.0, 10.0);
  e.foot_walk = num("estimator/foot_walk", e.foot_walk, 0.0, 1.0);
  e.encoder_sigma = num("estimator/encoder_sigma", e.encoder_sigma, 0.0, 0.1);
  e.kinematic_sigma = num("estimator/kinematic_sigma", e.kinematic_sigma, 1e-5, 0.1);
  e.slip_gate = num("estimator/slip_gate", e.slip_gate, 0.0, 1e6);
  e.init_duration = num("estimator/init_duration", e.init_duration, 0.01, 60.0);
  e.init_max_rate = num("estimator/init_max_rate", e.init_max_rate, 1e-4, 10.0);
  e.imu_timeout = num("estimator/imu_timeout", e.imu_timeout, 1e-3, 10.0);
  e.initial_gyro_bias_sigma = num("estimator/initial_gyro_bias_sigma", e.initial_gyro_bias_sigma, 1e-6, 1.0);
  e.initial_accel_bias_sigma = num("estimator/initial_accel_bias_sigma", e.initial_accel_bias_sigma, 1e-6, 10.0);
  c.early_touchdown_phase = num("controller/early_touchdown_phase", c.early_touchdown_phase, 0.0, 1.0);
  c.touchdown_max_speed = num("controller/touchdown_max_speed", c.touchdown_max_speed, 0.0, 10.0);
  c.dls_lambda = num("controller/dls_lambda", c.dls_lambda, 0.0, 1.0);
  c.max_vx = num("controller/max_vx", c.max_vx, 0.0, 2.0);
  c.max_vy = num("controller/max_vy", c.max_vy, 0.0, 2.0);
  c.max_yaw_rate = num("controller/max_yaw_rate", c.max_yaw_rate, 0.0, 5.0);
  c.stop_delay = num("controller/stop_delay", c.stop_delay, 0.0, 5.0);
  c.preplanner.max_step = num("controller/max_step", c.preplanner.max_step, 1e-3, 1.0);
  c.fit_stance_plane_tilt = rp::read(pnh, "controller/fit_stance_plane_tilt", c.fit_stance_plane_tilt);
  c.foothold_guard = rp::read(pnh, "controller/foothold_guard", c.foothold_guard);
  c.foothold_max_step = num("controller/foothold_max_step", c.foothold_max_step, 0.0, 0.5);
  c.foothold_search_radius = num("controller/foothold_search_radius", c.foothold_search_radius, 0.0, 0.3);
  c.plan_deadline = num("node/plan_deadline", c.plan_deadline, 0.0, 10.0);
  c.elevation_map_timeout = num("node/elevation_map_timeout", c.elevation_map_timeout, 1e-3, 3600.0);
  p.input = rp::readChoice(pnh, "node/input", p.input, {"low_state", "sensor_topics"});
  p.max_adjustment = num("node/max_adjustment", p.max_adjustment, -1.0, 1.0);
  p.use_elevation_map = rp::read(pnh, "node/use_elevation_map", p.use_elevation_map);
  p.odometry_rate = num("node/odometry_rate", p.odometry_rate, 0.0, 10000.0);
  p.tick_period = num("node/tick_period", p.tick_period, 1e-5, 1.0);
  p.cmd_vel_timeout = num("node/cmd_vel_timeout", p.cmd_vel_timeout, 0.0, 3600.0);
  p.odom_frame = rp::read<std::string>(pnh, "frames/odom", p.odom_frame);
  p.base_frame = rp::read<std::string>(pnh, "frames/base", p.base_frame);
  p.gait_state_rate = num("node/gait_state_rate", p.gait_state_rate, 0.0, 10000.0);
  p.marker_rate = num("node/marker_rate", p.marker_rate, 0.0, 1000.0);
  c.validate();  // the cross-field rules (e.g. cbc.fz_min < cbc.fz_max)
  if (!c.gait.lift_off_phase.empty()) c.gait.validate(num_legs);
  return p;
}

}  // namespace ros_layer
}  // namespace hexapod_control
