// Eq. 3 on hand-computed cases, heights from a height function vs the stance plane, Eq. 12 mean.
#include "hexapod_control/body_trajectory.h"
#include "hexapod_control/foothold_preplanner.h"

#include <gtest/gtest.h>

#include <cmath>

using hexapod_control::BodyTrajectory;
using hexapod_control::FootholdPreplanner;
using Eigen::Vector3d;

TEST(FootholdPreplanner, Eq3HandComputedStraight) {
  FootholdPreplanner pp(FootholdPreplanner::Config{});
  // p_b = (1, 2, 0.25), yaw 0, p_nom = (0.3, -0.2, -0.23), v = (0.1, 0, 0), v_d = (0.2, 0, 0),
  // T_st = T_sw = 0.4, t_sw = 0.1: p = (1.3, 1.8) + 0.2 * (0.1, 0) + 0.3 * (0.2, 0) = (1.38, 1.8)
  const Vector3d p = pp.preplan(Vector3d(1, 2, 0.25), Eigen::Matrix3d::Identity(), Vector3d(0.3, -0.2, -0.23),
                                Vector3d(0.1, 0, 0), Vector3d::Zero(), Vector3d(0.2, 0, 0), Vector3d::Zero(), 0.4,
                                0.4, 0.1);
  EXPECT_NEAR(p.x(), 1.38, 1e-12);
  EXPECT_NEAR(p.y(), 1.8, 1e-12);
}

TEST(FootholdPreplanner, Eq3HandComputedRotatedBodyAndYawRate) {
  FootholdPreplanner pp(FootholdPreplanner::Config{});
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()).toRotationMatrix();
  // R p_nom = (0, 0.3, z). Yaw rate w = 1 rad/s about z: w x r = (-0.3, 0, 0) for both v and v_d.
  // T_st = 0.3, T_sw = 0.3, t_sw = 0: shift = 0.15 (-0.3, 0) + 0.3 (-0.3, 0) = (-0.135, 0).
  const Vector3d p = pp.preplan(Vector3d(0, 0, 0.25), R, Vector3d(0.3, 0, -0.23), Vector3d::Zero(),
                                Vector3d(0, 0, 1), Vector3d::Zero(), Vector3d(0, 0, 1), 0.3, 0.3, 0.0);
  EXPECT_NEAR(p.x(), -0.135, 1e-12);
  EXPECT_NEAR(p.y(), 0.3, 1e-12);
}

TEST(FootholdPreplanner, StepLengthIsClamped) {
  FootholdPreplanner::Config c;
  c.max_step = 0.1;
  FootholdPreplanner pp(c);
  const Vector3d p = pp.preplan(Vector3d::Zero(), Eigen::Matrix3d::Identity(), Vector3d::Zero(), Vector3d(5, 0, 0),
                                Vector3d::Zero(), Vector3d(5, 0, 0), Vector3d::Zero(), 0.3, 0.3, 0.0);
  EXPECT_NEAR(p.x(), 0.1, 1e-12);
}

TEST(FootholdPreplanner, HeightFromMapElseStancePlane) {
  const Vector3d plane(0.05, 0.1, 0.0);  // z = 0.05 + 0.1 x
  auto map = [](double x, double) { return x > 1.0 ? 0.12 : std::numeric_limits<double>::quiet_NaN(); };
  EXPECT_NEAR(FootholdPreplanner::withHeight(Vector3d(2, 0, 0), map, 0.02, plane).z(), 0.14, 1e-12);
  EXPECT_NEAR(FootholdPreplanner::withHeight(Vector3d(0.5, 0, 0), map, 0.02, plane).z(), 0.1, 1e-12);
  EXPECT_NEAR(FootholdPreplanner::withHeight(Vector3d(0.5, 0, 0), nullptr, 0.02, plane).z(), 0.1, 1e-12);
}

TEST(FootholdPreplanner, PlaneFitRecoversAKnownPlane) {
  std::vector<Vector3d> pts;
  for (double x : {-0.3, 0.0, 0.3})
    for (double y : {-0.2, 0.2}) pts.emplace_back(x, y, 0.02 + 0.1 * x - 0.05 * y);
  const Vector3d p = FootholdPreplanner::fitPlane(pts);
  EXPECT_NEAR(p[0], 0.02, 1e-12);
  EXPECT_NEAR(p[1], 0.1, 1e-12);
  EXPECT_NEAR(p[2], -0.05, 1e-12);
}

TEST(BodyTrajectory, Eq12UsesTheMeanAndBlendsWithACubic) {
  const std::vector<Vector3d> opt{{0.1, 0, 0.1}, {0.04, 0.03, 0}, {0.01, 0, 0}},
      pre{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  const Vector3d d = BodyTrajectory::correctionFromFootholds(opt, pre);
  EXPECT_NEAR(d.x(), 0.05, 1e-12);  // mean, not the sum 0.15
  EXPECT_NEAR(d.y(), 0.01, 1e-12);
  EXPECT_NEAR(d.z(), 0.0, 1e-12);   // the height is handled by the stance height filter

  BodyTrajectory bt(BodyTrajectory::Config{});
  bt.reset(Vector3d::Zero(), 0.0, 0.0);
  bt.addCorrection(d, 0.4);
  hexapod_control::VelocityCommand zero;
  double vmax = 0;
  for (int k = 0; k < 200; ++k) {
    const auto s = bt.update(0.001, zero, bt.desired().position, 0.0, 0.0);
    vmax = std::max(vmax, s.velocity.x());
  }
  // at t = T/2 the cubic is at half the offset; peak velocity 1.5 |d| / T
  EXPECT_NEAR(bt.correctionOffset().x(), 0.025, 1e-9);
  EXPECT_NEAR(vmax, 1.5 * 0.05 / 0.4, 2e-3);
  for (int k = 0; k < 300; ++k) bt.update(0.001, zero, bt.desired().position, 0.0, 0.0);
  EXPECT_NEAR(bt.desired().position.x(), 0.05, 1e-9);
  EXPECT_NEAR(bt.desired().velocity.x(), 0.0, 1e-9);
}

TEST(BodyTrajectory, IntegratesTheCommandInTheHeadingFrame) {
  BodyTrajectory::Config c;
  c.max_accel = 10;
  c.max_yaw_accel = 10;
  c.max_lead = 0.9;
  BodyTrajectory bt(c);
  bt.reset(Vector3d::Zero(), M_PI / 2, 0.0);
  hexapod_control::VelocityCommand cmd;
  cmd.vx = 0.2;
  for (int k = 0; k < 1000; ++k) bt.update(0.001, cmd, Vector3d::Zero(), M_PI / 2, 0.0);
  EXPECT_NEAR(bt.desired().position.y(), 0.2 - 0.2 * 0.2 / (2 * 10.0), 2e-4);  // minus the ramp lag v^2 / 2a
  EXPECT_NEAR(bt.desired().position.x(), 0.0, 1e-9);
  EXPECT_NEAR(bt.desired().position.z(), 0.25, 1e-12);
}
