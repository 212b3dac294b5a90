#include "hexapod_control/joint_command.h"

#include <hexapod_description/validation.h>

#include <string>

namespace hexapod_control {

void JointCommandMapper::Config::validate() const {
  using hexapod_description::validation::requireRange;
  // every phase's PD gains share one range: kp in [0, 5000] N m/rad, kd in [0, 200] N m s/rad
  const std::string phases[] = {"swing", "stance", "stand_up"};
  const double kps[] = {swing_kp, stance_kp, stand_up_kp}, kds[] = {swing_kd, stance_kd, stand_up_kd};
  for (int k = 0; k < 3; ++k) {
    requireRange("joints." + phases[k] + "_kp", kps[k], 0.0, 5000.0, "N m/rad");
    requireRange("joints." + phases[k] + "_kd", kds[k], 0.0, 200.0, "N m s/rad");
  }
  requireRange("joints.damping_kd", damping_kd, 0.0, 200.0, "N m s/rad");
  requireRange("joints.torque_limit", torque_limit, 0.1, 1000.0, "N m");
}

JointCommandMapper::JointCommandMapper(const Config& config) : config_(config) { config_.validate(); }

void JointCommandMapper::fill(const LegKinematics& leg, Phase phase, const Eigen::Vector3d& q,
                              const Eigen::Vector3d& q_target, const Eigen::Vector3d& qd_target,
                              const Eigen::Vector3d& force_leg, int offset, JointCommandData& out) const {
  double kp = 0, kd = 0;
  switch (phase) {
    case Phase::kSwing: kp = config_.swing_kp; kd = config_.swing_kd; break;
    case Phase::kStance: kp = config_.stance_kp; kd = config_.stance_kd; break;
    case Phase::kStandUp: kp = config_.stand_up_kp; kd = config_.stand_up_kd; break;
    case Phase::kDamping: kp = 0.0; kd = config_.damping_kd; break;
  }
  // Eq. 22-23: tau_ff = J^T f with f the force the foot applies.
  Eigen::Vector3d tau = leg.jacobian(q).transpose() * force_leg;
  if (phase == Phase::kDamping) tau.setZero();
  for (int k = 0; k < 3; ++k) {
    const double lim = std::min(config_.torque_limit, leg.effort()[k] > 0 ? leg.effort()[k] : config_.torque_limit);
    out.effort[offset + k] = std::clamp(std::isfinite(tau[k]) ? tau[k] : 0.0, -lim, lim);
    out.position[offset + k] = phase == Phase::kDamping ? q[k] : q_target[k];
    out.velocity[offset + k] = phase == Phase::kDamping ? 0.0 : qd_target[k];
    out.kp[offset + k] = kp;
    out.kd[offset + k] = kd;
  }
}

}  // namespace hexapod_control
