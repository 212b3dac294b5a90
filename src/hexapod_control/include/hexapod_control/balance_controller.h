// Centroidal balance control, CBC (paper Section 5.2, Eq. 16-21).
#pragma once

#include "hexapod_control/qp_solver.h"

#include <Eigen/Dense>

#include <memory>
#include <string>
#include <vector>

namespace hexapod_control {

/// Desired or estimated body state (world frame).
struct BodyState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();         ///< CoM [m]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();         ///< [m/s]
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();     ///< body -> world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero(); ///< world [rad/s]
};

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Eq. 16-19 in the reduced form: the QP runs over the stance legs' forces only (3 mu variables), the
/// swing legs' forces are zero by construction (the paper's selection matrix).
class CentroidalBalanceController {
 public:
  struct Config {
    Eigen::Vector3d kp_pos{100.0, 100.0, 400.0};  ///< K_P,p [1/s^2]
    Eigen::Vector3d kd_pos{20.0, 20.0, 40.0};     ///< K_D,p [1/s]
    Eigen::Vector3d kp_att{400.0, 400.0, 200.0};  ///< K_P,a [1/s^2]
    Eigen::Vector3d kd_att{40.0, 40.0, 30.0};     ///< K_D,a [1/s]
    Vector6d weights = (Vector6d() << 1, 1, 1, 10, 10, 10).finished();  ///< diagonal of S
    double delta = 1e-3;   ///< force regularisation [1/N^2 relative to S]
    double mu = 0.6;       ///< friction coefficient of the linearised (pyramid) cone
    double fz_min = 5.0;   ///< [N]
    double fz_max = 250.0; ///< [N]
    double gravity = 9.81; ///< [m/s^2]
    std::string solver = "eiquadprog";
    void validate() const;
  };

  /// @param mass [kg] whole robot (Eq. 17's m); @param inertia {B}I at the CoM [kg m^2]
  CentroidalBalanceController(const Config& config, double mass, const Eigen::Matrix3d& inertia);

  /// Eq. 16-17: the net wrench b = [m (p''* + g); R I R^T w'*] the stance feet must apply [N; N m].
  Vector6d desiredWrench(const BodyState& desired, const BodyState& estimate) const;

  /// Eq. 18: A = [E ... E; [r_1]x ... [r_n]x], r_i = stance foot - CoM (world).
  static Eigen::MatrixXd wrenchMap(const std::vector<Eigen::Vector3d>& r);

  /// Eq. 19: forces (world, ground on foot) for the stance contact offsets r_i (world, from the CoM).
  /// Returns true when the QP solved; on failure it fills the documented fallback (weight shared
  /// equally as vertical forces clamped to [fz_min, fz_max]) and counts the failure.
  bool solve(const Vector6d& b, const std::vector<Eigen::Vector3d>& r, std::vector<Eigen::Vector3d>& forces);

  /// The QP of Eq. 19 for these inputs (exposed for tests and benchmarks).
  QpProblem buildQp(const Vector6d& b, const std::vector<Eigen::Vector3d>& r) const;

  unsigned failures() const { return failures_; }
  unsigned solves() const { return solves_; }
  const Config& config() const { return config_; }
  double mass() const { return mass_; }

 private:
  Config config_;
  double mass_;
  Eigen::Matrix3d inertia_;
  std::unique_ptr<QpSolver> solver_;
  Eigen::VectorXd x_;
  unsigned failures_ = 0, solves_ = 0;
};

/// log: SO(3) -> R^3 (rotation vector).
Eigen::Vector3d logSO3(const Eigen::Matrix3d& R);
Eigen::Matrix3d skew(const Eigen::Vector3d& v);

}  // namespace hexapod_control
