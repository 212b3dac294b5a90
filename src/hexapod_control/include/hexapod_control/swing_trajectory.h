// Swing-leg control (paper Section 5.1): the cycloid swing trajectory (Eq. 13) and the virtual-model
// impedance of the swing foot (Eq. 14-15).
#pragma once

#include <Eigen/Dense>

namespace hexapod_control {

/// Eq. 13: p(xi) = p0 + (p* - p0) (xi - sin xi) / 2pi + [0 0 h_z/2] (1 - cos xi), xi = 2 pi t_sw / T_sw.
///
/// (The paper omits the "+ p0"; without it the foot would start at the origin.) Position and velocity are
/// continuous, the velocity is zero at lift-off and touchdown. The target may change mid-swing (a new plan):
/// the curve keeps its start point and duration, so the change enters smoothly weighted by (xi - sin xi)/2pi.
/// After the swing (t_sw > T_sw) a foot that has not touched down keeps moving down at `search_speed`.
class SwingTrajectory {
 public:
  struct Config {
    double step_height = 0.15;   ///< h_z [m]
    double search_speed = 1.5;   ///< downward search after the swing [m/s]
    double max_search_depth = 0.3;  ///< below the target [m]
    void validate() const;
  };
  SwingTrajectory() = default;
  explicit SwingTrajectory(const Config& config);

  /// Starts a swing from `start` (world, foot centre) toward `target`, lasting `duration` [s].
  void start(const Eigen::Vector3d& start, const Eigen::Vector3d& target, double duration);
  /// Changes the touchdown target (Eq. 13 with the new p*), keeps start and timing.
  void retarget(const Eigen::Vector3d& target) { target_ = target; }

  /// Position [m] and velocity [m/s] at time t since lift-off [s].
  void evaluate(double t, Eigen::Vector3d& p, Eigen::Vector3d& v) const;

  const Eigen::Vector3d& startPoint() const { return start_; }
  const Eigen::Vector3d& target() const { return target_; }
  double duration() const { return duration_; }
  const Config& config() const { return config_; }

 private:
  Config config_;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero(), target_ = Eigen::Vector3d::Zero();
  double duration_ = 1.0;
};

/// Eq. 14-15: virtual spring-damper pulling the swing foot onto its trajectory, in the leg frame (LCS).
class SwingImpedance {
 public:
  struct Config {
    Eigen::Vector3d kp{300.0, 300.0, 300.0};  ///< {L}K_P [N/m]
    Eigen::Vector3d kd{5.0, 5.0, 5.0};        ///< {L}K_D [N s/m]
    void validate() const;
  };
  explicit SwingImpedance(const Config& config);

  /// Eq. 14: {L}l* = R^T (p_xi - p_b) - {B}p_hip.
  static Eigen::Vector3d targetInLeg(const Eigen::Matrix3d& R, const Eigen::Vector3d& p_b,
                                     const Eigen::Vector3d& p_hip, const Eigen::Vector3d& p_xi);
  /// Velocity of that target relative to the hip, in the LCS, for body velocity v_b and rate w_b (world).
  static Eigen::Vector3d targetVelocityInLeg(const Eigen::Matrix3d& R, const Eigen::Vector3d& p_b,
                                             const Eigen::Vector3d& v_b, const Eigen::Vector3d& w_b,
                                             const Eigen::Vector3d& p_xi, const Eigen::Vector3d& v_xi);
  /// Eq. 15: {L}f_sw = K_P (l* - l) + K_D (l*' - l') [N].
  Eigen::Vector3d force(const Eigen::Vector3d& l_target, const Eigen::Vector3d& l, const Eigen::Vector3d& ld_target,
                        const Eigen::Vector3d& ld) const;

 private:
  Config config_;
};

}  // namespace hexapod_control
