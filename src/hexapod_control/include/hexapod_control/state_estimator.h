// State estimate interface: the controller reads the body state only through this, so a leg-odometry +
// IMU estimator can replace the simulator's ground truth later without touching the controller.
#pragma once

#include "hexapod_control/balance_controller.h"
#include "hexapod_control/types.h"

namespace hexapod_control {

class StateEstimator {
 public:
  virtual ~StateEstimator() = default;
  /// Consumes one measurement at time t [s]; returns the body estimate (base_link, world frame).
  virtual const BodyState& update(const RobotState& measured, double t) = 0;
  virtual const BodyState& estimate() const = 0;
};

/// Passes the measured (ground-truth) pose and twist through.
class GroundTruthEstimator : public StateEstimator {
 public:
  const BodyState& update(const RobotState& m, double /*t*/) override {
    state_.position = m.position;
    state_.rotation = m.orientation.normalized().toRotationMatrix();
    state_.velocity = m.linear_velocity;
    state_.angular_velocity = m.angular_velocity;
    return state_;
  }
  const BodyState& estimate() const override { return state_; }

 private:
  BodyState state_;
};

}  // namespace hexapod_control
