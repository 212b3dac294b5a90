// Body trajectory (paper Section 4.3): desired position, velocity and attitude integrated from the velocity
// command, plus the Eq. 12 correction from optimised footholds, cubic-interpolated over the swing.
#pragma once

#include "hexapod_control/balance_controller.h"
#include "hexapod_control/types.h"

#include <Eigen/Dense>

#include <vector>

namespace hexapod_control {

class BodyTrajectory {
 public:
  struct Config {
    double body_height = 0.25;       ///< base_link above the ground under the stance feet [m]
    double max_accel = 0.5;          ///< command ramp [m/s^2]
    double max_yaw_accel = 2.0;      ///< command ramp [rad/s^2]
    double max_lead = 0.08;          ///< |desired - measured| horizontal bound [m] (no wind-up)
    double max_yaw_lead = 0.2;       ///< [rad]
    double height_time_constant = 0.3;  ///< low-pass of the ground height under the body [s]
    /// Perceptive mode: height and attitude follow the plane through the support points and the swing targets
    /// when it is a staircase or a slope (the fitted plane explains >= tilt_min_r2 of the height variance or the
    /// heights spread over >= tilt_min_spread, and it is steeper than tilt_min_slope); on rough ground the body
    /// stays level at the mean height.
    bool follow_terrain = true;
    double tilt_min_r2 = 0.85;          ///< [-] coefficient of determination of the plane fit
    double tilt_min_slope = 0.08;       ///< [-] |gradient| of the plane (4.6 deg)
    double tilt_min_spread = 0.15;      ///< [m] or the heights spread over more than this (taller than a strip)
    double max_tilt = 0.35;             ///< [rad] bound of the commanded roll and pitch
    double tilt_time_constant = 0.3;    ///< [s] low-pass of the commanded roll and pitch
    void validate() const;
  };
  explicit BodyTrajectory(const Config& config);

  /// Starts the reference at the measured pose; ground_z = terrain height under the stance feet [m].
  void reset(const Eigen::Vector3d& position, double yaw, double ground_z);

  /// Advances by dt [s] with the command (heading frame) and returns the desired body state (world).
  /// @param measured the estimated body position [m] and yaw [rad] (for the lead bound)
  /// @param ground_z current terrain height estimate under the stance feet [m]
  BodyState update(double dt, const VelocityCommand& cmd, const Eigen::Vector3d& measured, double measured_yaw,
                   double ground_z);
  /// The same with a commanded roll and pitch [rad] (heading frame: pitch about the yawed y axis, then roll),
  /// clamped to max_tilt and low-passed with tilt_time_constant. Zero tilt gives update() above exactly.
  BodyState update(double dt, const VelocityCommand& cmd, const Eigen::Vector3d& measured, double measured_yaw,
                   double ground_z, double roll, double pitch);
  double roll() const { return roll_; }
  double pitch() const { return pitch_; }

  /// Eq. 12 with the mean: delta = mean_i (p*_i - p_pre,i) (horizontal only; dz = 0).
  static Eigen::Vector3d correctionFromFootholds(const std::vector<Eigen::Vector3d>& optimised,
                                                 const std::vector<Eigen::Vector3d>& preplanned);
  /// Adds `delta` to the trajectory, blended in by a cubic with zero end velocities over `duration` [s]
  /// (the rest of the current swing). Corrections accumulate (the body trajectory stays shifted).
  void addCorrection(const Eigen::Vector3d& delta, double duration);

  /// Ramped command as world-frame linear and angular velocity.
  Eigen::Vector3d desiredVelocity() const;
  Eigen::Vector3d desiredAngularVelocity() const { return Eigen::Vector3d(0, 0, yaw_rate_); }
  const BodyState& desired() const { return desired_; }
  double yaw() const { return yaw_; }
  /// Correction offset now [m] (for tests and logs).
  Eigen::Vector3d correctionOffset() const;
  const Config& config() const { return config_; }

 private:
  Config config_;
  Eigen::Vector3d ref_ = Eigen::Vector3d::Zero();  ///< integrated reference (x, y), z unused
  double yaw_ = 0.0, ground_z_ = 0.0;
  double roll_ = 0.0, pitch_ = 0.0;                 ///< low-passed commanded tilt [rad]
  double vx_ = 0, vy_ = 0, yaw_rate_ = 0;           ///< ramped command (heading frame)
  Eigen::Vector3d corr_from_ = Eigen::Vector3d::Zero(), corr_to_ = Eigen::Vector3d::Zero();
  double corr_t_ = 0.0, corr_duration_ = 0.0;
  BodyState desired_;
};

}  // namespace hexapod_control
