// What a real hexapod's own sensors report, computed from the simulator's ground truth (ROS-free).
//
// One SensorProfile selects everything: the IMU (white noise at a density, a constant bias drawn per run
// plus a bias random walk, no orientation), the joint encoders (quantised angles, velocity by finite
// differences of the measured angles, as a driver computes it), the noise on the measured joint torque, and
// the actuator model the Simulator applies (actuator_config.h). `ideal()` reproduces the exact truth;
// `realistic()` is the default of the stack (values and their sources in sensor_model.cpp and config/sim.yaml).
//
// Usage (the in-process harness and bullet_sim):
//   const SensorProfile profile = SensorProfile::realistic();
//   SimConfig cfg; cfg.actuators = profile.actuators;
//   Simulator sim(desc, terrain, cfg);
//   SensorModel sensors(profile, sim.jointEffort(), cfg.dt, seed);
//   loop { sim.setCommand(cmd); sim.step(); SensorData d = sensors.measure(sim.state()); }
//   after sim.resetRobot / loadTerrain: sensors.reset();   // new epoch, fresh finite differences
#pragma once

#include <hexapod_description/robot_types.h>
#include <hexapod_sim/actuator_config.h>
#include <hexapod_sim/simulator.h>

#include <Eigen/Core>

#include <cstdint>
#include <deque>
#include <random>
#include <string>

namespace hexapod_sim {

/// A 3-axis MEMS IMU at the base_link origin, axes of base_link. Densities are continuous-time; one sample
/// per tick dt has the discrete standard deviation density * sqrt(1 / dt).
struct ImuModel {
  double gyro_noise_density = 0.0;   ///< [rad/s/sqrt(Hz)] angle random walk
  double accel_noise_density = 0.0;  ///< [m/s^2/sqrt(Hz)] velocity random walk
  double gyro_bias_max = 0.0;        ///< [rad/s] constant bias, uniform per axis in [-max, max], drawn per run
  double gyro_bias_walk = 0.0;       ///< [rad/s/sqrt(s)] bias random walk: b += walk * sqrt(dt) * N(0, 1) per tick
  double accel_bias_max = 0.0;       ///< [m/s^2] constant bias, uniform per axis in [-max, max]
  double accel_bias_walk = 0.0;      ///< [m/s^2/sqrt(s)]
  bool provides_orientation = true;  ///< false: no orientation (sensor_msgs/Imu orientation_covariance[0] = -1)
};

/// Joint encoders and the driver's velocity.
struct EncoderModel {
  int bits_per_turn = 0;                   ///< quantisation step 2 pi / 2^bits [rad]; 0 = exact angle
  bool finite_difference_velocity = false; ///< false: the true joint velocity; true: from the measured angles
  /// Finite difference over this many ticks: qd[k] = (q[k] - q[k - N]) / (N dt), the mean of the last N
  /// one-tick differences (resolution step / (N dt), delay N/2 ticks). 1 = the raw one-tick difference.
  int velocity_window_ticks = 1;
};

/// A binary switch in each foot (a microswitch or a thresholded force-sensing resistor): pressed when the
/// vertical part of the foot's contact normal force, plus Gaussian noise, exceeds `threshold`; reported
/// `latency_ticks` ticks late (debouncing, sampling, the bus).
struct FootSwitchModel {
  bool enabled = true;
  double threshold = 1.0;  ///< [N]
  double noise = 0.0;      ///< [N] 1 sigma on the force the switch sees
  int latency_ticks = 0;   ///< [ticks]
};

struct SensorProfile {
  std::string name = "ideal";
  ImuModel imu;
  EncoderModel encoders;
  FootSwitchModel foot_switches;
  double effort_noise = 0.0;  ///< measured-torque noise, 1 sigma, as a fraction of each joint's effort limit
  ActuatorConfig actuators;   ///< copy into SimConfig::actuators

  /// Exact truth (the simulator's state as it is), ideal actuators, zero noise, IMU orientation given.
  static SensorProfile ideal();
  /// BMI088-class IMU, 14-bit encoders, 2 % torque noise, 3 ms torque lag, 1 tick delay, joint friction.
  static SensorProfile realistic();
  /// "ideal" or "realistic"; throws hexapod_description::ParameterError naming `parameter` otherwise.
  static SensorProfile byName(const std::string& name, const std::string& parameter = "sensors.profile");
  /// Throws hexapod_description::ParameterError naming the field ("SensorProfile.imu.gyro_noise_density").
  void validate() const;
};

class SensorModel {
 public:
  /// `effort_limits`: per joint [N m] (Simulator::jointEffort()); `dt`: the tick [s]. The biases are drawn
  /// here from `seed`: the same seed gives the same biases and the same noise sequence.
  SensorModel(const SensorProfile& profile, const Eigen::VectorXd& effort_limits, double dt, uint64_t seed);

  /// The sensors of one tick; call once per tick after Simulator::step() (and once after construction or a
  /// reset for the state the robot starts in). tick/stamp from the truth, epoch = number of reset() calls.
  hexapod_description::SensorData measure(const SimState& truth);
  /// After a teleport (reset, new terrain): clears the finite-difference history and increments the
  /// epoch. Redraws nothing (the biases belong to the part, not to the run segment).
  void reset();

  const Eigen::Vector3d& gyroBias() const { return gyro_bias_; }    ///< current gyro bias [rad/s]
  const Eigen::Vector3d& accelBias() const { return accel_bias_; }  ///< current accelerometer bias [m/s^2]
  const SensorProfile& profile() const { return profile_; }
  double encoderStep() const { return step_; }  ///< [rad]; 0 = exact
  double gyroSigma() const;   ///< discrete per-sample standard deviation [rad/s]
  double accelSigma() const;  ///< [m/s^2]
  uint32_t epoch() const { return epoch_; }

 private:
  SensorProfile profile_;
  Eigen::VectorXd effort_sigma_;
  double dt_;
  double step_ = 0.0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero(), accel_bias_ = Eigen::Vector3d::Zero();
  std::deque<Eigen::VectorXd> history_;  ///< last measured angles, newest at the back
  std::deque<std::vector<uint8_t>> switch_history_;  ///< foot switch states of the last ticks (latency)
  uint32_t epoch_ = 0;
};

}  // namespace hexapod_sim
