// Eq. 13 cycloid: boundary values, zero velocity at lift-off and touchdown, apex height, velocity = the
// finite-difference derivative, retargeting, downward search; Eq. 14-15 impedance.
#include "hexapod_control/swing_trajectory.h"

#include <gtest/gtest.h>

using hexapod_control::SwingImpedance;
using hexapod_control::SwingTrajectory;
using Eigen::Vector3d;

TEST(SwingTrajectory, BoundaryValuesAndVelocities) {
  SwingTrajectory::Config c;
  c.step_height = 0.12;
  SwingTrajectory s(c);
  const Vector3d a(0.1, -0.2, 0.02), b(0.3, -0.1, 0.14);
  s.start(a, b, 0.4);
  Vector3d p, v;
  s.evaluate(0.0, p, v);
  EXPECT_LT((p - a).norm(), 1e-12);
  EXPECT_LT(v.norm(), 1e-12);
  s.evaluate(0.4 - 1e-12, p, v);
  EXPECT_LT((p - b).norm(), 1e-9);
  EXPECT_LT(v.norm(), 1e-8);
  // mid swing: half way horizontally, z = mean + h_z
  s.evaluate(0.2, p, v);
  EXPECT_NEAR(p.x(), 0.2, 1e-12);
  EXPECT_NEAR(p.z(), 0.08 + 0.12, 1e-12);
  // velocity equals the numerical derivative
  for (double t : {0.05, 0.13, 0.27, 0.36}) {
    Vector3d p1, p2, v1;
    s.evaluate(t - 1e-6, p1, v1);
    s.evaluate(t + 1e-6, p2, v1);
    s.evaluate(t, p, v);
    EXPECT_LT((v - (p2 - p1) / 2e-6).norm(), 1e-6);
  }
}

TEST(SwingTrajectory, RetargetKeepsStartAndMovesTheEnd) {
  SwingTrajectory s(SwingTrajectory::Config{});
  s.start(Vector3d::Zero(), Vector3d(0.2, 0, 0), 0.3);
  Vector3d p0, v0, p1, v1;
  s.evaluate(0.05, p0, v0);
  s.retarget(Vector3d(0.25, 0.02, 0));
  s.evaluate(0.05, p1, v1);
  // the change is weighted by (xi - sin xi)/2pi, small early in the swing
  const double xi = 2 * M_PI * 0.05 / 0.3;
  EXPECT_NEAR((p1 - p0).x(), 0.05 * (xi - std::sin(xi)) / (2 * M_PI), 1e-12);
  s.evaluate(0.3 - 1e-12, p1, v1);
  EXPECT_LT((p1 - Vector3d(0.25, 0.02, 0)).norm(), 1e-9);
}

TEST(SwingTrajectory, SearchesDownwardAfterTheSwing) {
  SwingTrajectory::Config c;
  c.search_speed = 1.5;
  c.max_search_depth = 0.2;
  SwingTrajectory s(c);
  s.start(Vector3d::Zero(), Vector3d(0.2, 0, 0), 0.3);
  Vector3d p, v;
  s.evaluate(0.4, p, v);
  EXPECT_NEAR(p.z(), -0.15, 1e-12);
  EXPECT_NEAR(v.z(), -1.5, 1e-12);
  EXPECT_NEAR(p.x(), 0.2, 1e-12);
  s.evaluate(1.0, p, v);
  EXPECT_NEAR(p.z(), -0.2, 1e-12);
  EXPECT_NEAR(v.norm(), 0.0, 1e-12);
}

TEST(SwingImpedance, Eq14And15) {
  SwingImpedance::Config c;
  c.kp = Vector3d(100, 200, 300);
  c.kd = Vector3d(1, 2, 3);
  SwingImpedance imp(c);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()).toRotationMatrix();
  // foot 0.3 m along world y from the body = 0.3 m along body x; hip at (0.2, 0, 0) in the body
  const Vector3d l = SwingImpedance::targetInLeg(R, Vector3d(1, 1, 0), Vector3d(0.2, 0, 0), Vector3d(1, 1.3, -0.2));
  EXPECT_LT((l - Vector3d(0.1, 0, -0.2)).norm(), 1e-12);
  const Vector3d f = imp.force(Vector3d(0.1, 0, 0), Vector3d(0, 0.01, 0), Vector3d(0, 0, 1), Vector3d::Zero());
  EXPECT_LT((f - Vector3d(10, -2, 3)).norm(), 1e-12);
  // velocity of a world-fixed target seen from a body moving at v: -R^T v
  const Vector3d ld = SwingImpedance::targetVelocityInLeg(R, Vector3d::Zero(), Vector3d(0.1, 0, 0), Vector3d::Zero(),
                                                          Vector3d(1, 0, 0), Vector3d::Zero());
  EXPECT_LT((ld - Vector3d(0, 0.1, 0)).norm(), 1e-12);
}
