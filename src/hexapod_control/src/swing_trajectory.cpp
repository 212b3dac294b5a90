#include "hexapod_control/swing_trajectory.h"

#include <hexapod_description/validation.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hexapod_control {
namespace {
/// Minimum-jerk blend 0 -> 1 over [a, b]: value and derivative with respect to s.
void minJerk(double s, double a, double b, double& y, double& dy) {
  if (s <= a) {
    y = 0.0;
    dy = 0.0;
    return;
  }
  if (s >= b) {
    y = 1.0;
    dy = 0.0;
    return;
  }
  const double w = b - a, x = (s - a) / w;
  y = x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
  dy = 30.0 * x * x * (1.0 - x) * (1.0 - x) / w;
}
constexpr double kNoProfile = -std::numeric_limits<double>::infinity();
}  // namespace

void SwingTrajectory::Config::validate() const {
  using hexapod_description::validation::requireRange;
  using hexapod_description::validation::requireRangeOpenLow;
  requireRange("swing.step_height", step_height, 0.0, 0.4, "m");
  requireRange("swing.search_speed", search_speed, 0.0, 5.0, "m/s");
  requireRange("swing.max_search_depth", max_search_depth, 0.0, 1.0, "m");
  requireRange("swing.terrain_margin", terrain_margin, 0.0, 0.2, "m");
  requireRange("swing.terrain_max_lift", terrain_max_lift, 0.02, 0.5, "m");
  requireRangeOpenLow("swing.terrain_sample_step", terrain_sample_step, 0.0, 0.1, "m");
}

SwingTrajectory::SwingTrajectory(const Config& config) : config_(config) { config_.validate(); }

void SwingTrajectory::start(const Eigen::Vector3d& start, const Eigen::Vector3d& target, double duration) {
  start_ = start;
  target_ = target;
  duration_ = std::max(duration, 1e-3);
  plan_ = TerrainPlan();
  if (height_) planOverTerrain();
}

void SwingTrajectory::retarget(const Eigen::Vector3d& target, double t) {
  target_ = target;
  if (plan_.active && t < replan_until * duration_ && (target - planned_target_).norm() > 0.005) planOverTerrain();
}

void SwingTrajectory::setTerrain(HeightFunction height, double foot_radius) {
  height_ = std::move(height);
  foot_radius_ = foot_radius;
  if (!height_) plan_ = TerrainPlan();
}

double SwingTrajectory::sampled(const std::vector<double>& samples, double u) {
  if (samples.empty()) return kNoProfile;
  const double x = std::clamp(u, 0.0, 1.0) * static_cast<double>(samples.size() - 1);
  const size_t k = static_cast<size_t>(x);
  // the higher neighbour: the profile is piecewise constant between samples (risers are vertical)
  return k + 1 < samples.size() ? std::max(samples[k], samples[k + 1]) : samples[k];
}

void SwingTrajectory::planOverTerrain() {
  planned_target_ = target_;
  plan_ = TerrainPlan();
  plan_.active = true;
  // The profile along the segment start -> target: at each sample the highest known terrain (+ foot radius)
  // within a square of half-size r + 1 cm (with the margin) and within r (touching) around it; unknown cells
  // are ignored.
  const Eigen::Vector2d a = start_.head<2>(), d = (target_ - start_).head<2>();
  const double len = d.norm();
  const Eigen::Vector2d along = len > 1e-9 ? Eigen::Vector2d(d / len) : Eigen::Vector2d(1, 0);
  const Eigen::Vector2d side(-along.y(), along.x());
  const double dil = foot_radius_ + 0.01;
  const int n = std::max(2, static_cast<int>(std::ceil(len / config_.terrain_sample_step)) + 1);
  required_.assign(n, kNoProfile);
  touch_.assign(n, kNoProfile);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d c = a + d * (static_cast<double>(k) / (n - 1));
    for (const double rho : {dil, foot_radius_})
      for (int i = -1; i <= 1; ++i)
        for (int j = -2; j <= 2; ++j) {
          const Eigen::Vector2d q = c + rho * (i * along + 0.5 * j * side);
          const double h = height_(q.x(), q.y());
          if (!std::isfinite(h)) continue;
          if (rho == dil) required_[k] = std::max(required_[k], h + foot_radius_ + config_.terrain_margin);
          else touch_[k] = std::max(touch_[k], h + foot_radius_);
        }
  }
  double top = kNoProfile;
  for (double r : required_) top = std::max(top, r);
  plan_.profile_max = std::isfinite(top) ? top - config_.terrain_margin : kNoProfile;
  const double high_end = std::max(start_.z(), target_.z());
  const double cycloid_apex = 0.5 * (start_.z() + target_.z()) + config_.step_height;
  plan_.apex = std::min(std::max(top, cycloid_apex), high_end + config_.terrain_max_lift);
  plan_.apex = std::max(plan_.apex, high_end);
  // Narrow the windows until the sampled path clears the profile: by the margin away from the end points, and
  // without touching it within the dilation of the start / target (where the foot stands on its own cell).
  const int steps = 8;
  for (int k = 0; k <= steps; ++k) {
    const double f = static_cast<double>(k) / steps;
    plan_.rise_end = 0.5 - 0.2 * f;        // [0, 0.5] ... [0, 0.3]
    plan_.descent_start = 0.5 + 0.2 * f;   // [0.5, 1] ... [0.7, 1]
    plan_.transfer_start = 0.1 + 0.2 * f;  // [0.1, 0.9] ... [0.3, 0.7]: inside the plateau
    plan_.transfer_end = 0.9 - 0.2 * f;
    plan_.clears = true;
    if (!std::isfinite(top)) break;
    const int m = 100;
    for (int j = 1; j < m && plan_.clears; ++j) {
      Eigen::Vector3d p, v;
      evaluateTerrain(static_cast<double>(j) / m, p, v);
      const double u = len > 1e-9 ? std::clamp((p.head<2>() - a).dot(along) / len, 0.0, 1.0) : 0.0;
      const double d0 = u * len, d1 = (1.0 - u) * len;
      if (d0 < 1e-3 || d1 < 1e-3) continue;  // straight up from the start / down onto the target
      const double need = d0 <= dil || d1 <= dil ? sampled(touch_, u) : sampled(required_, u);
      if (p.z() < need - 1e-9) plan_.clears = false;
    }
    if (plan_.clears) break;
  }
}

void SwingTrajectory::evaluateTerrain(double s, Eigen::Vector3d& p, Eigen::Vector3d& v) const {
  double up, dup, down, ddown, h, dh;
  minJerk(s, 0.0, plan_.rise_end, up, dup);
  minJerk(s, plan_.descent_start, 1.0, down, ddown);
  minJerk(s, plan_.transfer_start, plan_.transfer_end, h, dh);
  const Eigen::Vector3d d = target_ - start_;
  p = start_ + Eigen::Vector3d(d.x() * h, d.y() * h, 0.0);
  p.z() = start_.z() + (plan_.apex - start_.z()) * up + (target_.z() - plan_.apex) * down;
  v = Eigen::Vector3d(d.x() * dh, d.y() * dh, (plan_.apex - start_.z()) * dup + (target_.z() - plan_.apex) * ddown);
}

void SwingTrajectory::evaluate(double t, Eigen::Vector3d& p, Eigen::Vector3d& v) const {
  const double two_pi = 2.0 * M_PI;
  if (t >= duration_) {
    // Downward search beyond the swing: keep x, y, go down at search_speed (bounded depth).
    const double depth = std::min(config_.search_speed * (t - duration_), config_.max_search_depth);
    p = target_ - Eigen::Vector3d(0, 0, depth);
    v = Eigen::Vector3d::Zero();
    if (depth < config_.max_search_depth) v.z() = -config_.search_speed;
    return;
  }
  if (plan_.active) {
    evaluateTerrain(std::max(t, 0.0) / duration_, p, v);
    v /= duration_;
    return;
  }
  const double xi = two_pi * std::max(t, 0.0) / duration_;
  const double dxi = two_pi / duration_;
  const Eigen::Vector3d d = target_ - start_;
  p = start_ + d * (xi - std::sin(xi)) / two_pi;
  p.z() += 0.5 * config_.step_height * (1.0 - std::cos(xi));
  v = d * (1.0 - std::cos(xi)) / two_pi * dxi;
  v.z() += 0.5 * config_.step_height * std::sin(xi) * dxi;
}

void SwingImpedance::Config::validate() const {
  for (int k = 0; k < 3; ++k) {
    hexapod_description::validation::requireRange("swing.impedance_kp[" + std::to_string(k) + "]", kp[k], 0.0, 1e5, "N/m");
    hexapod_description::validation::requireRange("swing.impedance_kd[" + std::to_string(k) + "]", kd[k], 0.0, 1e3,
                                                  "N s/m");
  }
}

SwingImpedance::SwingImpedance(const Config& config) : config_(config) { config_.validate(); }

Eigen::Vector3d SwingImpedance::targetInLeg(const Eigen::Matrix3d& R, const Eigen::Vector3d& p_b,
                                            const Eigen::Vector3d& p_hip, const Eigen::Vector3d& p_xi) {
  return R.transpose() * (p_xi - p_b) - p_hip;
}

Eigen::Vector3d SwingImpedance::targetVelocityInLeg(const Eigen::Matrix3d& R, const Eigen::Vector3d& p_b,
                                                    const Eigen::Vector3d& v_b, const Eigen::Vector3d& w_b,
                                                    const Eigen::Vector3d& p_xi, const Eigen::Vector3d& v_xi) {
  // d/dt [R^T (p - p_b)] = R^T (v - v_b) - R^T [w]x (p - p_b)
  return R.transpose() * ((v_xi - v_b) - w_b.cross(p_xi - p_b));
}

Eigen::Vector3d SwingImpedance::force(const Eigen::Vector3d& l_target, const Eigen::Vector3d& l,
                                      const Eigen::Vector3d& ld_target, const Eigen::Vector3d& ld) const {
  return config_.kp.cwiseProduct(l_target - l) + config_.kd.cwiseProduct(ld_target - ld);
}

}  // namespace hexapod_control
