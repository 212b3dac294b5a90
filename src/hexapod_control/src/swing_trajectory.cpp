#include "hexapod_control/swing_trajectory.h"

#include <hexapod_description/validation.h>

#include <algorithm>
#include <cmath>

namespace hexapod_control {

void SwingTrajectory::Config::validate() const {
  using hexapod_description::validation::requireRange;
  requireRange("swing.step_height", step_height, 0.0, 0.4, "m");
  requireRange("swing.search_speed", search_speed, 0.0, 5.0, "m/s");
  requireRange("swing.max_search_depth", max_search_depth, 0.0, 1.0, "m");
}

SwingTrajectory::SwingTrajectory(const Config& config) : config_(config) { config_.validate(); }

void SwingTrajectory::start(const Eigen::Vector3d& start, const Eigen::Vector3d& target, double duration) {
  start_ = start;
  target_ = target;
  duration_ = std::max(duration, 1e-3);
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
