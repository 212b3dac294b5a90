// Joint command (paper Section 5.3, Eq. 22-23).
#pragma once

#include "hexapod_control/leg_kinematics.h"
#include "hexapod_control/types.h"

#include <Eigen/Dense>

namespace hexapod_control {

/// Gains per leg phase and the torque clamp. The actuator applies
/// tau = tau_ff + K_Pj (q* - q) + K_Dj (qd* - qd) (Eq. 23), tau_ff = J^T {L}f* (Eq. 22).
class JointCommandMapper {
 public:
  struct Config {
    double swing_kp = 150.0, swing_kd = 3.0;   ///< [N m/rad], [N m s/rad]
    double stance_kp = 20.0, stance_kd = 1.0;
    double stand_up_kp = 150.0, stand_up_kd = 3.0;
    double damping_kd = 3.0;                   ///< safe damping stance (kp = 0)
    double torque_limit = 40.0;                ///< |tau_ff| clamp, also <= the URDF effort limit [N m]
    void validate() const;
  };
  enum class Phase { kSwing, kStance, kStandUp, kDamping };

  explicit JointCommandMapper(const Config& config);

  /// Fills the three joints of one leg starting at `offset` in `out`.
  /// @param force_leg the leg's feed-forward force in the LCS, as the force the foot applies to the
  ///        world (swing: {L}f_sw; stance: -{L}f_st, i.e. minus the ground reaction force) [N]
  void fill(const LegKinematics& leg, Phase phase, const Eigen::Vector3d& q, const Eigen::Vector3d& q_target,
            const Eigen::Vector3d& qd_target, const Eigen::Vector3d& force_leg, int offset,
            JointCommandData& out) const;
  const Config& config() const { return config_; }

 private:
  Config config_;
};

}  // namespace hexapod_control
