// Plain data exchanged between the controller and whatever runs it (ROS layer, closed-loop harness).
#pragma once

#include "hexapod_description/robot_types.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <cstdint>
#include <functional>
#include <vector>

namespace hexapod_control {

/// What the robot's sensors report for one tick (encoders, joint torques, IMU).
using hexapod_description::SensorData;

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
