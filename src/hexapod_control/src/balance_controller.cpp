#include "hexapod_control/balance_controller.h"

#include <hexapod_description/validation.h>

#include <cmath>
#include <string>

namespace hexapod_control {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Vector3d logSO3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

void CentroidalBalanceController::Config::validate() const {
  using namespace hexapod_description::validation;
  auto at = [](const char* name, int k) { return std::string("cbc.") + name + "[" + std::to_string(k) + "]"; };
  for (int k = 0; k < 3; ++k) {
    requireRange(at("kp_pos", k), kp_pos[k], 0.0, 1e5);
    requireRange(at("kd_pos", k), kd_pos[k], 0.0, 1e4);
    requireRange(at("kp_att", k), kp_att[k], 0.0, 1e5);
    requireRange(at("kd_att", k), kd_att[k], 0.0, 1e4);
  }
  for (int k = 0; k < 6; ++k) requireRangeOpenLow(at("weights", k), weights[k], 0.0, 1e6);
  requireRangeOpenLow("cbc.delta", delta, 0.0, 10.0);
  requireRangeOpenLow("cbc.mu", mu, 0.0, 2.0);
  requireRangeOpenLow("cbc.fz_max", fz_max, 0.0, 1e4, "N");
  requireNonNegative("cbc.fz_min", fz_min, "N");
  requireOrdered("cbc.fz_min", fz_min, "cbc.fz_max", fz_max);
  requireRangeOpenLow("cbc.gravity", gravity, 0.0, 20.0, "m/s^2");
  requireOneOf("cbc.solver", solver, {"eiquadprog", "nlopt_slsqp"});
}

CentroidalBalanceController::CentroidalBalanceController(const Config& config, double mass,
                                                         const Eigen::Matrix3d& inertia)
    : config_(config), mass_(mass), inertia_(inertia) {
  config_.validate();
  hexapod_description::validation::requirePositive("robot.total_mass", mass, "kg");
  solver_ = makeQpSolver(config_.solver);
}

Vector6d CentroidalBalanceController::desiredWrench(const BodyState& d, const BodyState& e) const {
  // Eq. 16: PD on position and on attitude (log map of R* R^T, a world-frame rotation vector).
  const Eigen::Vector3d acc = config_.kp_pos.cwiseProduct(d.position - e.position) +
                              config_.kd_pos.cwiseProduct(d.velocity - e.velocity);
  const Eigen::Vector3d alpha = config_.kp_att.cwiseProduct(logSO3(d.rotation * e.rotation.transpose())) +
                                config_.kd_att.cwiseProduct(d.angular_velocity - e.angular_velocity);
  Vector6d b;
  b.head<3>() = mass_ * (acc + Eigen::Vector3d(0, 0, config_.gravity));
  b.tail<3>() = e.rotation * inertia_ * e.rotation.transpose() * alpha;
  return b;
}

Eigen::MatrixXd CentroidalBalanceController::wrenchMap(const std::vector<Eigen::Vector3d>& r) {
  Eigen::MatrixXd a(6, 3 * r.size());
  for (size_t i = 0; i < r.size(); ++i) {
    a.block<3, 3>(0, 3 * i).setIdentity();
    a.block<3, 3>(3, 3 * i) = skew(r[i]);
  }
  return a;
}

QpProblem CentroidalBalanceController::buildQp(const Vector6d& b, const std::vector<Eigen::Vector3d>& r) const {
  const Eigen::Index n = 3 * static_cast<Eigen::Index>(r.size());
  const Eigen::MatrixXd a = wrenchMap(r);
  const Eigen::MatrixXd sa = config_.weights.asDiagonal() * a;
  QpProblem qp;
  // (Af - b)^T S (Af - b) + delta |f|^2 = f^T (A^T S A + delta I) f - 2 b^T S A f + const
  qp.H = 2.0 * (a.transpose() * sa + config_.delta * Eigen::MatrixXd::Identity(n, n));
  qp.g = -2.0 * sa.transpose() * b;
  // Per leg: mu fz -+ fx >= 0, mu fz -+ fy >= 0, fz - fz_min >= 0, fz_max - fz >= 0.
  const Eigen::Index m = 6 * static_cast<Eigen::Index>(r.size());
  qp.C.setZero(m, n);
  qp.c0.setZero(m);
  const double mu = config_.mu;
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(r.size()); ++i) {
    const Eigen::Index row = 6 * i, col = 3 * i;
    qp.C(row + 0, col + 0) = -1; qp.C(row + 0, col + 2) = mu;
    qp.C(row + 1, col + 0) = 1;  qp.C(row + 1, col + 2) = mu;
    qp.C(row + 2, col + 1) = -1; qp.C(row + 2, col + 2) = mu;
    qp.C(row + 3, col + 1) = 1;  qp.C(row + 3, col + 2) = mu;
    qp.C(row + 4, col + 2) = 1;  qp.c0(row + 4) = -config_.fz_min;
    qp.C(row + 5, col + 2) = -1; qp.c0(row + 5) = config_.fz_max;
  }
  return qp;
}

bool CentroidalBalanceController::solve(const Vector6d& b, const std::vector<Eigen::Vector3d>& r,
                                        std::vector<Eigen::Vector3d>& forces) {
  forces.assign(r.size(), Eigen::Vector3d::Zero());
  if (r.empty()) return true;
  ++solves_;
  bool ok = b.allFinite();
  for (const auto& ri : r) ok = ok && ri.allFinite();
  if (ok) {
    const QpProblem qp = buildQp(b, r);
    ok = solver_->solve(qp, x_);
  }
  if (ok) {
    for (size_t i = 0; i < r.size(); ++i) forces[i] = x_.segment<3>(3 * static_cast<Eigen::Index>(i));
    return true;
  }
  // Fallback: the weight shared equally, vertical, inside the bounds. Always inside the cone.
  ++failures_;
  const double fz = std::clamp(mass_ * config_.gravity / static_cast<double>(r.size()), config_.fz_min, config_.fz_max);
  for (auto& f : forces) f = Eigen::Vector3d(0, 0, fz);
  return false;
}

}  // namespace hexapod_control
