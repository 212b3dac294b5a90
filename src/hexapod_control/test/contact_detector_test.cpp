// ContactDetector: the force estimate -J^-T tau against the force that made the torques, the thresholds with
// hysteresis and debounce, the low-pass time constant, and a horizontal (riser) push that is no contact.
#include "hexapod_control/contact_detector.h"
#include "test_robot.h"

#include <gtest/gtest.h>
#include <hexapod_description/validation.h>

#include <random>

using hexapod_control::ContactDetector;
using hexapod_control::LegKinematics;

namespace {
std::vector<LegKinematics> legs() {
  std::vector<LegKinematics> k;
  for (const auto& l : hexapod_control::test::robot().legs) k.emplace_back(l);
  return k;
}
/// Joint angles of every leg in its nominal stance (foot 0.24 m out, 0.23 m below the hip).
Eigen::VectorXd stanceAngles(const std::vector<LegKinematics>& k) {
  Eigen::VectorXd q(3 * k.size());
  for (size_t i = 0; i < k.size(); ++i) {
    Eigen::Vector3d qi;
    const double y = k[i].mountYaw();
    k[i].inverse(Eigen::Vector3d(0.24 * std::cos(y), 0.24 * std::sin(y), -0.23), qi);
    q.segment<3>(3 * i) = qi;
  }
  return q;
}
/// Joint torques of every leg for a ground reaction force `grf` (leg frame) on each foot: tau = J^T (-grf).
Eigen::VectorXd torquesFor(const std::vector<LegKinematics>& k, const Eigen::VectorXd& q, const Eigen::Vector3d& grf) {
  Eigen::VectorXd tau(q.size());
  for (size_t i = 0; i < k.size(); ++i)
    tau.segment<3>(3 * i) = k[i].jacobian(q.segment<3>(3 * i)).transpose() * (-grf);
  return tau;
}
}  // namespace

TEST(ContactDetector, ForceFromTorquesMatchesTheForceThatMadeThem) {
  const auto k = legs();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < 500; ++n) {
    const auto& leg = k[n % k.size()];
    // a reachable foot position (not stretched: the damping is negligible there)
    Eigen::Vector3d q;
    const double y = leg.mountYaw() + 0.3 * u(rng);
    ASSERT_TRUE(leg.inverse(Eigen::Vector3d((0.2 + 0.06 * u(rng)) * std::cos(y), (0.2 + 0.06 * u(rng)) * std::sin(y),
                                            -0.2 + 0.05 * u(rng)), q));
    const Eigen::Vector3d grf(30 * u(rng), 30 * u(rng), 80 * u(rng));
    const Eigen::Vector3d tau = leg.jacobian(q).transpose() * (-grf);
    EXPECT_LT((ContactDetector::footForce(leg, q, tau) - grf).norm(), 1e-2 * (1.0 + grf.norm())) << n;
  }
}

TEST(ContactDetector, HysteresisDebounceAndFilter) {
  const auto k = legs();
  const Eigen::VectorXd q = stanceAngles(k);
  ContactDetector::Config cfg;  // on 20 N, off 10 N, 4 ms filter, 20 ms debounce
  ContactDetector d(cfg, static_cast<int>(k.size()));
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  const double dt = 0.001;
  d.update(k, q, torquesFor(k, q, Eigen::Vector3d(0, 0, 0)), R, dt);
  EXPECT_FALSE(d.contact(0));
  // a step to 50 N: the filtered force crosses 20 N after tau ln(50/30) = 2.0 ms
  int ticks = 0;
  while (!d.contact(0) && ticks < 100) {
    d.update(k, q, torquesFor(k, q, Eigen::Vector3d(0, 0, 50)), R, dt);
    ++ticks;
  }
  EXPECT_GE(ticks, 2);
  EXPECT_LE(ticks, 3);
  for (int n = 0; n < 50; ++n) d.update(k, q, torquesFor(k, q, Eigen::Vector3d(0, 0, 50)), R, dt);
  EXPECT_NEAR(d.force(0).z(), 50.0, 0.1);
  // 15 N sits between the thresholds: contact stays
  for (int n = 0; n < 100; ++n) d.update(k, q, torquesFor(k, q, Eigen::Vector3d(0, 0, 15)), R, dt);
  EXPECT_TRUE(d.contact(0));
  // 0 N: lost only after the 20 ms debounce
  for (int n = 0; n < 15; ++n) d.update(k, q, torquesFor(k, q, Eigen::Vector3d(0, 0, 0)), R, dt);
  EXPECT_TRUE(d.contact(0));
  for (int n = 0; n < 30; ++n) d.update(k, q, torquesFor(k, q, Eigen::Vector3d(0, 0, 0)), R, dt);
  EXPECT_FALSE(d.contact(0));
}

TEST(ContactDetector, HorizontalPushIsNoContactAndTiltCounts) {
  const auto k = legs();
  const Eigen::VectorXd q = stanceAngles(k);
  ContactDetector d(ContactDetector::Config{}, static_cast<int>(k.size()));
  // a riser face pushing the foot back with 60 N: no vertical force
  for (int n = 0; n < 50; ++n) d.update(k, q, torquesFor(k, q, Eigen::Vector3d(-60, 0, 0)), Eigen::Matrix3d::Identity(), 0.001);
  for (size_t i = 0; i < k.size(); ++i) EXPECT_FALSE(d.contact(static_cast<int>(i)));
  // the same leg-frame force with the body pitched 90 degrees (leg x axis pointing down) is vertical in the world
  const Eigen::Matrix3d pitched = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (int n = 0; n < 50; ++n) d.update(k, q, torquesFor(k, q, Eigen::Vector3d(-60, 0, 0)), pitched, 0.001);
  EXPECT_TRUE(d.contact(0));
  EXPECT_NEAR(d.force(0).z(), 60.0, 0.5);
}

TEST(ContactDetector, RejectsBadConfigAndSkipsNonFiniteTorques) {
  ContactDetector::Config c;
  c.force_off = 30.0;  // above force_on
  EXPECT_THROW(c.validate(), hexapod_description::ParameterError);
  const auto k = legs();
  const Eigen::VectorXd q = stanceAngles(k);
  ContactDetector d(ContactDetector::Config{}, static_cast<int>(k.size()));
  for (int n = 0; n < 20; ++n) d.update(k, q, torquesFor(k, q, Eigen::Vector3d(0, 0, 50)), Eigen::Matrix3d::Identity(), 0.001);
  Eigen::VectorXd bad = torquesFor(k, q, Eigen::Vector3d(0, 0, 50));
  bad[1] = std::numeric_limits<double>::quiet_NaN();
  d.update(k, q, bad, Eigen::Matrix3d::Identity(), 0.001);
  EXPECT_TRUE(d.force(0).allFinite());
  EXPECT_TRUE(d.contact(0));
}
