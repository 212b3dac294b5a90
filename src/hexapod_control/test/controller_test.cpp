// Controller composition without physics: stand-up reaches the nominal stance targets, walking emits one
// foothold request per lift-off with Eq. 3 targets, plans are accepted for the current step only, torques
// stay inside the clamp, damping mode commands kp = 0.
#include "hexapod_control/controller.h"
#include "test_robot.h"

#include <gtest/gtest.h>

using hexapod_control::Controller;
using hexapod_control::RobotState;
using hexapod_control::VelocityCommand;

namespace {
RobotState nominalState(const Controller& c) { return c.nominalStandingState(); }
}  // namespace

TEST(Controller, StandsUpToTheNominalStance) {
  Controller::Config cfg;
  cfg.stand_up_duration = 0.5;
  Controller c(hexapod_control::test::robot(), cfg);
  RobotState s = nominalState(c);
  const Eigen::VectorXd q_nominal = s.q;
  s.q *= 0.5;  // start elsewhere
  auto cmd = c.update(s, VelocityCommand(), 0.0);
  EXPECT_EQ(c.mode(), Controller::Mode::kStandingUp);
  for (int k = 1; k <= 600; ++k) {
    if (k == 400) s.q = q_nominal;  // the robot followed the stand-up trajectory
    cmd = c.update(s, VelocityCommand(), k * 0.001);
  }
  EXPECT_EQ(c.mode(), Controller::Mode::kStanding);
  EXPECT_LT((cmd.position - q_nominal).norm(), 1e-6);
  EXPECT_LE(cmd.effort.cwiseAbs().maxCoeff(), cfg.joints.torque_limit + 1e-12);
  // standing: the six CBC forces carry the weight
  double fz = 0;
  for (const auto& l : c.legs()) fz += l.force.z();
  EXPECT_NEAR(fz, hexapod_control::test::robot().total_mass * 9.81, 1.0);
}

TEST(Controller, WalkingRequestsFootholdsAndAcceptsCurrentPlans) {
  Controller::Config cfg;
  cfg.stand_up_duration = 0.0;
  cfg.body.max_lead = 0.5;  // the measured body is held still here: keep the lead bound out of the way
  Controller c(hexapod_control::test::robot(), cfg);
  std::vector<hexapod_control::FootholdRequestData> reqs;
  c.setFootholdRequestCallback([&](const hexapod_control::FootholdRequestData& r) { reqs.push_back(r); });
  RobotState s = nominalState(c);
  c.update(s, VelocityCommand(), 0.0);
  VelocityCommand v;
  v.vx = 0.2;
  double t = 0.0;
  for (int k = 0; k < 5; ++k) c.update(s, v, t += 0.001);
  ASSERT_EQ(c.mode(), Controller::Mode::kWalking);
  ASSERT_EQ(reqs.size(), 1u);
  EXPECT_EQ(reqs[0].swing_group, 0);
  EXPECT_EQ(reqs[0].legs, hexapod_control::test::robot().tripod_groups[0]);
  for (size_t k = 0; k < 3; ++k) {
    const int i = reqs[0].legs[k];
    const Eigen::Vector3d nominal = s.position + c.nominalFoot(i);
    // Eq. 3 at lift-off with v = 0: nominal + T_sw * v_d (v_d still ramping: between 0 and 0.2)
    EXPECT_GE(reqs[0].preplanned[k].x() - nominal.x(), -1e-9);
    EXPECT_LE(reqs[0].preplanned[k].x() - nominal.x(), cfg.gait.swing_duration * 0.2 + 1e-9);
    EXPECT_NEAR(reqs[0].preplanned[k].y(), nominal.y(), 1e-9);
  }
  std::vector<Eigen::Vector3d> plan = reqs[0].preplanned;
  for (auto& p : plan) p.x() += 0.03;
  EXPECT_FALSE(c.applyPlan(reqs[0].step_id + 1, reqs[0].legs, plan));
  EXPECT_TRUE(c.applyPlan(reqs[0].step_id, reqs[0].legs, plan));
  EXPECT_EQ(c.plannedSteps(), 1u);
  for (int i : reqs[0].legs) {
    EXPECT_TRUE(c.legs()[i].planned_target);
    EXPECT_NEAR(c.legs()[i].target.x(), plan[i / 2].x(), 1e-12);
  }
  // the planned target stays fixed for the swing (Eq. 3 no longer recomputes it)
  const Eigen::Vector3d body_before = c.bodyTarget().position;
  for (int k = 0; k < 100; ++k) c.update(s, v, t += 0.001);
  for (int i : reqs[0].legs) EXPECT_NEAR(c.legs()[i].target.x(), plan[i / 2].x(), 1e-12);
  // Eq. 12 (mean): by the end of the swing the body reference is shifted by the mean offset, 0.03 m, on top of
  // the commanded motion (compared with a second controller that got no plan).
  Controller blind(hexapod_control::test::robot(), cfg);
  double tb = 0.0;
  blind.update(s, VelocityCommand(), 0.0);
  for (int k = 0; k < 105; ++k) blind.update(s, v, tb += 0.001);  // the same walking time as c
  for (int k = 0; k < 300; ++k) {
    c.update(s, v, t += 0.001);
    blind.update(s, v, tb += 0.001);
  }
  EXPECT_NEAR(c.bodyTarget().position.x() - blind.bodyTarget().position.x(), 0.03, 1e-3);
  EXPECT_NEAR(c.bodyTarget().position.y() - blind.bodyTarget().position.y(), 0.0, 1e-9);
  EXPECT_GT(c.bodyTarget().position.x(), body_before.x());
}

TEST(Controller, DampingCommandsNoStiffness) {
  Controller c(hexapod_control::test::robot(), Controller::Config{});
  RobotState s = nominalState(c);
  c.update(s, VelocityCommand(), 0.0);
  c.setDamping(true);
  const auto cmd = c.update(s, VelocityCommand(), 0.001);
  EXPECT_EQ(c.mode(), Controller::Mode::kDamping);
  EXPECT_EQ(cmd.kp.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(cmd.kd.minCoeff(), 0.0);
  EXPECT_EQ(cmd.effort.cwiseAbs().maxCoeff(), 0.0);
}

TEST(Controller, NonFiniteCommandIsZeroedAndLimitsClamp) {
  Controller c(hexapod_control::test::robot(), Controller::Config{});
  RobotState s = nominalState(c);
  VelocityCommand v;
  v.vx = std::numeric_limits<double>::quiet_NaN();
  v.vy = 5.0;
  v.yaw_rate = -9.0;
  c.update(s, v, 0.0);
  EXPECT_EQ(c.clampedCommand().vx, 0.0);
  EXPECT_EQ(c.clampedCommand().vy, c.config().max_vy);
  EXPECT_EQ(c.clampedCommand().yaw_rate, -c.config().max_yaw_rate);
}

TEST(Controller, TeleportRestartsWithAStandUp) {
  Controller::Config cfg;
  cfg.stand_up_duration = 0.2;
  Controller c(hexapod_control::test::robot(), cfg);
  RobotState s = nominalState(c);
  double t = 0.0;
  for (int k = 0; k < 300; ++k) c.update(s, VelocityCommand(), t += 0.001);
  ASSERT_EQ(c.mode(), Controller::Mode::kStanding);
  s.position.x() += 2.0;  // the simulator respawned the robot elsewhere
  c.update(s, VelocityCommand(), t += 0.001);
  EXPECT_EQ(c.mode(), Controller::Mode::kStandingUp);
  EXPECT_EQ(c.restarts(), 1u);
  for (int k = 0; k < 300; ++k) c.update(s, VelocityCommand(), t += 0.001);
  EXPECT_EQ(c.mode(), Controller::Mode::kStanding);
  EXPECT_NEAR(c.bodyTarget().position.x(), 2.0, 1e-6);  // the reference restarted at the new pose
  for (const auto& l : c.legs()) EXPECT_NEAR(l.target.x(), l.foot.x(), 1e-9);
}
