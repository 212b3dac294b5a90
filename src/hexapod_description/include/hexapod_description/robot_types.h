/// @file robot_types.h
/// @brief Plain data that the controller and whatever runs it (the simulator, a driver, the closed-loop
///        harness) exchange, defined once (ROS-free, header-only).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace hexapod_description {

/// Contact of one foot as the simulator (or a contact estimator) reports it.
struct FootContactState {
  bool in_contact = false;
  double normal_force = 0.0;                          ///< [N]
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< world (odom) [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, terrain -> foot
  double slip_speed = 0.0;                            ///< [m/s] tangential speed at the contact point
};

/// What the robot's own sensors report for one control tick (the content of hexapod_msgs/LowState): the
/// controller and its state estimator see only this. Ground truth never enters it.
struct SensorData {
  uint64_t tick = 0;       ///< tick counter of the driver / simulator
  double stamp = 0.0;      ///< sample time [s]
  /// Incremented by the simulator when it teleports the robot (reset, new terrain); a real driver keeps 0.
  /// A change restarts the estimator and the controller.
  uint32_t epoch = 0;
  Eigen::VectorXd q;       ///< encoder angles [rad], joint order (RobotDescription::jointNames())
  Eigen::VectorXd qd;      ///< joint velocities [rad/s] as the driver computes them (finite differences)
  Eigen::VectorXd tau;     ///< measured joint torques [N m]
  bool imu_valid = false;  ///< false: no IMU sample this tick (missing, or rejected as non-finite)
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   ///< angular velocity [rad/s], IMU frame = base_link
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  ///< specific force a - g [m/s^2], base_link
  /// Foot switches, leg order: 1 = pressed. Empty when the robot has none (the controller then estimates
  /// contact from the joint torques).
  std::vector<uint8_t> foot_switch;
};

/// One actuator command per joint, in the joint order of RobotDescription::jointNames() (paper Eq. 23):
///   tau = effort + kp (position - q) + kd (velocity - qd), clamped to the URDF effort limit.
struct JointCommandData {
  Eigen::VectorXd position;  ///< q*  [rad]
  Eigen::VectorXd velocity;  ///< qd* [rad/s]
  Eigen::VectorXd effort;    ///< feed-forward torque [N m]
  Eigen::VectorXd kp;        ///< [N m/rad]
  Eigen::VectorXd kd;        ///< [N m s/rad]
  void resize(int n) {
    position.setZero(n);
    velocity.setZero(n);
    effort.setZero(n);
    kp.setZero(n);
    kd.setZero(n);
  }
  int size() const { return static_cast<int>(position.size()); }
  /// A command holding `q` with gains kp, kd (zero velocity and feed-forward).
  static JointCommandData hold(const Eigen::VectorXd& q, double kp, double kd) {
    JointCommandData c;
    c.resize(static_cast<int>(q.size()));
    c.position = q;
    c.kp.setConstant(kp);
    c.kd.setConstant(kd);
    return c;
  }
};

}  // namespace hexapod_description
