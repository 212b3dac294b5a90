// Plain data exchanged between the controller and whatever runs it (ROS layer, closed-loop harness).
#pragma once

#include "hexapod_description/robot_types.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <cstdint>
#include <functional>
#include <vector>

namespace hexapod_control {

/// Contact of one foot as the simulator (or a contact estimator) reports it.
using hexapod_description::FootContactState;

/// Measured robot state, everything in the world (odom) frame unless noted.
struct RobotState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();              ///< base_link origin [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< base_link -> world
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();       ///< world [m/s]
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();      ///< world [rad/s]
  Eigen::VectorXd q;                                               ///< joint angles, leg order [rad]
  Eigen::VectorXd qd;                                              ///< joint velocities [rad/s]
  std::vector<FootContactState> contacts;                          ///< per leg (may be empty)
};

/// Velocity command in the body's heading frame (REP-103: x forward, y left).
struct VelocityCommand {
  double vx = 0.0;        ///< [m/s]
  double vy = 0.0;        ///< [m/s]
  double yaw_rate = 0.0;  ///< [rad/s]
  bool isZero(double eps = 1e-6) const { return std::abs(vx) < eps && std::abs(vy) < eps && std::abs(yaw_rate) < eps; }
};

/// One actuator command per joint (paper Eq. 23).
using hexapod_description::JointCommandData;

/// Terrain height [m] at world (x, y), NaN when unknown; e.g. backed by an elevation map.
using HeightFunction = std::function<double(double x, double y)>;

}  // namespace hexapod_control
