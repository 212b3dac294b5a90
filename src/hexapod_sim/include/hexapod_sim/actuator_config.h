// Actuator model of the simulator's joints (ROS-free). Included by simulator.h (SimConfig::actuators) and
// sensor_model.h (SensorProfile::actuators).
#pragma once

namespace hexapod_sim {

/// How the simulator solves the Coulomb joint friction (ActuatorConfig::coulomb_friction).
enum class CoulombSolver {
  /// After Bullet's contact solve of each substep, and before the positions are integrated: the friction
  /// impulses p (|p_i| <= coulomb_friction * h) that stop the joints as far as they can, with the active
  /// contact points and joint limits held at their solved velocities. p minimises the kinetic energy left
  /// in the joints, 1/2 p^T W p + qd^T p, with W the joints' inverse inertia under those constraints (from the
  /// multibody's inverse mass matrix); a projected Gauss-Seidel solves this box QP. Exact stiction and
  /// kinetic friction, dissipative; the cheap default.
  kImplicit,
  /// One Bullet btMultiBodyJointMotor (velocity target 0, impulse bound coulomb_friction * h) per joint in
  /// Bullet's sequential-impulse solve together with the contacts (PyBullet's joint friction). The same
  /// friction law; about 4x the physics time of the ideal actuators on the hexapod (the 18 rows keep the
  /// solver at its iteration cap). The reference the tests compare kImplicit with; it needs a collision
  /// shape on every link a joint moves (Bullet solves a multibody constraint only in a collider's island).
  kBulletMotor,
};

/// What happens between a JointCommand and the torque at the joint. All zero: the ideal actuator (the PD
/// torque of paper Eq. 23 acts at once and exactly, clamped to the URDF effort limit).
///
///  - delay_ticks: transport delay of the command (bus + driver). A command set before step k is the
///    set-point the driver uses from step k + delay_ticks on.
///  - time_constant: the motor torque tau_m follows the clamped PD torque tau_pd with a first-order lag,
///    discretised exactly per substep h: tau_m += (1 - exp(-h / T)) (tau_pd - tau_m).
///  - coulomb_friction: a joint friction torque of at most coulomb_friction that holds the joint still
///    against any smaller torque (stiction: no creep) and opposes motion with exactly coulomb_friction
///    (kinetic), solved implicitly at the velocity level per substep (coulomb_solver).
///  - viscous_friction: tau -= viscous_friction * qd (on top of the URDF <dynamics damping>).
/// The PD law runs on the joint's true position and velocity (the driver's high-rate motor-side loop).
struct ActuatorConfig {
  double time_constant = 0.0;     ///< [s] first-order torque lag; 0 = none
  int delay_ticks = 0;            ///< [ticks] transport delay of the command
  double coulomb_friction = 0.0;  ///< [N m]
  double viscous_friction = 0.0;  ///< [N m s/rad]
  CoulombSolver coulomb_solver = CoulombSolver::kImplicit;
  /// Throws hexapod_description::ParameterError naming the field ("ActuatorConfig.time_constant").
  void validate() const;
  bool ideal() const {
    return time_constant == 0.0 && delay_ticks == 0 && coulomb_friction == 0.0 && viscous_friction == 0.0;
  }
};

}  // namespace hexapod_sim
