#include "hexapod_control/body_trajectory.h"

#include <hexapod_description/validation.h>

#include <angles/angles.h>

#include <algorithm>
#include <cmath>

namespace hexapod_control {
namespace {
double approach(double x, double target, double max_step) {
  return x + std::clamp(target - x, -max_step, max_step);
}
}  // namespace

void BodyTrajectory::Config::validate() const {
  using namespace hexapod_description::validation;
  requireRangeOpenLow("body.body_height", body_height, 0.05, 0.45, "m");
  requireRangeOpenLow("body.max_accel", max_accel, 0.0, 20.0, "m/s^2");
  requireRangeOpenLow("body.max_yaw_accel", max_yaw_accel, 0.0, 50.0, "rad/s^2");
  requireRangeOpenLow("body.max_lead", max_lead, 0.0, 1.0, "m");
  requireRangeOpenLow("body.max_yaw_lead", max_yaw_lead, 0.0, 1.5, "rad");
  requireRange("body.height_time_constant", height_time_constant, 0.0, 10.0, "s");
  requireRange("body.tilt_min_r2", tilt_min_r2, 0.0, 1.0, "");
  requireRange("body.tilt_min_slope", tilt_min_slope, 0.0, 2.0, "");
  requireRange("body.tilt_min_spread", tilt_min_spread, 0.0, 1.0, "m");
  requireRange("body.max_tilt", max_tilt, 0.0, 0.6, "rad");
  requireRange("body.tilt_time_constant", tilt_time_constant, 0.0, 10.0, "s");
}

BodyTrajectory::BodyTrajectory(const Config& config) : config_(config) { config_.validate(); }

void BodyTrajectory::reset(const Eigen::Vector3d& position, double yaw, double ground_z) {
  ref_ = position;
  yaw_ = yaw;
  ground_z_ = ground_z;
  roll_ = pitch_ = 0.0;
  vx_ = vy_ = yaw_rate_ = 0.0;
  corr_from_ = corr_to_ = Eigen::Vector3d::Zero();
  corr_t_ = corr_duration_ = 0.0;
  desired_ = BodyState();
  desired_.position = Eigen::Vector3d(ref_.x(), ref_.y(), ground_z_ + config_.body_height);
  desired_.rotation = Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::Vector3d BodyTrajectory::desiredVelocity() const {
  return Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(vx_, vy_, 0.0);
}

Eigen::Vector3d BodyTrajectory::correctionOffset() const {
  if (corr_duration_ <= 0.0) return corr_to_;
  const double s = std::clamp(corr_t_ / corr_duration_, 0.0, 1.0);
  return corr_from_ + (corr_to_ - corr_from_) * (3 * s * s - 2 * s * s * s);
}

BodyState BodyTrajectory::update(double dt, const VelocityCommand& cmd, const Eigen::Vector3d& measured,
                                 double measured_yaw, double ground_z) {
  return update(dt, cmd, measured, measured_yaw, ground_z, 0.0, 0.0);
}

BodyState BodyTrajectory::update(double dt, const VelocityCommand& cmd, const Eigen::Vector3d& measured,
                                 double measured_yaw, double ground_z, double roll, double pitch) {
  vx_ = approach(vx_, cmd.vx, config_.max_accel * dt);
  vy_ = approach(vy_, cmd.vy, config_.max_accel * dt);
  yaw_rate_ = approach(yaw_rate_, cmd.yaw_rate, config_.max_yaw_accel * dt);
  const Eigen::Vector3d v = desiredVelocity();
  ref_ += v * dt;
  yaw_ += yaw_rate_ * dt;
  // No wind-up: the reference leads the measured body by at most max_lead / max_yaw_lead.
  const Eigen::Vector3d off = correctionOffset();
  Eigen::Vector2d lead = (ref_ + off - measured).head<2>();
  if (lead.norm() > config_.max_lead) ref_.head<2>() -= lead * (1.0 - config_.max_lead / lead.norm());
  const double yaw_lead = angles::normalize_angle(yaw_ - measured_yaw);
  if (std::abs(yaw_lead) > config_.max_yaw_lead)
    yaw_ = measured_yaw + std::copysign(config_.max_yaw_lead, yaw_lead);
  const double a = config_.height_time_constant > 0 ? std::min(1.0, dt / config_.height_time_constant) : 1.0;
  ground_z_ += a * (ground_z - ground_z_);

  // Eq. 12 correction, cubic over the swing: position blended, velocity = derivative of the blend.
  Eigen::Vector3d corr_v = Eigen::Vector3d::Zero();
  if (corr_duration_ > 0.0 && corr_t_ < corr_duration_) {
    corr_t_ = std::min(corr_t_ + dt, corr_duration_);
    const double s = corr_t_ / corr_duration_;
    corr_v = (corr_to_ - corr_from_) * (6 * s - 6 * s * s) / corr_duration_;
  }
  const Eigen::Vector3d c = correctionOffset();
  desired_.position = Eigen::Vector3d(ref_.x() + c.x(), ref_.y() + c.y(), ground_z_ + config_.body_height);
  desired_.velocity = v + corr_v;
  const double at = config_.tilt_time_constant > 0 ? std::min(1.0, dt / config_.tilt_time_constant) : 1.0;
  roll_ += at * (std::clamp(roll, -config_.max_tilt, config_.max_tilt) - roll_);
  pitch_ += at * (std::clamp(pitch, -config_.max_tilt, config_.max_tilt) - pitch_);
  desired_.rotation = Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  if (roll_ != 0.0 || pitch_ != 0.0)
    desired_.rotation = desired_.rotation * Eigen::AngleAxisd(pitch_, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                        Eigen::AngleAxisd(roll_, Eigen::Vector3d::UnitX()).toRotationMatrix();
  desired_.angular_velocity = desiredAngularVelocity();
  return desired_;
}

Eigen::Vector3d BodyTrajectory::correctionFromFootholds(const std::vector<Eigen::Vector3d>& optimised,
                                                        const std::vector<Eigen::Vector3d>& preplanned) {
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  const size_t n = std::min(optimised.size(), preplanned.size());
  if (n == 0) return d;
  for (size_t i = 0; i < n; ++i) d += optimised[i] - preplanned[i];
  d /= static_cast<double>(n);
  d.z() = 0.0;
  return d;
}

void BodyTrajectory::addCorrection(const Eigen::Vector3d& delta, double duration) {
  const Eigen::Vector3d now = correctionOffset();
  corr_from_ = now;
  corr_to_ = corr_to_ + delta;
  corr_t_ = 0.0;
  corr_duration_ = std::max(duration, 1e-3);
}

}  // namespace hexapod_control
