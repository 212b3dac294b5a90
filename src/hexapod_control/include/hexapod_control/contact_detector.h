// Touchdown detection from what the robot measures: the ground reaction force of each foot estimated from its
// measured joint torques and the leg Jacobian, f = -J^-T tau (the joint torques balance the force the foot
// applies to the ground, paper Eq. 22), rotated into the world with the estimated attitude. The vertical
// component, low-pass filtered against the torque noise, is compared with two thresholds (hysteresis).
//
// Why torques and not a foot switch: the paper's robot (Section 2, LittleStrong) has encoders, motor currents
// and an IMU, no foot sensors; nor do most hexapods. Estimating the force needs nothing the robot lacks and
// gives a force, not only a bit, so the threshold can sit well above the swing leg's own dynamics.
#pragma once

#include "hexapod_control/leg_kinematics.h"

#include <Eigen/Dense>

#include <vector>

namespace hexapod_control {

class ContactDetector {
 public:
  struct Config {
    double force_on = 20.0;              ///< [N] filtered vertical ground force above this: contact
    double force_off = 10.0;             ///< [N] below this: no contact (hysteresis)
    double filter_time_constant = 0.004; ///< [s] first-order low-pass of the force estimate
    double debounce = 0.02;              ///< [s] a contact is dropped only after this long below force_off
    void validate() const;               ///< throws hexapod_description::ParameterError ("contact.<field>")
  };

  ContactDetector(const Config& config, int num_legs);

  /// One tick: the leg's joint angles q and measured torques tau (leg order, 3 per leg), the body attitude
  /// (base_link -> world) and the tick's dt [s]. Non-finite torques leave a leg's estimate unchanged.
  void update(const std::vector<LegKinematics>& legs, const Eigen::VectorXd& q, const Eigen::VectorXd& tau,
              const Eigen::Matrix3d& rotation, double dt);
  void reset();

  bool contact(int leg) const { return contact_[leg]; }
  /// Filtered ground reaction force on the foot, world frame [N].
  const Eigen::Vector3d& force(int leg) const { return force_[leg]; }
  const Config& config() const { return config_; }

  /// Ground reaction force on the foot in the leg frame for joint torques tau: -J^-T tau (damped near a
  /// singular Jacobian).
  static Eigen::Vector3d footForce(const LegKinematics& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& tau);

 private:
  Config config_;
  std::vector<bool> contact_;
  std::vector<double> below_time_;
  std::vector<Eigen::Vector3d> force_;
  bool first_ = true;
};

}  // namespace hexapod_control
