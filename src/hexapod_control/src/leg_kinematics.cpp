#include "hexapod_control/leg_kinematics.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hexapod_control {
namespace {

bool alongX(const Eigen::Isometry3d& t, double tol = 1e-9) {
  return std::abs(t.translation().y()) < tol && std::abs(t.translation().z()) < tol &&
         t.translation().x() > 0.0 && t.linear().isIdentity(tol);
}

}  // namespace

LegKinematics::LegKinematics(const hexapod_description::Leg& leg) {
  auto fail = [&](const std::string& what) {
    std::ostringstream s;
    s << "LegKinematics: leg '" << leg.name << "': " << what
      << " (the analytic IK needs hip yaw about z, then two pitch joints about +-y with segments along x)";
    throw std::invalid_argument(s.str());
  };
  if (!leg.base_to_hip.linear().isIdentity(1e-9)) fail("hip frame is not parallel to base_link");
  for (int k = 0; k < 3; ++k) {
    origin_[k] = leg.joints[k].origin;
    axis_[k] = leg.joints[k].axis.normalized();
    lower_[k] = leg.joints[k].lower;
    upper_[k] = leg.joints[k].upper;
    effort_[k] = leg.joints[k].effort;
  }
  shank_to_foot_ = leg.shank_to_foot;
  if ((axis_[0] - Eigen::Vector3d::UnitZ()).norm() > 1e-9) fail("hip axis is not +z");
  const Eigen::Matrix3d r0 = origin_[0].linear();
  if (std::abs(r0(2, 2) - 1.0) > 1e-9) fail("hip joint origin is not a pure yaw");
  mount_yaw_ = std::atan2(r0(1, 0), r0(0, 0));
  if (!alongX(origin_[1])) fail("thigh joint origin is not along the coxa's x axis");
  if (!alongX(origin_[2])) fail("shank joint origin is not along the thigh's x axis");
  if (!alongX(shank_to_foot_)) fail("foot is not along the shank's x axis");
  for (int k = 1; k < 3; ++k)
    if (std::abs(std::abs(axis_[k].y()) - 1.0) > 1e-9) fail("pitch axis is not +-y");
  s1_ = axis_[1].y() < 0 ? 1.0 : -1.0;
  s2_ = axis_[2].y() < 0 ? 1.0 : -1.0;
  coxa_ = origin_[1].translation().x();
  thigh_ = origin_[2].translation().x();
  shank_ = shank_to_foot_.translation().x();
}

Eigen::Vector3d LegKinematics::forward(const Eigen::Vector3d& q) const {
  Eigen::Isometry3d t = origin_[0] * Eigen::AngleAxisd(q[0], axis_[0]);
  t = t * origin_[1] * Eigen::AngleAxisd(q[1], axis_[1]);
  t = t * origin_[2] * Eigen::AngleAxisd(q[2], axis_[2]);
  return (t * shank_to_foot_).translation();
}

Eigen::Matrix3d LegKinematics::jacobian(const Eigen::Vector3d& q) const {
  // Column k = axis_k (in the hip frame) x (foot - joint_k), from the same chain as forward().
  std::array<Eigen::Vector3d, 3> z, o;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int k = 0; k < 3; ++k) {
    t = t * origin_[k];
    z[k] = t.linear() * axis_[k];
    o[k] = t.translation();
    t = t * Eigen::AngleAxisd(q[k], axis_[k]);
  }
  const Eigen::Vector3d p = (t * shank_to_foot_).translation();
  Eigen::Matrix3d j;
  for (int k = 0; k < 3; ++k) j.col(k) = z[k].cross(p - o[k]);
  return j;
}

bool LegKinematics::inverse(const Eigen::Vector3d& p_hip, Eigen::Vector3d& q) const {
  const Eigen::Vector3d p = Eigen::AngleAxisd(-mount_yaw_, Eigen::Vector3d::UnitZ()) *
                            (p_hip - origin_[0].translation());
  q[0] = std::atan2(p.y(), p.x());
  const double r = std::hypot(p.x(), p.y()) - coxa_;
  const double z = p.z();
  const double l1 = thigh_, l2 = shank_;
  double d = (r * r + z * z - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  const bool ok = d >= -1.0 && d <= 1.0;
  d = std::clamp(d, -1.0, 1.0);
  // Knee branch: the sign of the shank's "lift" angle that its joint limits allow.
  const double branch = (0.5 * (lower_[2] + upper_[2]) * s2_) < 0.0 ? -1.0 : 1.0;
  const double a2 = branch * std::acos(d);
  const double a1 = std::atan2(z, r) - std::atan2(l2 * std::sin(a2), l1 + l2 * std::cos(a2));
  q[1] = s1_ * a1;
  q[2] = s2_ * a2;
  return ok;
}

bool LegKinematics::reachable(const Eigen::Vector3d& p, double margin) const {
  Eigen::Vector3d q;
  if (!inverse(p, q)) return false;
  for (int k = 0; k < 3; ++k)
    if (q[k] < lower_[k] + margin || q[k] > upper_[k] - margin) return false;
  return true;
}

Eigen::Vector3d LegKinematics::dlsVelocity(const Eigen::Vector3d& q, const Eigen::Vector3d& v, double lambda) const {
  const Eigen::Matrix3d j = jacobian(q);
  const Eigen::Matrix3d m = j * j.transpose() + lambda * lambda * Eigen::Matrix3d::Identity();
  return j.transpose() * m.ldlt().solve(v);
}

Eigen::Vector3d LegKinematics::clampToLimits(const Eigen::Vector3d& q) const {
  return q.cwiseMax(lower_).cwiseMin(upper_);
}

}  // namespace hexapod_control
