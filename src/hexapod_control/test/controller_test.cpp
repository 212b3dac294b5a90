// Controller composition without physics, fed the sensors of a robot standing still: it holds the joints until
// the estimator is ready, stand-up reaches the nominal stance targets, walking emits one foothold request per
// lift-off with Eq. 3 targets, plans are accepted for the current step within their deadline only, torques stay
// inside the clamp, damping mode commands kp = 0, a new epoch restarts everything.
#include "hexapod_control/controller.h"
#include "test_robot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

using hexapod_control::Controller;
using hexapod_control::SensorData;
using hexapod_control::VelocityCommand;

namespace {
SensorData nominalState(const Controller& c) { return c.nominalStandingSensors(); }
/// Feeds `s` (a robot standing still) from time t for `seconds`, 1 kHz; returns the last command.
hexapod_control::JointCommandData feed(Controller& c, SensorData& s, double& t, double seconds,
                                       const VelocityCommand& v = VelocityCommand()) {
  hexapod_control::JointCommandData out;
  for (int k = 0; k < static_cast<int>(std::lround(seconds * 1000.0)); ++k) {
    s.stamp = t;
    out = c.update(s, v);
    t += 0.001;
    ++s.tick;
  }
  return out;
}
/// Until the estimator is ready (it initialises on the robot standing still).
void initialise(Controller& c, SensorData& s, double& t) {
  feed(c, s, t, c.config().estimator.init_duration + 0.01);
  ASSERT_TRUE(c.estimator().ready());
}
/// A controller fed the sensors of a standing robot until its estimator is ready; it records its foothold
/// requests.
struct Standing {
  explicit Standing(const Controller::Config& cfg) : c(hexapod_control::test::robot(), cfg), s(nominalState(c)) {
    c.setFootholdRequestCallback([this](const hexapod_control::FootholdRequestData& r) { reqs.push_back(r); });
    initialise(c, s, t);
  }
  /// Stands up (stand_up_duration 0) and starts walking at vx until the first lift-off; returns the command.
  VelocityCommand startWalking(double vx) {
    feed(c, s, t, 0.002);
    VelocityCommand v;
    v.vx = vx;
    feed(c, s, t, 0.005, v);
    return v;
  }
  Controller c;
  SensorData s;
  double t = 0.0;
  std::vector<hexapod_control::FootholdRequestData> reqs;
};
}  // namespace

TEST(Controller, HoldsTheJointsUntilTheEstimatorIsReady) {
  Controller::Config cfg;
  Controller c(hexapod_control::test::robot(), cfg);
  SensorData s = nominalState(c);
  s.foot_switch.clear();  // no foot switches: contact from the joint torques
  const Eigen::VectorXd q0 = s.q;
  double t = 0.0;
  const auto cmd = feed(c, s, t, 0.5 * cfg.estimator.init_duration);
  EXPECT_FALSE(c.estimator().ready());
  EXPECT_EQ(c.mode(), Controller::Mode::kIdle);
  EXPECT_LT((cmd.position - q0).norm(), 1e-12);
  EXPECT_EQ(cmd.kp.minCoeff(), cfg.joints.stand_up_kp);
  feed(c, s, t, cfg.estimator.init_duration);
  EXPECT_TRUE(c.estimator().ready());
  EXPECT_EQ(c.mode(), Controller::Mode::kStandingUp);
  // every foot carries 40 N in nominalStandingSensors(): the torque-based detector sees all six in contact
  EXPECT_FALSE(c.usesFootSwitches());
  for (const auto& l : c.legs()) EXPECT_TRUE(l.contact);
  // the estimate: level, at the origin, the body at its nominal height above the ground under the feet
  EXPECT_NEAR(c.bodyEstimate().position.head<2>().norm(), 0.0, 1e-3);
  EXPECT_NEAR(c.bodyEstimate().position.z(), cfg.body.body_height, 2e-3);
}

TEST(Controller, StandsUpToTheNominalStance) {
  Controller::Config cfg;
  cfg.stand_up_duration = 0.5;
  Controller c(hexapod_control::test::robot(), cfg);
  SensorData s = nominalState(c);
  const Eigen::VectorXd q_nominal = s.q;
  double t = 0.0;
  initialise(c, s, t);
  EXPECT_EQ(c.mode(), Controller::Mode::kStandingUp);
  auto cmd = feed(c, s, t, 0.6);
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
  Standing r(cfg);
  auto& [c, s, t, reqs] = r;
  const VelocityCommand v = r.startWalking(0.2);
  ASSERT_EQ(c.mode(), Controller::Mode::kWalking);
  ASSERT_EQ(reqs.size(), 1u);
  EXPECT_EQ(reqs[0].swing_group, 0);
  EXPECT_EQ(reqs[0].legs, hexapod_control::test::robot().tripod_groups[0]);
  for (size_t k = 0; k < 3; ++k) {
    const int i = reqs[0].legs[k];
    const Eigen::Vector3d nominal = c.bodyEstimate().position + c.nominalFoot(i);
    // Eq. 3 at lift-off with v = 0: nominal + T_sw * v_d (v_d still ramping: between 0 and 0.2)
    EXPECT_GE(reqs[0].preplanned[k].x() - nominal.x(), -1e-9);
    EXPECT_LE(reqs[0].preplanned[k].x() - nominal.x(), cfg.gait.swing_duration * 0.2 + 1e-9);
    EXPECT_NEAR(reqs[0].preplanned[k].y(), nominal.y(), 1e-9);
  }
  std::vector<Eigen::Vector3d> plan = reqs[0].preplanned;
  for (auto& p : plan) p.x() += 0.03;
  EXPECT_EQ(c.applyPlan(reqs[0].step_id + 1, reqs[0].legs, plan), Controller::PlanVerdict::kWrongStep);
  EXPECT_EQ(c.plansWrongStep(), 1u);
  EXPECT_EQ(c.applyPlan(reqs[0].step_id, reqs[0].legs, plan), Controller::PlanVerdict::kApplied);
  EXPECT_EQ(c.plannedSteps(), 1u);
  for (int i : reqs[0].legs) {
    EXPECT_TRUE(c.legs()[i].planned_target);
    EXPECT_NEAR(c.legs()[i].target.x(), plan[i / 2].x(), 1e-12);
  }
  // the planned target stays fixed for the swing (Eq. 3 no longer recomputes it)
  const Eigen::Vector3d body_before = c.bodyTarget().position;
  feed(c, s, t, 0.1, v);
  for (int i : reqs[0].legs) EXPECT_NEAR(c.legs()[i].target.x(), plan[i / 2].x(), 1e-12);
  // Eq. 12 (mean): by the end of the swing the body reference is shifted by the mean offset, 0.03 m, on top of
  // the commanded motion (compared with a second controller that got no plan).
  Controller blind(hexapod_control::test::robot(), cfg);
  SensorData sb = nominalState(blind);
  double tb = 0.0;
  initialise(blind, sb, tb);
  feed(blind, sb, tb, 0.002);
  feed(blind, sb, tb, 0.105, v);  // the same walking time as c
  for (int k = 0; k < 300; ++k) {
    feed(c, s, t, 0.001, v);
    feed(blind, sb, tb, 0.001, v);
  }
  EXPECT_NEAR(c.bodyTarget().position.x() - blind.bodyTarget().position.x(), 0.03, 1e-3);
  EXPECT_NEAR(c.bodyTarget().position.y() - blind.bodyTarget().position.y(), 0.0, 1e-9);
  EXPECT_GT(c.bodyTarget().position.x(), body_before.x());
}

TEST(Controller, PlansPastTheirDeadlineAreIgnored) {
  Controller::Config cfg;
  cfg.stand_up_duration = 0.0;
  cfg.plan_deadline = 0.05;
  Standing r(cfg);
  auto& [c, s, t, reqs] = r;
  const VelocityCommand v = r.startWalking(0.2);
  ASSERT_EQ(reqs.size(), 1u);
  feed(c, s, t, 0.06, v);  // past the 0.05 s deadline (the swing lasts 0.3 s)
  EXPECT_EQ(c.applyPlan(reqs[0].step_id, reqs[0].legs, reqs[0].preplanned), Controller::PlanVerdict::kLate);
  EXPECT_EQ(c.plansLate(), 1u);
  EXPECT_EQ(c.plannedSteps(), 0u);
}

TEST(Controller, DampingCommandsNoStiffness) {
  Standing r(Controller::Config{});
  auto& [c, s, t, reqs] = r;
  c.setDamping(true);
  const auto cmd = feed(c, s, t, 0.001);
  EXPECT_EQ(c.mode(), Controller::Mode::kDamping);
  EXPECT_EQ(cmd.kp.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(cmd.kd.minCoeff(), 0.0);
  EXPECT_EQ(cmd.effort.cwiseAbs().maxCoeff(), 0.0);
}

TEST(Controller, NonFiniteCommandIsZeroedAndLimitsClamp) {
  Controller c(hexapod_control::test::robot(), Controller::Config{});
  SensorData s = nominalState(c);
  VelocityCommand v;
  v.vx = std::numeric_limits<double>::quiet_NaN();
  v.vy = 5.0;
  v.yaw_rate = -9.0;
  c.update(s, v);
  EXPECT_EQ(c.commandsClamped(), 1u);
  EXPECT_EQ(c.clampedCommand().vx, 0.0);
  EXPECT_EQ(c.clampedCommand().vy, c.config().max_vy);
  EXPECT_EQ(c.clampedCommand().yaw_rate, -c.config().max_yaw_rate);
}

TEST(Controller, NewEpochRestartsTheEstimatorAndTheStandUp) {
  Controller::Config cfg;
  cfg.stand_up_duration = 0.2;
  Standing r(cfg);
  auto& [c, s, t, reqs] = r;
  feed(c, s, t, 0.3);
  ASSERT_EQ(c.mode(), Controller::Mode::kStanding);
  ++s.epoch;  // the simulator respawned the robot
  feed(c, s, t, 0.001);
  EXPECT_EQ(c.mode(), Controller::Mode::kIdle);
  EXPECT_FALSE(c.estimator().ready());
  EXPECT_EQ(c.restarts(), 1u);
  initialise(c, s, t);
  feed(c, s, t, 0.3);
  EXPECT_EQ(c.mode(), Controller::Mode::kStanding);
  for (const auto& l : c.legs()) EXPECT_NEAR(l.target.x(), l.foot.x(), 1e-9);
}

TEST(Controller, NonFiniteJointReadingKeepsTheLastValue) {
  Controller::Config cfg;
  cfg.stand_up_duration = 0.0;
  Standing r(cfg);
  auto& [c, s, t, reqs] = r;
  const auto before = feed(c, s, t, 0.01);
  SensorData bad = s;
  bad.q[4] = std::numeric_limits<double>::quiet_NaN();
  bad.tau[4] = std::numeric_limits<double>::infinity();
  const auto cmd = feed(c, bad, t, 0.001);
  EXPECT_TRUE(cmd.position.allFinite());
  EXPECT_TRUE(cmd.effort.allFinite());
  EXPECT_LT((cmd.position - before.position).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_TRUE(c.bodyEstimate().position.allFinite());
}

TEST(Controller, FootSwitchesDecideContactWhenPresent) {
  Controller::Config cfg;
  Standing r(cfg);
  auto& [c, s, t, reqs] = r;
  EXPECT_TRUE(c.usesFootSwitches());
  for (const auto& l : c.legs()) EXPECT_TRUE(l.contact);
  s.foot_switch[2] = 0;  // the torques still say 40 N: the switch wins, after the debounce
  feed(c, s, t, 0.5 * cfg.contact.debounce);
  EXPECT_TRUE(c.legs()[2].contact);
  feed(c, s, t, cfg.contact.debounce);
  EXPECT_FALSE(c.legs()[2].contact);
  EXPECT_TRUE(c.legs()[1].contact);
}

TEST(Controller, FootholdGuardMovesTargetsOffUnknownCellsAndRisers) {
  Controller::Config cfg;
  cfg.stand_up_duration = 0.0;
  cfg.body.max_lead = 0.5;
  Standing r(cfg);
  auto& [c, s, t, reqs] = r;
  double edge = 1e9, unknown_below = -1e9;  // a 0.12 m step beyond x = edge; unknown cells for y < unknown_below
  c.setHeightFunction([&](double x, double y) {
    if (y < unknown_below) return std::numeric_limits<double>::quiet_NaN();
    return x >= edge ? 0.12 : 0.0;
  });
  r.startWalking(0.2);
  ASSERT_EQ(reqs.size(), 1u);
  const auto& legs = reqs[0].legs;
  const double radius = hexapod_control::test::robot().legs[0].foot_radius;
  std::vector<Eigen::Vector3d> plan = reqs[0].preplanned;
  edge = plan[0].x();                        // leg 0 planned right on the riser's edge
  unknown_below = plan[1].y() + 0.02;        // leg 1 planned 2 cm inside unknown cells
  ASSERT_EQ(c.applyPlan(reqs[0].step_id, legs, plan), Controller::PlanVerdict::kApplied);
  // an independent check of each target's footprint with the height function
  auto spread = [&](const Eigen::Vector3d& p, double rho) {
    double lo = 1e9, hi = -1e9;
    for (int k = 0; k < 64; ++k)
      for (double d : {0.0, 0.5 * rho, rho}) {
        const double h = (p.y() + d * std::sin(k * M_PI / 32) < unknown_below)
                             ? std::numeric_limits<double>::quiet_NaN()
                             : (p.x() + d * std::cos(k * M_PI / 32) >= edge ? 0.12 : 0.0);
        if (!std::isfinite(h)) return 1e9;
        lo = std::min(lo, h);
        hi = std::max(hi, h);
      }
    return hi - lo;
  };
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d& p = c.legs()[legs[k]].target;
    EXPECT_LE(spread(p, radius), 0.0) << "leg " << legs[k] << " still on a riser or an unknown cell";
    EXPECT_LE((p - plan[k]).head<2>().norm(), cfg.foothold_search_radius + 1e-9);
  }
  EXPECT_EQ(c.footholdsMoved(), 2u);
  EXPECT_EQ(c.footholdsUnsafe(), 0u);
  // with the guard off, the plan's point stays (on the edge: the sphere rests on the step's nose)
  Controller::Config off = cfg;
  off.foothold_guard = false;
  Standing r2(off);
  r2.c.setHeightFunction([&](double x, double y) {
    if (y < unknown_below) return std::numeric_limits<double>::quiet_NaN();
    return x >= edge ? 0.12 : 0.0;
  });
  edge = 1e9;
  unknown_below = -1e9;
  r2.startWalking(0.2);
  ASSERT_EQ(r2.reqs.size(), 1u);
  std::vector<Eigen::Vector3d> plan2 = r2.reqs[0].preplanned;
  edge = plan2[0].x();
  ASSERT_EQ(r2.c.applyPlan(r2.reqs[0].step_id, r2.reqs[0].legs, plan2), Controller::PlanVerdict::kApplied);
  EXPECT_NEAR(r2.c.legs()[r2.reqs[0].legs[0]].target.x(), edge, 1e-12);
  EXPECT_NEAR(r2.c.legs()[r2.reqs[0].legs[0]].target.z(), 0.12 + radius, 1e-12);
  EXPECT_EQ(r2.c.footholdsMoved(), 0u);
}

TEST(Controller, PlannedFootholdBecomesTheFootCentreOverTheHighestTerrainUnderTheFoot) {
  // A plan's z is the terrain surface (planner: the elevation layer, interpolated); the swing target is the
  // foot centre: the highest terrain under the foot sphere + its radius, from the controller's heights.
  Controller::Config cfg;
  cfg.stand_up_duration = 0.0;
  cfg.body.max_lead = 0.5;
  Standing r(cfg);
  auto& [c, s, t, reqs] = r;
  double edge = 1e9;  // a 0.10 m step up beyond x = edge; unknown (NaN) for y < -0.5
  c.setHeightFunction([&edge](double x, double y) {
    if (y < -0.5) return std::numeric_limits<double>::quiet_NaN();
    return x >= edge ? 0.10 : 0.0;
  });
  r.startWalking(0.2);
  ASSERT_EQ(reqs.size(), 1u);
  const auto& legs = reqs[0].legs;
  const double radius = hexapod_control::test::robot().legs[0].foot_radius;
  ASSERT_GT(radius, 0.0);
  std::vector<Eigen::Vector3d> plan = reqs[0].preplanned;
  // leg 0: well on the step; leg 1: 1 cm before the riser (the sphere rests on its edge); leg 2: in the unknown
  edge = plan[0].x() - 0.1;
  plan[0].z() = 0.10;
  plan[1] = Eigen::Vector3d(edge - 0.01, plan[1].y(), 0.05);  // the planner's interpolated height on the edge
  plan[2] = Eigen::Vector3d(plan[2].x(), -0.6, 0.03);
  ASSERT_EQ(c.applyPlan(reqs[0].step_id, legs, plan), Controller::PlanVerdict::kApplied);
  EXPECT_NEAR(c.legs()[legs[0]].target.z(), 0.10 + radius, 1e-12);
  EXPECT_NEAR(c.legs()[legs[0]].target.x(), plan[0].x(), 1e-12);  // a flat, known footprint stays the plan's
  // the foothold guard moved leg 1 off the riser: to the nearest point whose footprint (radius + 1 cm) is flat
  const Eigen::Vector3d moved = c.legs()[legs[1]].target;
  EXPECT_GE(std::abs(moved.x() - edge), radius + 0.01 - 1e-9);
  EXPECT_LE((moved.head<2>() - plan[1].head<2>()).norm(), radius + 0.01 + 0.011);  // the nearest ring
  EXPECT_NEAR(moved.z(), (moved.x() >= edge ? 0.10 : 0.0) + radius, 1e-12);
  // leg 2: no known cell within the search radius: kept, at the plan's z + radius
  EXPECT_NEAR(c.legs()[legs[2]].target.z(), 0.03 + radius, 1e-12);
  EXPECT_NEAR(c.legs()[legs[2]].target.y(), -0.6, 1e-12);
  EXPECT_EQ(c.footholdsMoved(), 1u);
  EXPECT_EQ(c.footholdsUnsafe(), 1u);
  // the swing ends there
  EXPECT_LT((c.legs()[legs[0]].trajectory.target() - c.legs()[legs[0]].target).norm(), 1e-12);
  EXPECT_TRUE(c.legs()[legs[0]].trajectory.terrainPlan().active);  // perceptive: the terrain-aware swing
}

namespace {
/// The sensors of a robot standing still with its feet at body-frame heights nominal + dz[i] (IK), each
/// carrying 40 N.
SensorData standingOn(const Controller& c, const std::vector<double>& dz) {
  SensorData s = c.nominalStandingSensors();
  const auto& robot = hexapod_control::test::robot();
  for (int i = 0; i < robot.numLegs(); ++i) {
    Eigen::Vector3d q;
    const Eigen::Vector3d foot = c.nominalFoot(i) + Eigen::Vector3d(0, 0, dz[i]);
    c.kinematics(i).inverse(foot - robot.legs[i].hip_position, q);
    s.q.segment<3>(3 * i) = q;
    s.tau.segment<3>(3 * i) = c.kinematics(i).jacobian(q).transpose() * Eigen::Vector3d(0, 0, -40.0);
  }
  return s;
}
double pitchOf(const Eigen::Matrix3d& r) { return std::asin(std::clamp(-r(2, 0), -1.0, 1.0)); }
double rollOf(const Eigen::Matrix3d& r) { return std::atan2(r(2, 1), r(2, 2)); }
}  // namespace

TEST(Controller, BodyFollowsStairsAndSlopesButStaysLevelOnRoughGround) {
  Controller::Config cfg;
  cfg.stand_up_duration = 0.0;
  const auto& robot = hexapod_control::test::robot();
  auto run = [&](const std::vector<double>& dz, bool perceptive) {
    auto c = std::make_unique<Controller>(robot, cfg);
    if (perceptive) c->setHeightFunction([](double, double) { return 0.0; });
    SensorData s = standingOn(*c, dz);
    double t = 0.0;
    feed(*c, s, t, cfg.estimator.init_duration + 3.0);  // initialise, stand, settle the low-passes
    EXPECT_EQ(c->mode(), Controller::Mode::kStanding);
    return c;
  };
  // feet on a 0.2 slope rising ahead and a 0.1 slope rising to the left (body frame = world, yaw 0)
  std::vector<double> slope(6);
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d p = Controller(robot, cfg).nominalFoot(i);
    slope[i] = 0.2 * p.x() + 0.1 * p.y();
  }
  {
    const auto c = run(slope, true);
    EXPECT_TRUE(c->posture().tilted);
    EXPECT_NEAR(c->posture().r2, 1.0, 1e-6);
    EXPECT_NEAR(c->posture().pitch, -std::atan(0.2), 2e-3);  // nose up
    EXPECT_NEAR(c->posture().roll, std::atan(0.1), 2e-3);    // left side up
    EXPECT_NEAR(pitchOf(c->bodyTarget().rotation), -std::atan(0.2), 5e-3);
    EXPECT_NEAR(rollOf(c->bodyTarget().rotation), std::atan(0.1), 5e-3);
  }
  {  // the same blind (no terrain heights): the paper's level body
    const auto c = run(slope, false);
    EXPECT_FALSE(c->posture().tilted);
    EXPECT_EQ(pitchOf(c->bodyTarget().rotation), 0.0);
    EXPECT_EQ(rollOf(c->bodyTarget().rotation), 0.0);
  }
  {  // rough: heights uncorrelated with position (a tripod on blocks) -> level
    const auto c = run({0.06, 0.0, 0.06, 0.0, 0.06, 0.0}, true);
    EXPECT_FALSE(c->posture().tilted);
    EXPECT_LT(c->posture().r2, cfg.body.tilt_min_r2);
    EXPECT_EQ(pitchOf(c->bodyTarget().rotation), 0.0);
  }
  {  // the front pair alone on a strip / first step (R^2 0.75): level
    std::vector<double> front(6, 0.0);
    for (int i = 0; i < 6; ++i)
      if (Controller(robot, cfg).nominalFoot(i).x() > 0.1) front[i] = 0.12;
    const auto c = run(front, true);
    EXPECT_FALSE(c->posture().tilted) << c->posture().r2;
    // the same pair two 0.10 m steps up (a staircase seen by two levels only): beyond a strip's height, tilted
    for (double& z : front)
      if (z > 0) z = 0.20;
    const auto d = run(front, true);
    EXPECT_LT(d->posture().r2, cfg.body.tilt_min_r2);
    EXPECT_TRUE(d->posture().tilted);
    EXPECT_LT(d->posture().pitch, -0.2);  // nose up
    EXPECT_GE(pitchOf(d->bodyTarget().rotation), -cfg.body.max_tilt - 1e-6);  // bounded
  }
}

TEST(Controller, LegWithoutGroundHoldsTheGaitAndRetreatsToItsLiftOffPoint) {
  // Lower ground than planned, beyond the search: one leg of the first tripod never touches down (its foot switch
  // stays open). The next tripod must not lift (safe hold), the body reference stops, the leg swings back to its
  // lift-off point once its search has reached the depth limit, and everything resumes when it lands.
  Controller::Config cfg;
  cfg.stand_up_duration = 0.0;
  cfg.body.max_lead = 0.5;
  Standing r(cfg);
  auto& [c, s, t, reqs] = r;
  const VelocityCommand v = r.startWalking(0.1);
  ASSERT_EQ(reqs.size(), 1u);
  const int lost = reqs[0].legs[0];
  const Eigen::Vector3d lift_off = c.legs()[lost].foot;
  s.foot_switch[lost] = 0;
  const int other = hexapod_control::test::robot().tripod_groups[1][0];
  // the swing (0.3 s) and the search to its depth (0.3 m at 1.5 m/s: 0.2 s): the leg searches, no hold yet
  const double searched = cfg.gait.swing_duration + cfg.swing.max_search_depth / cfg.swing.search_speed;
  feed(c, s, t, searched + 0.01, v);
  EXPECT_EQ(c.legs()[lost].mode, Controller::LegMode::kSearch);
  EXPECT_FALSE(c.gait().holding());
  EXPECT_EQ(c.retreats(), 0u);
  EXPECT_EQ(c.legs()[other].mode, Controller::LegMode::kStance);
  // the wait (0.3 s after the swing's end) passes: safe hold, and the leg swings back to its lift-off point
  feed(c, s, t, cfg.gait.swing_duration + cfg.gait.max_touchdown_wait - searched, v);
  EXPECT_TRUE(c.gait().holding());
  EXPECT_EQ(c.gait().holds(), 1u);
  EXPECT_EQ(c.retreats(), 1u);
  EXPECT_LT((c.legs()[lost].target - lift_off).norm(), 1e-9);
  EXPECT_LT((c.legs()[lost].trajectory.target() - lift_off).norm(), 1e-9);
  EXPECT_EQ(c.legs()[other].mode, Controller::LegMode::kStance);
  EXPECT_EQ(reqs.size(), 1u);
  // held for a second (the leg keeps retrying there): still one step, the body reference at rest
  feed(c, s, t, 1.0, v);
  EXPECT_EQ(reqs.size(), 1u);
  EXPECT_TRUE(c.gait().holding());
  EXPECT_GE(c.retreats(), 1u);
  EXPECT_LT(c.bodyTarget().velocity.head<2>().norm(), 1e-6);
  EXPECT_LT((c.legs()[lost].trajectory.target() - lift_off).norm(), 1e-9);
  // ground found: the leg stands, the hold ends, the next tripod lifts
  s.foot_switch[lost] = 1;
  feed(c, s, t, 0.01, v);
  EXPECT_EQ(c.legs()[lost].mode, Controller::LegMode::kStance);
  EXPECT_FALSE(c.gait().holding());
  EXPECT_EQ(reqs.size(), 2u);
  EXPECT_EQ(c.legs()[other].mode, Controller::LegMode::kSwing);
}
