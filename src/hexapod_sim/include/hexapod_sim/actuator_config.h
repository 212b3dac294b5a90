// Actuator model of the simulator's joints (ROS-free). Included by simulator.h (SimConfig::actuators) and
// sensor_model.h (SensorProfile::actuators).
#pragma once

namespace hexapod_sim {

/// What happens between a JointCommand and the torque at the joint. All zero: the ideal actuator (the PD
/// torque of paper Eq. 23 acts at once and exactly, clamped to the URDF effort limit).
///
///  - delay_ticks: transport delay of the command (bus + driver). A command set before step k is the
///    set-point the driver uses from step k + delay_ticks on.
///  - time_constant: the motor torque tau_m follows the clamped PD torque tau_pd with a first-order lag,
///    discretised exactly per substep h: tau_m += (1 - exp(-h / T)) (tau_pd - tau_m).
///  - coulomb_friction: a Bullet joint velocity constraint towards 0 whose impulse is bounded by
///    coulomb_friction * h (the model PyBullet uses for joint friction): it holds the joint still against
///    any torque below the friction level (stiction) and opposes motion with exactly coulomb_friction.
///  - viscous_friction: tau -= viscous_friction * qd (on top of the URDF <dynamics damping>).
/// The PD law runs on the joint's true position and velocity (the driver's high-rate motor-side loop).
struct ActuatorConfig {
  double time_constant = 0.0;     ///< [s] first-order torque lag; 0 = none
  int delay_ticks = 0;            ///< [ticks] transport delay of the command
  double coulomb_friction = 0.0;  ///< [N m]
  double viscous_friction = 0.0;  ///< [N m s/rad]
  /// Throws hexapod_description::ParameterError naming the field ("ActuatorConfig.time_constant").
  void validate() const;
  bool ideal() const {
    return time_constant == 0.0 && delay_ticks == 0 && coulomb_friction == 0.0 && viscous_friction == 0.0;
  }
};

}  // namespace hexapod_sim
