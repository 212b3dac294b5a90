// Swing-leg control (paper Section 5.1): the cycloid swing trajectory (Eq. 13) and the virtual-model
// impedance of the swing foot (Eq. 14-15).
#pragma once

#include "hexapod_control/types.h"

#include <Eigen/Dense>

#include <vector>

namespace hexapod_control {

/// Eq. 13: p(xi) = p0 + (p* - p0) (xi - sin xi) / 2pi + [0 0 h_z/2] (1 - cos xi), xi = 2 pi t_sw / T_sw.
///
/// (The paper omits the "+ p0"; without it the foot would start at the origin.) Position and velocity are
/// continuous, the velocity is zero at lift-off and touchdown. The target may change mid-swing (a new plan):
/// the curve keeps its start point and duration, so the change enters smoothly weighted by (xi - sin xi)/2pi.
/// After the swing (t_sw > T_sw) a foot that has not touched down keeps moving down at `search_speed`.
///
/// Terrain-aware swing (perceptive mode, setTerrain()): the path is planned over the terrain profile between
/// lift-off and target instead. The apex z_a = max(profile + terrain_margin, cycloid apex), where the profile
/// is the highest terrain (+ foot radius) along the segment start -> target, dilated by the foot radius and a
/// centimetre, and the cycloid apex is the Eq. 13 mid-swing height (mean end height + h_z); z_a is capped
/// at terrain_max_lift above the higher end point. The foot rises to z_a (minimum-jerk), moves across while up
/// (quintic in the horizontal distance) and comes down over the target (minimum-jerk): C2, zero velocity at both
/// ends. The rise, transfer and descent windows start as the cycloid's (rise [0, 1/2], transfer [0.1, 0.9],
/// descent [1/2, 1]) and narrow until the sampled path clears the profile by the margin (the narrowest, transfer
/// inside the plateau, clears it by construction). Without a height function (blind) the cycloid is unchanged.
class SwingTrajectory {
 public:
  struct Config {
    double step_height = 0.15;   ///< h_z [m]
    double search_speed = 1.5;   ///< downward search after the swing [m/s]
    double max_search_depth = 0.3;  ///< below the target [m]
    bool terrain_aware = true;      ///< the controller plans swings over its terrain heights (perceptive mode)
    double terrain_margin = 0.04;   ///< terrain-aware swing: foot bottom above the profile [m]
    double terrain_max_lift = 0.3;  ///< terrain-aware swing: apex at most this above the higher end [m]
    double terrain_sample_step = 0.01;  ///< terrain-aware swing: profile sampling along the segment [m]
    void validate() const;
  };
  /// The profile and windows of a terrain-aware swing (for tests and logs).
  struct TerrainPlan {
    bool active = false;         ///< a terrain-aware path (else the cycloid)
    double apex = 0.0;           ///< z_a [m], foot centre
    double profile_max = 0.0;    ///< highest terrain + foot radius along the segment [m] (-inf if unknown)
    double rise_end = 0.5, descent_start = 0.5;  ///< phase windows of the vertical motion
    double transfer_start = 0.1, transfer_end = 0.9;  ///< phase window of the horizontal motion
    bool clears = true;          ///< the sampled path clears profile + margin
  };
  SwingTrajectory() = default;
  explicit SwingTrajectory(const Config& config);

  /// Starts a swing from `start` (world, foot centre) toward `target`, lasting `duration` [s].
  void start(const Eigen::Vector3d& start, const Eigen::Vector3d& target, double duration);
  /// Changes the touchdown target (Eq. 13 with the new p*), keeps start and timing. A terrain-aware swing
  /// re-plans its apex and windows when the target moved by more than 5 mm and the foot is still in the first
  /// `replan_until` of the swing (`t` [s] since lift-off; later only the target moves).
  void retarget(const Eigen::Vector3d& target, double t = 0.0);

  /// Terrain-aware mode: plans the path over `height` (terrain height [m] at x, y; NaN = unknown, ignored)
  /// from the next start(); an empty function restores the cycloid. `foot_radius` [m].
  void setTerrain(HeightFunction height, double foot_radius);
  const TerrainPlan& terrainPlan() const { return plan_; }
  /// Phase of the swing until which a terrain-aware retarget re-plans the apex.
  static constexpr double replan_until = 0.3;

  /// Position [m] and velocity [m/s] at time t since lift-off [s].
  void evaluate(double t, Eigen::Vector3d& p, Eigen::Vector3d& v) const;

  const Eigen::Vector3d& startPoint() const { return start_; }
  const Eigen::Vector3d& target() const { return target_; }
  double duration() const { return duration_; }
  const Config& config() const { return config_; }

 private:
  void planOverTerrain();
  void evaluateTerrain(double s, Eigen::Vector3d& p, Eigen::Vector3d& v) const;
  /// A profile (one value per sample along the segment) at fraction u of it: the higher neighbour.
  static double sampled(const std::vector<double>& samples, double u);

  Config config_;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero(), target_ = Eigen::Vector3d::Zero();
  double duration_ = 1.0;
  HeightFunction height_;
  double foot_radius_ = 0.0;
  TerrainPlan plan_;
  Eigen::Vector3d planned_target_ = Eigen::Vector3d::Zero();
  std::vector<double> required_;  ///< foot-centre height clearing the profile by the margin, per sample
  std::vector<double> touch_;     ///< foot-centre height touching the profile, per sample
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
