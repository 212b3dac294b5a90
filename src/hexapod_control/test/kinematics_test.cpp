// Leg kinematics against independent truth: URDF-chain FK vs a hand-derived planar formula, FK/IK round
// trips over the joint ranges, the Jacobian against central finite differences, DLS near singularity.
#include "hexapod_control/leg_kinematics.h"
#include "test_robot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using hexapod_control::LegKinematics;
using hexapod_control::test::robot;

namespace {
/// Calls f(k, q) for `per_leg` joint configurations q of every leg, drawn uniformly within the leg's URDF
/// limits from a generator seeded with `seed`.
template <typename F>
void forRandomAngles(unsigned seed, int per_leg, F&& f) {
  std::mt19937 rng(seed);
  for (const auto& leg : robot().legs) {
    const LegKinematics k(leg);
    for (int n = 0; n < per_leg; ++n) {
      Eigen::Vector3d q;
      for (int j = 0; j < 3; ++j) q[j] = std::uniform_real_distribution<double>(k.lower()[j], k.upper()[j])(rng);
      f(k, q);
    }
  }
}
}  // namespace

TEST(LegKinematics, ReadsLengthsFromUrdf) {
  ASSERT_EQ(robot().numLegs(), 6);
  for (const auto& leg : robot().legs) {
    LegKinematics k(leg);
    EXPECT_NEAR(k.coxaLength(), 0.06, 1e-12);
    EXPECT_NEAR(k.thighLength(), 0.15, 1e-12);
    EXPECT_NEAR(k.shankLength(), 0.25, 1e-12);
  }
}

TEST(LegKinematics, ForwardMatchesHandDerivedPlanarFormula) {
  // Independent derivation from generate_urdf.py: yaw about z by (mount + q0), pitch axes -y (positive lifts).
  forRandomAngles(1, 200, [](const LegKinematics& k, const Eigen::Vector3d& q) {
    const double r = 0.06 + 0.15 * std::cos(q[1]) + 0.25 * std::cos(q[1] + q[2]);
    const double z = 0.15 * std::sin(q[1]) + 0.25 * std::sin(q[1] + q[2]);
    const double yaw = k.mountYaw() + q[0];
    const Eigen::Vector3d expect(r * std::cos(yaw), r * std::sin(yaw), z);
    EXPECT_LT((k.forward(q) - expect).norm(), 1e-12);
  });
}

TEST(LegKinematics, KneeUpAtNominalStance) {
  for (const auto& leg : robot().legs) {
    LegKinematics k(leg);
    const double yaw = k.mountYaw();
    Eigen::Vector3d q;
    ASSERT_TRUE(k.inverse(Eigen::Vector3d(0.24 * std::cos(yaw), 0.24 * std::sin(yaw), -0.23), q));
    EXPECT_LT(q[2], 0.0);  // knee up: negative shank angle (URDF convention)
    EXPECT_NEAR(q[0], 0.0, 1e-12);
    const Eigen::Vector3d knee_rel(0.15 * std::cos(q[1]), 0, 0.15 * std::sin(q[1]));
    EXPECT_GT(knee_rel.z(), -0.23);  // knee above the foot
  }
}

TEST(LegKinematics, IkRoundTripOverJointRanges) {
  int tested = 0;
  forRandomAngles(2, 2000, [&](const LegKinematics& k, const Eigen::Vector3d& q) {
    const Eigen::Vector3d p = k.forward(q);
    // A foot behind the hip yaw axis (possible with the thigh down and the knee folded) is the same
    // point as a yaw + pi configuration outside the hip range: the IK reports the in-front solution.
    const double radial = 0.06 + 0.15 * std::cos(q[1]) + 0.25 * std::cos(q[1] + q[2]);
    if (radial < 1e-3) return;
    Eigen::Vector3d qi;
    ASSERT_TRUE(k.inverse(p, qi)) << "q = " << q.transpose();
    EXPECT_LT((k.forward(qi) - p).norm(), 1e-9) << "q = " << q.transpose();
    // Inside the knee-up branch and the joint ranges the solution is unique.
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(std::remainder(qi[j] - q[j], 2 * M_PI), 0.0, 1e-6) << "q = " << q.transpose();
    EXPECT_TRUE(k.reachable(p, -1e-9));
    ++tested;
  });
  EXPECT_GT(tested, 10000);
}

TEST(LegKinematics, UnreachablePointsAreReported) {
  LegKinematics k(robot().legs[0]);
  const double yaw = k.mountYaw();
  EXPECT_FALSE(k.reachable(Eigen::Vector3d(0.6 * std::cos(yaw), 0.6 * std::sin(yaw), 0.0)));
  // reachable in the annulus but the hip yaw would exceed its limit (behind the mounting direction)
  EXPECT_FALSE(k.reachable(Eigen::Vector3d(0.24 * std::cos(yaw + 1.2), 0.24 * std::sin(yaw + 1.2), -0.23)));
  EXPECT_TRUE(k.reachable(Eigen::Vector3d(0.24 * std::cos(yaw), 0.24 * std::sin(yaw), -0.23)));
}

TEST(LegKinematics, JacobianMatchesFiniteDifferences) {
  forRandomAngles(3, 100, [](const LegKinematics& k, const Eigen::Vector3d& q) {
    const Eigen::Matrix3d j = k.jacobian(q);
    const double h = 1e-6;
    for (int c = 0; c < 3; ++c) {
      Eigen::Vector3d dq = Eigen::Vector3d::Zero();
      dq[c] = h;
      const Eigen::Vector3d fd = (k.forward(q + dq) - k.forward(q - dq)) / (2 * h);
      EXPECT_LT((j.col(c) - fd).norm(), 1e-8);
    }
  });
}

TEST(LegKinematics, DampedLeastSquaresIsBoundedAtFullExtension) {
  LegKinematics k(robot().legs[1]);
  const Eigen::Vector3d q(0.0, -0.3, -0.1001);  // nearly straight knee
  const Eigen::Vector3d v(0.0, 0.0, -0.5);
  const Eigen::Vector3d plain = k.jacobian(q).inverse() * v;
  const Eigen::Vector3d dls = k.dlsVelocity(q, v, 0.02);
  EXPECT_LT(dls.norm(), plain.norm());
  EXPECT_LT(dls.norm(), 25.0);
  // Far from singularity DLS ~ the exact inverse.
  const Eigen::Vector3d q2(0.1, 0.3, -1.5);
  const Eigen::Vector3d exact = k.jacobian(q2).inverse() * v;
  EXPECT_LT((k.dlsVelocity(q2, v, 0.002) - exact).norm(), 1e-2 * exact.norm());
}
