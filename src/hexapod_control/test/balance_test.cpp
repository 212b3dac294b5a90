// CBC (Eq. 16-21): wrench demand met when feasible, every force in its cone and bounds, eiquadprog vs
// NLopt SLSQP (an independent solver) on the same QP, Eq. 16 signs, the fallback.
#include "hexapod_control/balance_controller.h"
#include "test_robot.h"

#include <gtest/gtest.h>

#include <random>

using hexapod_control::BodyState;
using hexapod_control::CentroidalBalanceController;
using hexapod_control::Vector6d;
using Eigen::Vector3d;

namespace {

std::vector<Vector3d> feet(const std::vector<int>& legs, double height = 0.23) {
  std::vector<Vector3d> r;
  for (int i : legs) {
    const auto& leg = hexapod_control::test::robot().legs[i];
    const double yaw = std::atan2(leg.joints[0].origin.linear()(1, 0), leg.joints[0].origin.linear()(0, 0));
    r.push_back(leg.hip_position + 0.24 * Vector3d(std::cos(yaw), std::sin(yaw), 0) - Vector3d(0, 0, height));
  }
  return r;
}

void expectInsideConeAndBounds(const std::vector<Vector3d>& f, const CentroidalBalanceController::Config& c) {
  for (const auto& fi : f) {
    EXPECT_GE(fi.z(), c.fz_min - 1e-7);
    EXPECT_LE(fi.z(), c.fz_max + 1e-7);
    EXPECT_LE(std::abs(fi.x()), c.mu * fi.z() + 1e-7);
    EXPECT_LE(std::abs(fi.y()), c.mu * fi.z() + 1e-7);
  }
}

Vector6d netWrench(const std::vector<Vector3d>& r, const std::vector<Vector3d>& f) {
  Vector6d w = Vector6d::Zero();
  for (size_t i = 0; i < r.size(); ++i) {
    w.head<3>() += f[i];
    w.tail<3>() += r[i].cross(f[i]);
  }
  return w;
}

}  // namespace

TEST(Cbc, StandingSixLegsMeetsWeightAndZeroMoment) {
  CentroidalBalanceController::Config c;
  const double m = hexapod_control::test::robot().total_mass;
  CentroidalBalanceController cbc(c, m, hexapod_control::test::robot().base_inertia);
  BodyState s;
  const Vector6d b = cbc.desiredWrench(s, s);  // at the target: b = [0 0 m g 0 0 0]
  EXPECT_NEAR(b[2], m * 9.81, 1e-9);
  EXPECT_NEAR(b.head<2>().norm() + b.tail<3>().norm(), 0.0, 1e-12);
  const auto r = feet({0, 1, 2, 3, 4, 5});
  std::vector<Vector3d> f;
  ASSERT_TRUE(cbc.solve(b, r, f));
  // delta regularisation costs a tiny residual: relative 1e-3 at most
  EXPECT_LT((netWrench(r, f) - b).norm(), 1e-3 * b.norm());
  expectInsideConeAndBounds(f, c);
}

TEST(Cbc, TripodMeetsFeasibleDemandsAndMatchesSlsqp) {
  CentroidalBalanceController::Config c;
  const auto& robot = hexapod_control::test::robot();
  CentroidalBalanceController eq(c, robot.total_mass, robot.base_inertia);
  auto slsqp = hexapod_control::makeNloptSlsqpSolver(1e-12, 5000);
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  int active = 0, compared = 0;
  for (int k = 0; k < 300; ++k) {
    const auto r = feet(robot.tripod_groups[k % 2 ? 1 : 0], 0.2 + 0.05 * (k % 3));
    BodyState d, e;
    e.position = Vector3d(0.02 * n01(rng), 0.02 * n01(rng), 0.02 * n01(rng));
    e.velocity = Vector3d(0.1 * n01(rng), 0.1 * n01(rng), 0.05 * n01(rng));
    e.rotation = Eigen::AngleAxisd(0.03 * n01(rng), Vector3d::UnitX()).toRotationMatrix() *
                 Eigen::AngleAxisd(0.03 * n01(rng), Vector3d::UnitY()).toRotationMatrix();
    e.angular_velocity = Vector3d(0.2 * n01(rng), 0.2 * n01(rng), 0.2 * n01(rng));
    const Vector6d b = eq.desiredWrench(d, e);
    std::vector<Vector3d> f;
    ASSERT_TRUE(eq.solve(b, r, f));
    expectInsideConeAndBounds(f, c);
    const auto qp = eq.buildQp(b, r);
    Eigen::VectorXd x_eq(9);
    for (int i = 0; i < 3; ++i) x_eq.segment<3>(3 * i) = f[i];
    const bool any_active = (qp.C * x_eq + qp.c0).minCoeff() < 1e-6;
    active += any_active;
    // independent solver, started from the fallback point
    Eigen::VectorXd x(9);
    for (int i = 0; i < 3; ++i) x.segment<3>(3 * i) = Vector3d(0, 0, robot.total_mass * 9.81 / 3);
    ASSERT_TRUE(slsqp->solve(qp, x));
    auto cost = [&](const Eigen::VectorXd& v) { return 0.5 * v.dot(qp.H * v) + qp.g.dot(v); };
    EXPECT_LE(cost(x_eq), cost(x) + 1e-6 * std::abs(cost(x)) + 1e-6);
    EXPECT_LT((x - x_eq).norm(), 0.05) << "k=" << k;  // [N]
    ++compared;
    if (!any_active) {
      // Unconstrained optimum: the three-leg map is square and invertible, so only delta stands between the
      // solution and an exact match of the demand.
      EXPECT_LT((netWrench(r, f) - b).norm(), 2e-3 * b.norm()) << "k=" << k;
    }
  }
  EXPECT_EQ(compared, 300);
  EXPECT_GT(active, 0);  // the sample exercises the constraints too
}

TEST(Cbc, InfeasibleDemandSaturatesInsideTheCone) {
  CentroidalBalanceController::Config c;
  const auto& robot = hexapod_control::test::robot();
  CentroidalBalanceController cbc(c, robot.total_mass, robot.base_inertia);
  Vector6d b;
  b << 400, 0, 100, 0, 0, 0;  // far more push sideways than mu allows
  const auto r = feet(robot.tripod_groups[0]);
  std::vector<Vector3d> f;
  ASSERT_TRUE(cbc.solve(b, r, f));
  expectInsideConeAndBounds(f, c);
  EXPECT_EQ(cbc.failures(), 0u);
}

TEST(Cbc, NonFiniteInputFallsBackAndCounts) {
  CentroidalBalanceController::Config c;
  const auto& robot = hexapod_control::test::robot();
  CentroidalBalanceController cbc(c, robot.total_mass, robot.base_inertia);
  Vector6d b = Vector6d::Zero();
  b[2] = std::numeric_limits<double>::quiet_NaN();
  std::vector<Vector3d> f;
  EXPECT_FALSE(cbc.solve(b, feet(robot.tripod_groups[0]), f));
  EXPECT_EQ(cbc.failures(), 1u);
  for (const auto& fi : f) EXPECT_NEAR(fi.z(), robot.total_mass * 9.81 / 3, 1e-9);
}

TEST(Cbc, Eq16SignsPushTowardTheTarget) {
  CentroidalBalanceController::Config c;
  CentroidalBalanceController cbc(c, 20.0, Eigen::Matrix3d::Identity());
  BodyState d, e;
  e.position = Vector3d(-0.01, 0, -0.02);  // behind and below the target
  e.rotation = Eigen::AngleAxisd(0.1, Vector3d::UnitX()).toRotationMatrix();  // rolled +x
  const Vector6d b = cbc.desiredWrench(d, e);
  EXPECT_NEAR(b[0], 20.0 * 100 * 0.01, 1e-9);
  EXPECT_NEAR(b[2], 20.0 * (9.81 + 400 * 0.02), 1e-9);
  EXPECT_LT(b[3], 0.0);  // roll back
  EXPECT_NEAR(hexapod_control::logSO3(e.rotation).x(), 0.1, 1e-12);
}
