#include "hexapod_control/swing_trajectory.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hexapod_control {
namespace {
[[noreturn]] void bad(const char* cls, const std::string& name, double value, const std::string& range) {
  std::ostringstream s;
  s << cls << "::Config: " << name << " = " << value << " out of range " << range;
  throw std::invalid_argument(s.str());
}
}  // namespace

void SwingTrajectory::Config::validate() const {
  if (!(step_height >= 0.0 && step_height <= 0.4)) bad("SwingTrajectory", "step_height", step_height, "[0, 0.4] m");
  if (!(search_speed >= 0.0 && search_speed <= 5.0)) bad("SwingTrajectory", "search_speed", search_speed, "[0, 5] m/s");
  if (!(max_search_depth >= 0.0 && max_search_depth <= 1.0))
    bad("SwingTrajectory", "max_search_depth", max_search_depth, "[0, 1] m");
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
    if (!(kp[k] >= 0.0 && kp[k] <= 1e5)) bad("SwingImpedance", "kp[" + std::to_string(k) + "]", kp[k], "[0, 1e5] N/m");
    if (!(kd[k] >= 0.0 && kd[k] <= 1e3)) bad("SwingImpedance", "kd[" + std::to_string(k) + "]", kd[k], "[0, 1e3] N s/m");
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
