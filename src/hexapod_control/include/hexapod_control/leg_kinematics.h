// Leg kinematics of one 3-DOF hexapod leg (hip yaw, thigh pitch, shank pitch), read from the URDF through
// hexapod_description. All positions are foot-centre positions in the leg's hip frame (the paper's LCS,
// parallel to base_link, origin at the hip yaw axis).
#pragma once

#include <hexapod_description/robot_description.h>

#include <Eigen/Dense>

#include <array>
#include <string>

namespace hexapod_control {

/// Forward / inverse kinematics, Jacobian and reachability of one leg.
///
/// FK and the Jacobian are computed from the URDF joint chain (origins and axes) in general form. The
/// analytic IK assumes the chain's structure (a yaw axis, then two parallel pitch axes perpendicular to
/// it, with the segments along the joint frames' x axes) and checks that structure in the constructor;
/// it picks the knee branch the URDF's shank limits allow (knee up for negative shank angles here).
class LegKinematics {
 public:
  /// @throws std::invalid_argument when the chain does not have the yaw-pitch-pitch structure.
  explicit LegKinematics(const hexapod_description::Leg& leg);

  /// Foot centre in the hip frame [m] for joint angles q [rad].
  Eigen::Vector3d forward(const Eigen::Vector3d& q) const;
  /// d(forward)/dq, 3x3, hip frame [m/rad].
  Eigen::Matrix3d jacobian(const Eigen::Vector3d& q) const;

  /// Analytic IK: joint angles for the foot centre `p` in the hip frame [m]. Returns false (and the
  /// closest solution: the knee fully stretched toward p) when p is out of the leg's annulus. Joint limits
  /// are not enforced here; see reachable().
  bool inverse(const Eigen::Vector3d& p, Eigen::Vector3d& q) const;
  /// True when IK has a solution for p that lies within the joint limits shrunk by `margin` [rad].
  bool reachable(const Eigen::Vector3d& p, double margin = 0.0) const;

  /// Joint velocities for a foot velocity v (hip frame) by damped least squares
  /// qd = J^T (J J^T + lambda^2 I)^-1 v; lambda [m] keeps qd bounded near full extension.
  Eigen::Vector3d dlsVelocity(const Eigen::Vector3d& q, const Eigen::Vector3d& v, double lambda) const;

  /// Clamps q to the URDF limits.
  Eigen::Vector3d clampToLimits(const Eigen::Vector3d& q) const;

  double coxaLength() const { return coxa_; }
  double thighLength() const { return thigh_; }
  double shankLength() const { return shank_; }
  double mountYaw() const { return mount_yaw_; }
  /// Maximum reach from the thigh joint (thigh + shank) [m].
  double maxReach() const { return thigh_ + shank_; }
  const Eigen::Vector3d& lower() const { return lower_; }
  const Eigen::Vector3d& upper() const { return upper_; }
  const Eigen::Vector3d& effort() const { return effort_; }

 private:
  std::array<Eigen::Isometry3d, 3> origin_;
  std::array<Eigen::Vector3d, 3> axis_;
  Eigen::Isometry3d shank_to_foot_;
  double coxa_ = 0, thigh_ = 0, shank_ = 0, mount_yaw_ = 0;
  double s1_ = 1, s2_ = 1;  ///< +1 when the pitch axis is -y (positive angle lifts), -1 for +y
  Eigen::Vector3d lower_, upper_, effort_;
};

}  // namespace hexapod_control
