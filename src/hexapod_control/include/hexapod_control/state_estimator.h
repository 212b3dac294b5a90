// State estimation from what the robot measures: an extended Kalman filter fusing the IMU with the leg
// kinematics of the stance feet (Bloesch et al., RSS 2012, "State estimation for legged robots: consistent
// fusion of leg kinematics and IMU", the paper's ref. 31). ROS-free; the controller owns one and feeds it
// every tick, the ROS layer publishes its estimate (TF odom -> base_link, /odometry).
//
// Frames (REP-105): the estimate is base_link in odom. odom starts where the robot initialises: x = y = 0,
// yaw = 0, z such that the ground under the stance feet is at z = 0 (their mean). Roll and pitch come from
// gravity.
//
// States: position p, velocity v (odom), orientation R (base_link -> odom), accelerometer bias b_a, gyro
// bias b_g (base_link), and one position per foot (odom). Error state: 15 + 3 x legs.
#pragma once

#include "hexapod_control/balance_controller.h"  // BodyState
#include "hexapod_control/leg_kinematics.h"

#include <hexapod_description/robot_description.h>
#include <hexapod_description/robot_types.h>

#include <Eigen/Dense>

#include <cstdint>
#include <memory>
#include <vector>

namespace hexapod_control {

using hexapod_description::SensorData;

class StateEstimator {
 public:
  struct Config {
    // Process noise (continuous densities), defaults from the realistic sensor profile (hexapod_sim/sim.yaml).
    double gyro_noise_density = 2.4e-4;     ///< [rad/s/sqrt(Hz)]
    double accel_noise_density = 1.7e-3;    ///< [m/s^2/sqrt(Hz)]
    double gyro_bias_walk = 1e-5;           ///< [rad/s^2/sqrt(Hz)]
    double accel_bias_walk = 1e-4;          ///< [m/s^3/sqrt(Hz)]
    double foot_walk = 1e-3;                ///< stance foot position random walk [m/sqrt(s)] (small slips)
    // Measurement noise of the kinematic foot position.
    double encoder_sigma = 4e-4;            ///< [rad] per joint (quantisation and backlash)
    double kinematic_sigma = 3e-3;          ///< [m] model error of the foot position (foot rolling, flex)
    /// Mahalanobis gate (chi^2 with 3 dof) on each stance foot's residual; beyond it the foot is taken
    /// as slipping: its update is skipped and its foot state re-anchored.
    double slip_gate = 16.27;               ///< 99.9 % of chi^2(3)
    // Start-up.
    double init_duration = 0.5;             ///< [s] standing still: gyro bias and gravity direction
    double init_max_rate = 0.05;            ///< [rad/s] a gyro mean above this during init restarts it
    double imu_timeout = 0.02;              ///< [s] without IMU samples: kinematics-only, reported
    double initial_gyro_bias_sigma = 5.3e-3;   ///< [rad/s] (0.3 deg/s)
    double initial_accel_bias_sigma = 0.05;    ///< [m/s^2]
    double gravity = 9.81;                  ///< [m/s^2]
    /// The sphere feet roll on the ground without slipping: a stance foot's centre moves with the foot's
    /// rotation (radius robot.legs[i].foot_radius). false: the centre is taken as fixed.
    bool foot_rolling = true;
    /// [s] after a leg enters stance its foot is re-anchored every tick (impact, settling) for this long
    /// before its kinematics update the estimate.
    double touchdown_settle = 0.01;
    void validate() const;                  ///< throws hexapod_description::ParameterError
  };

  enum class Status { kInitialising, kReady, kNoImu };

  struct Counters {
    uint64_t imu_rejected = 0;      ///< non-finite IMU samples dropped
    uint64_t imu_missing = 0;       ///< ticks without an IMU sample
    uint64_t encoder_rejected = 0;  ///< non-finite or gated joint readings
    uint64_t slips_rejected = 0;    ///< stance-foot updates rejected by the Mahalanobis gate
  };

  StateEstimator(const hexapod_description::RobotDescription& robot, const Config& config);

  /// One tick. `stance[i]`: leg i's foot is on the ground and meant to be still (the controller's stance
  /// legs). Feet entering stance are anchored at their kinematic position. Non-finite inputs are dropped and
  /// counted; the filter never takes a NaN into its state.
  void update(const SensorData& s, const std::vector<bool>& stance);
  /// Back to initialising (the robot was teleported, or the controller restarts).
  void reset();

  Status status() const { return status_; }
  bool ready() const { return status_ != Status::kInitialising; }
  /// base_link in odom: position, rotation, velocity (odom), angular velocity (odom, bias-corrected).
  const BodyState& estimate() const { return body_; }
  /// Covariance of (position, orientation error, velocity), odom axes; orientation as a rotation vector [rad].
  Eigen::Matrix<double, 9, 9> poseVelocityCovariance() const;
  Eigen::Vector3d gyroBias() const;
  Eigen::Vector3d accelBias() const;
  /// The filter's foot position of leg i (odom) [m].
  Eigen::Vector3d footPosition(int leg) const;
  /// Seconds since the last accepted IMU sample (0 while it streams).
  double imuAge() const { return imu_age_; }
  const Counters& counters() const { return counters_; }
  const Config& config() const { return config_; }

 private:
  // implementation detail of the filter (see state_estimator.cpp); the private members may change
  hexapod_description::RobotDescription robot_;
  Config config_;
  std::vector<LegKinematics> kin_;
  Status status_ = Status::kInitialising;
  BodyState body_;
  Counters counters_;
  double imu_age_ = 0.0;
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace hexapod_control
