#include "hexapod_control/contact_detector.h"

#include <hexapod_description/validation.h>

#include <cmath>

namespace hexapod_control {

void ContactDetector::Config::validate() const {
  namespace v = hexapod_description::validation;
  v::requireRange("contact.force_on", force_on, 0.0, 1e4, "N");
  v::requireRange("contact.force_off", force_off, 0.0, force_on, "N");
  v::requireRange("contact.filter_time_constant", filter_time_constant, 0.0, 1.0, "s");
  v::requireRange("contact.debounce", debounce, 0.0, 1.0, "s");
}

ContactDetector::ContactDetector(const Config& config, int num_legs) : config_(config) {
  config_.validate();
  contact_.assign(num_legs, false);
  below_time_.assign(num_legs, 0.0);
  force_.assign(num_legs, Eigen::Vector3d::Zero());
}

void ContactDetector::reset() {
  std::fill(contact_.begin(), contact_.end(), false);
  std::fill(below_time_.begin(), below_time_.end(), 0.0);
  std::fill(force_.begin(), force_.end(), Eigen::Vector3d::Zero());
  first_ = true;
}

Eigen::Vector3d ContactDetector::footForce(const LegKinematics& leg, const Eigen::Vector3d& q,
                                           const Eigen::Vector3d& tau) {
  // tau = J^T f_applied  =>  f_applied = J^-T tau; the ground reaction is its opposite. Damped least squares
  // keeps the estimate bounded when the leg is stretched (J singular).
  const Eigen::Matrix3d J = leg.jacobian(q);
  const Eigen::Matrix3d JJt = J * J.transpose();
  constexpr double kLambda2 = 1e-6;  // (1 mm)^2: a bias below 0.1 % of the force in the workspace
  const Eigen::Vector3d f_applied = (JJt + kLambda2 * Eigen::Matrix3d::Identity()).ldlt().solve(J * tau);
  return -f_applied;
}

void ContactDetector::update(const std::vector<LegKinematics>& legs, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& tau, const Eigen::Matrix3d& rotation, double dt) {
  const int n = static_cast<int>(contact_.size());
  if (q.size() < 3 * n || tau.size() < 3 * n) return;
  const double a = first_ || config_.filter_time_constant <= 0.0
                       ? 1.0
                       : 1.0 - std::exp(-std::max(dt, 0.0) / config_.filter_time_constant);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d qi = q.segment<3>(3 * i), ti = tau.segment<3>(3 * i);
    if (!qi.allFinite() || !ti.allFinite()) continue;
    const Eigen::Vector3d f = rotation * footForce(legs[i], qi, ti);
    force_[i] += a * (f - force_[i]);
    const double fz = force_[i].z();
    if (fz >= config_.force_on) {
      contact_[i] = true;
      below_time_[i] = 0.0;
    } else if (fz < config_.force_off) {
      below_time_[i] += dt;
      if (below_time_[i] >= config_.debounce || first_) contact_[i] = false;
    } else {
      below_time_[i] = 0.0;
    }
  }
  first_ = false;
}

}  // namespace hexapod_control
