// Core simulator tests against independent truth: the URDF (via urdfdom and the description loader),
// analytic mechanics (pendulum period, rest height, friction cone) and forward kinematics.
#include "test_util.h"

#include <hexapod_description/validation.h>
#include <hexapod_sim/simulator.h>

#include <gtest/gtest.h>
#include <urdf_model/model.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

using namespace hexapod_sim;
using hexapod_sim_test::boxUrdf;
using hexapod_sim_test::writeTemp;

namespace {

Eigen::Isometry3d rot(const Eigen::Vector3d& axis, double q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(q, axis.normalized()).toRotationMatrix();
  return t;
}

/// Foot centre by forward kinematics of the description (independent of the Bullet import).
Eigen::Vector3d footFk(const hexapod_description::Leg& leg, const Eigen::Isometry3d& base, const Eigen::Vector3d& q) {
  Eigen::Isometry3d t = base * leg.base_to_hip;
  for (int k = 0; k < 3; ++k) t = t * leg.joints[k].origin * rot(leg.joints[k].axis, q[k]);
  return (t * leg.shank_to_foot).translation();
}

}  // namespace

TEST(SimulatorImport, MatchesUrdfMassJointsAxesLimits) {
  const auto desc = hexapod_sim_test::loadDesc();
  SimConfig cfg;
  cfg.spawn_above_terrain = false;
  cfg.spawn_position = Eigen::Vector3d(0, 0, 1.0);
  Simulator sim(desc, flatTerrain(-5.0), cfg);
  // mass: sum over the URDF links, read with urdfdom directly
  double m = 0;
  std::vector<urdf::LinkSharedPtr> links;
  desc.model->getLinks(links);
  int movable = 0;
  for (const auto& l : links) {
    if (l->inertial) m += l->inertial->mass;
    if (l->parent_joint && l->parent_joint->type != urdf::Joint::FIXED) ++movable;
  }
  EXPECT_NEAR(sim.totalMass(), m, 1e-9);
  EXPECT_EQ(sim.numBodyLinks(), movable);
  ASSERT_EQ(sim.numJoints(), 18);
  EXPECT_EQ(sim.jointNames(), desc.jointNames());
  const Eigen::VectorXd lo = sim.jointLower(), hi = sim.jointUpper(), eff = sim.jointEffort();
  for (int i = 0; i < 18; ++i) {
    const auto j = desc.model->getJoint(sim.jointNames()[i]);
    EXPECT_DOUBLE_EQ(lo[i], j->limits->lower);
    EXPECT_DOUBLE_EQ(hi[i], j->limits->upper);
    EXPECT_DOUBLE_EQ(eff[i], j->limits->effort);
  }
  // axes and forward kinematics at random joint angles inside the limits
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q(18);
    for (int i = 0; i < 18; ++i) q[i] = std::uniform_real_distribution<double>(lo[i] + 0.05, hi[i] - 0.05)(rng);
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.linear() = Eigen::AngleAxisd(0.3 * trial, Eigen::Vector3d(0.2, 0.5, 1).normalized()).toRotationMatrix();
    base.translation() = Eigen::Vector3d(0.1 * trial, -0.2, 1.0);
    sim.resetRobot(base, q);
    const Eigen::MatrixXd axes = sim.jointAxesWorld();
    for (const auto& leg : desc.legs) {
      const Eigen::Vector3d ql = q.segment<3>(3 * leg.index);
      EXPECT_LT((sim.linkPose(leg.foot_link).translation() - footFk(leg, base, ql)).norm(), 1e-9) << leg.name;
      Eigen::Isometry3d t = base * leg.base_to_hip;
      for (int k = 0; k < 3; ++k) {
        t = t * leg.joints[k].origin;
        EXPECT_LT((axes.col(3 * leg.index + k) - t.linear() * leg.joints[k].axis).norm(), 1e-9);
        t = t * rot(leg.joints[k].axis, ql[k]);
      }
    }
    EXPECT_LT((sim.state().base_position - base.translation()).norm(), 1e-12);
    EXPECT_LT(sim.state().q.cwiseAbs().maxCoeff() - q.cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(SimulatorImport, MissingJointOrFootIsAClearError) {
  const std::string urdf = writeTemp(boxUrdf(0.2, 0.2, 0.1, 1.0), ".urdf");
  try {
    Simulator sim(urdf, {"no_such_joint"}, {}, flatTerrain());
    FAIL() << "expected SimError";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_joint"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Simulator(urdf, {}, {"no_foot"}, flatTerrain()), SimError);
  EXPECT_THROW(Simulator("/nonexistent.urdf", {}, {}, flatTerrain()), SimError);
}

TEST(SimulatorPhysics, PendulumPeriodMatchesAnalytic) {
  // Compound pendulum about y: rod link with COM at L below the pivot, inertia Ic about its COM.
  const double m = 1.0, L = 0.5, ic = 0.01, g = 9.81;
  const std::string urdf = writeTemp(
      "<robot name='p'><link name='world_anchor'><inertial><mass value='1'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' "
      "iyz='0' izz='1'/></inertial></link><link name='bob'><inertial><origin xyz='0 0 -0.5'/><mass value='1'/>"
      "<inertia ixx='0.01' ixy='0' ixz='0' iyy='0.01' iyz='0' izz='0.01'/></inertial></link>"
      "<joint name='hinge' type='continuous'><parent link='world_anchor'/><child link='bob'/><axis xyz='0 1 0'/>"
      "<origin xyz='0 0 2'/></joint></robot>",
      ".urdf");
  SimConfig cfg;
  cfg.fixed_base = true;
  cfg.spawn_above_terrain = false;
  cfg.spawn_position = Eigen::Vector3d::Zero();
  cfg.spawn_q = Eigen::VectorXd::Constant(1, 0.05);
  Simulator sim(urdf, {}, {}, flatTerrain(-10.0), cfg);
  ASSERT_TRUE(sim.setCommand(JointCommandData::hold(Eigen::VectorXd::Zero(1), 0.0, 0.0)));
  std::vector<double> crossings;
  double prev = sim.state().q[0], late_amplitude = 0;
  for (int k = 0; k < 10000; ++k) {
    sim.step();
    const double q = sim.state().q[0];
    if (k > 8000) late_amplitude = std::max(late_amplitude, std::abs(q));
    if (prev > 0 && q <= 0) crossings.push_back(sim.time() - 1e-3 * q / (q - prev));
    prev = q;
  }
  ASSERT_GE(crossings.size(), 4u);
  const double measured = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  const double analytic = 2 * M_PI * std::sqrt((ic + m * L * L) / (m * g * L));
  EXPECT_NEAR(measured, analytic, 0.02 * analytic);
  EXPECT_NEAR(late_amplitude, 0.05, 0.002);  // no numerical damping to speak of
}

TEST(SimulatorPhysics, DroppedBoxRestsAtGeometricHeight) {
  const std::string urdf = writeTemp(boxUrdf(0.3, 0.2, 0.1, 2.0), ".urdf");
  SimConfig cfg;
  cfg.spawn_above_terrain = true;
  cfg.spawn_position = Eigen::Vector3d(0, 0, 0.4);
  Simulator sim(urdf, {}, {}, flatTerrain(0.1), cfg);
  EXPECT_NEAR(sim.state().base_position.z(), 0.5, 1e-9);  // spawn is relative to the terrain
  for (int k = 0; k < 2000; ++k) sim.step();
  EXPECT_NEAR(sim.state().base_position.z(), 0.1 + 0.05, 2e-3);
  EXPECT_LT(sim.state().base_linear_velocity.norm(), 1e-3);
  EXPECT_LT(sim.state().base_orientation.angularDistance(Eigen::Quaterniond::Identity()), 3e-3);
}

namespace {
/// Displacement [m] of a body resting on ground tilted by `theta` (gravity tilted instead) after 1 s.
double slideDistance(const std::string& urdf, const std::vector<std::string>& feet, double theta, double foot_mu,
                     double link_mu, double ground_mu, double z0) {
  SimConfig cfg;
  cfg.gravity = 9.81 * Eigen::Vector3d(std::sin(theta), 0, -std::cos(theta));
  cfg.foot_friction = foot_mu;
  cfg.link_friction = link_mu;
  cfg.ground_friction = ground_mu;
  cfg.spawn_position = Eigen::Vector3d(0, 0, z0);
  Simulator sim(urdf, {}, feet, flatTerrain(), cfg);
  for (int k = 0; k < 300; ++k) sim.step();  // settle
  const Eigen::Vector3d p0 = sim.state().base_position;
  for (int k = 0; k < 1000; ++k) sim.step();
  return (sim.state().base_position - p0).head<2>().norm();
}
}  // namespace

TEST(SimulatorPhysics, BoxSlipsAtFrictionAngle) {
  const std::string urdf = writeTemp(boxUrdf(0.3, 0.2, 0.1, 2.0), ".urdf");
  const double mu = 1.0 * 0.5;  // Bullet multiplies the two surfaces' coefficients
  const double theta_c = std::atan(mu);
  EXPECT_LT(slideDistance(urdf, {}, 0.9 * theta_c, 1.0, 1.0, 0.5, 0.051), 2e-3);
  EXPECT_GT(slideDistance(urdf, {}, 1.1 * theta_c, 1.0, 1.0, 0.5, 0.051), 0.05);
}

TEST(SimulatorPhysics, SphereFeetUseTheirOwnFriction) {
  // A box on four welded sphere feet: only the feet touch, so their coefficient (0.4 x 1.0) decides,
  // not the box's (1.0).
  const std::string urdf = writeTemp(boxUrdf(0.3, 0.2, 0.05, 2.0, true, 0.02), ".urdf");
  const std::vector<std::string> feet = {"foot0", "foot1", "foot2", "foot3"};
  const double theta_c = std::atan(0.4);
  EXPECT_LT(slideDistance(urdf, feet, 0.9 * theta_c, 0.4, 1.0, 1.0, 0.07), 2e-3);
  EXPECT_GT(slideDistance(urdf, feet, 1.1 * theta_c, 0.4, 1.0, 1.0, 0.07), 0.05);
}

TEST(SimulatorPhysics, ContactMonitorReportsSlipOfASlidingBody) {
  // A translating rigid body: every foot's contact point moves with the body's velocity.
  const std::string urdf = writeTemp(boxUrdf(0.3, 0.2, 0.05, 2.0, true, 0.02), ".urdf");
  SimConfig cfg;
  const double theta = 1.3 * std::atan(0.4);
  cfg.gravity = 9.81 * Eigen::Vector3d(std::sin(theta), 0, -std::cos(theta));
  cfg.foot_friction = 0.4;
  cfg.ground_friction = 1.0;
  cfg.spawn_position = Eigen::Vector3d(0, 0, 0.07);
  Simulator sim(urdf, {}, {"foot0", "foot1", "foot2", "foot3"}, flatTerrain(), cfg);
  for (int k = 0; k < 600; ++k) sim.step();
  const double v1 = sim.state().base_linear_velocity.head<2>().norm();
  for (int k = 0; k < 200; ++k) sim.step();
  const auto& s = sim.state();
  const double v = s.base_linear_velocity.head<2>().norm();
  EXPECT_NEAR((v - v1) / 0.2, 9.81 * (std::sin(theta) - 0.4 * std::cos(theta)), 0.05);
  EXPECT_GT(v, 0.3);
  double total = 0;
  for (const auto& f : s.feet) {
    EXPECT_TRUE(f.in_contact);
    EXPECT_NEAR(f.slip_speed, v, 0.02 * v);
    total += f.normal_force;
  }
  // Coulomb sliding: the normal forces carry m g cos(theta), and a = g (sin - mu cos)
  const double m = sim.totalMass();
  EXPECT_NEAR(total, m * 9.81 * std::cos(theta), 0.03 * m * 9.81);
}

class HexapodStanding : public ::testing::Test {
 protected:
  void SetUp() override {
    desc = hexapod_sim_test::loadDesc();
    cfg.spawn_q = hexapod_description::stanceJointPositions(desc, 0.24, 0.23);
    cfg.spawn_position = Eigen::Vector3d(0, 0, 0.26);
  }
  hexapod_description::RobotDescription desc;
  SimConfig cfg;
};

TEST_F(HexapodStanding, StandsStillAndFeetCarryTheWeight) {
  Simulator sim(desc, flatTerrain(), cfg);
  ASSERT_TRUE(sim.setCommand(JointCommandData::hold(cfg.spawn_q, 300.0, 5.0)));
  for (int k = 0; k < 1500; ++k) sim.step();
  const Eigen::Vector3d p0 = sim.state().base_position;
  double fz_min = 1e9, fz_max = 0;
  for (int k = 0; k < 3000; ++k) {
    sim.step();
    double fz = 0;
    for (const auto& f : sim.state().feet) fz += f.normal_force;
    fz_min = std::min(fz_min, fz);
    fz_max = std::max(fz_max, fz);
  }
  const auto& s = sim.state();
  EXPECT_LT((s.base_position - p0).norm(), 1e-3);
  EXPECT_NEAR(s.base_position.z(), 0.25, 0.01);  // nominal height minus the PD sag
  const double weight = sim.totalMass() * 9.81;
  EXPECT_NEAR(fz_min, weight, 0.02 * weight);
  EXPECT_NEAR(fz_max, weight, 0.02 * weight);
  for (size_t f = 0; f < s.feet.size(); ++f) {
    EXPECT_TRUE(s.feet[f].in_contact) << f;
    EXPECT_NEAR(s.feet[f].point.z(), 0.0, 2e-3);
    EXPECT_GT(s.feet[f].normal.z(), 0.99);
    EXPECT_LT(s.feet[f].slip_speed, 1e-3);
    // contact point under the foot centre
    const Eigen::Vector3d c = sim.linkPose(sim.footLinks()[f]).translation();
    EXPECT_LT((s.feet[f].point - (c - Eigen::Vector3d(0, 0, desc.legs[f].foot_radius))).norm(), 3e-3);
  }
  // IMU at rest: specific force = -g in the body frame, no rotation
  EXPECT_LT((s.imu.linear_acceleration - s.base_orientation.inverse() * Eigen::Vector3d(0, 0, 9.81)).norm(), 0.05);
  EXPECT_LT(s.imu.angular_velocity.norm(), 1e-3);
}

TEST_F(HexapodStanding, ActuatorClampsToEffortAndHoldsLastCommand) {
  cfg.spawn_position.z() = 1.0;  // in the air
  Simulator sim(desc, flatTerrain(), cfg);
  JointCommandData c = JointCommandData::hold(cfg.spawn_q, 1000.0, 0.0);
  c.position[1] += 1.0;  // 1000 N m demanded of a 60 N m thigh
  c.effort[0] = 5.0;
  c.kp[0] = 0.0;
  ASSERT_TRUE(sim.setCommand(c));
  for (int k = 0; k < 5; ++k) sim.step();
  EXPECT_DOUBLE_EQ(sim.state().tau[1], sim.jointEffort()[1]);
  EXPECT_NEAR(sim.state().tau[0], 5.0 - c.kd[0] * sim.state().qd[0], 1e-2);
  // no contact in the air
  for (const auto& f : sim.state().feet) EXPECT_FALSE(f.in_contact);
}

TEST_F(HexapodStanding, FreeFallingImuFeelsNoSpecificForce) {
  cfg.spawn_position.z() = 2.0;
  Simulator sim(desc, flatTerrain(), cfg);
  for (int k = 0; k < 200; ++k) sim.step();
  const auto& s = sim.state();
  EXPECT_LT(s.imu.linear_acceleration.norm(), 1e-6);
  EXPECT_NEAR(s.base_linear_velocity.z(), -9.81 * sim.time(), 1e-9);
  EXPECT_NEAR(s.base_position.z(), 2.0 - 0.5 * 9.81 * sim.time() * sim.time(), 1e-3);  // semi-implicit Euler
}

TEST_F(HexapodStanding, BadCommandsAreRejectedAndCounted) {
  Simulator sim(desc, flatTerrain(), cfg);
  const JointCommandData good = JointCommandData::hold(cfg.spawn_q, 100.0, 2.0);
  ASSERT_TRUE(sim.setCommand(good));
  JointCommandData nan = good;
  nan.position[4] = std::nan("");
  std::string why;
  EXPECT_FALSE(sim.setCommand(nan, &why));
  EXPECT_NE(why.find("non-finite"), std::string::npos);
  JointCommandData big = good;
  big.kp[2] = 1e7;
  EXPECT_FALSE(sim.setCommand(big, &why));
  EXPECT_NE(why.find("kp"), std::string::npos);
  JointCommandData shortc = good;
  shortc.kd.resize(3);
  EXPECT_FALSE(sim.setCommand(shortc));
  JointCommandData neg = good;
  neg.kd[0] = -1;
  EXPECT_FALSE(sim.setCommand(neg));
  EXPECT_EQ(sim.rejectedCommands(), 4u);
  EXPECT_EQ(sim.currentCommand().kp, good.kp);  // the last good command stays in force
  EXPECT_THROW(sim.resetRobot(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Constant(18, std::nan(""))), SimError);
  EXPECT_THROW(sim.resetRobot(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(5)), SimError);
}

TEST_F(HexapodStanding, ExplodingStateStopsWithAnError) {
  // A numerical blow-up injected through the one input the core does not validate; also with the implicit
  // Coulomb joint friction, which meets the broken state inside Bullet's step.
  cfg.gravity = Eigen::Vector3d(0, 0, std::nan(""));
  for (double coulomb : {0.0, 0.6}) {
    cfg.actuators.coulomb_friction = coulomb;
    Simulator sim(desc, flatTerrain(-100.0), cfg);
    bool thrown = false;
    for (int k = 0; k < 100 && !thrown; ++k) {
      try {
        sim.step();
      } catch (const SimError& e) {
        thrown = true;
        EXPECT_NE(std::string(e.what()).find("tick"), std::string::npos) << e.what();
      }
    }
    EXPECT_TRUE(thrown) << coulomb;
    EXPECT_TRUE(sim.failed()) << coulomb;
    EXPECT_THROW(sim.step(), SimError);  // refuses to continue
  }
}

TEST_F(HexapodStanding, StandsOnStripsToo) {
  cfg.spawn_position = Eigen::Vector3d(0, 0, 0.26);
  Simulator sim(desc, loadTerrainFile(hexapod_sim_test::terrainPath("strips")), cfg);
  ASSERT_TRUE(sim.setCommand(JointCommandData::hold(cfg.spawn_q, 300.0, 5.0)));
  for (int k = 0; k < 1500; ++k) sim.step();
  const Eigen::Vector3d p0 = sim.state().base_position;
  for (int k = 0; k < 2000; ++k) sim.step();
  EXPECT_LT((sim.state().base_position - p0).norm(), 1e-3);
}

TEST(NominalStance, SpawnedFeetLandWhereAsked) {
  // hexapod_description::stanceJointPositions spawned into Bullet: the foot links of the imported
  // multibody sit 0.24 m out from each hip yaw axis and 0.23 m below the hip.
  const auto desc = hexapod_sim_test::loadDesc();
  SimConfig cfg;
  cfg.fixed_base = true;
  cfg.spawn_above_terrain = false;
  cfg.spawn_position = Eigen::Vector3d(0.3, -0.2, 1.0);
  cfg.spawn_yaw = 0.4;
  cfg.spawn_q = hexapod_description::stanceJointPositions(desc, 0.24, 0.23);
  Simulator sim(desc, flatTerrain(-5.0), cfg);
  const Eigen::Isometry3d base = sim.linkPose(desc.base_link);
  for (const auto& leg : desc.legs) {
    const Eigen::Vector3d d = base.inverse() * sim.linkPose(leg.foot_link).translation() - leg.hip_position;
    EXPECT_NEAR(d.head<2>().norm(), 0.24, 1e-9) << leg.name;
    EXPECT_NEAR(d.z(), -0.23, 1e-9) << leg.name;
  }
  EXPECT_THROW(hexapod_description::stanceJointPositions(desc, 2.0, 0.23), hexapod_description::DescriptionError);
}

TEST(SimConfigValidation, BadValuesAreRejectedWithTheirName) {
  const auto desc = hexapod_sim_test::loadDesc();
  auto rejected = [&](const SimConfig& bad) {  // the constructor validates
    return hexapod_sim_test::rejectedParameter([&] { Simulator sim(desc, flatTerrain(), bad); });
  };
  const std::vector<std::pair<std::function<void(SimConfig&)>, std::string>> cases = {
      {[](SimConfig& c) { c.dt = 0.0; }, "SimConfig.dt = 0"},
      {[](SimConfig& c) { c.substeps = 0; }, "SimConfig.substeps = 0"},
      {[](SimConfig& c) { c.foot_friction = -0.5; }, "SimConfig.foot_friction = -0.5"},
      {[](SimConfig& c) { c.restitution = 2.0; }, "SimConfig.restitution = 2"},
      {[](SimConfig& c) { c.solver_iterations = 0; }, "SimConfig.solver_iterations = 0"},
      {[](SimConfig& c) { c.spawn_position.y() = std::nan(""); }, "SimConfig.spawn_position[1] = nan"},
      {[](SimConfig& c) { c.max_kd = -1.0; }, "SimConfig.max_kd = -1"},
      {[](SimConfig& c) { c.contact_distance = -1e-3; }, "SimConfig.contact_distance = -0.001"},
      {[&](SimConfig& c) {
         c.spawn_q = hexapod_description::stanceJointPositions(desc, 0.24, 0.23);
         c.spawn_q[7] = std::numeric_limits<double>::infinity();
       },
       "SimConfig.spawn_q[7] = inf"},
  };
  for (const auto& [change, expected] : cases) {
    SimConfig c;
    change(c);
    EXPECT_EQ(rejected(c), expected);
  }
  EXPECT_EQ(rejected(SimConfig()), "accepted");
}

TEST_F(HexapodStanding, SubstepsStabiliseStiffJointDamping) {
  // With the torque held over a 1 ms step there is no rotor inertia to absorb kd: kd = 12 N m s/rad
  // on the light distal links chatters at 1 substep and is quiet when the PD is re-evaluated at 4.
  auto chatter = [&](int substeps) {
    SimConfig c = cfg;
    c.fixed_base = true;
    c.substeps = substeps;
    c.spawn_position.z() = 1.0;
    Simulator sim(desc, flatTerrain(), c);
    EXPECT_TRUE(sim.setCommand(JointCommandData::hold(c.spawn_q, 100.0, 12.0)));
    double m = 0;
    for (int k = 0; k < 2000; ++k) {
      sim.step();
      if (k > 1000) m = std::max(m, sim.state().qd.cwiseAbs().maxCoeff());
    }
    EXPECT_NEAR(sim.time(), 2.0, 1e-9);  // substeps do not change the tick length
    return m;
  };
  EXPECT_GT(chatter(1), 1.0);
  EXPECT_LT(chatter(4), 1e-2);
}

TEST_F(HexapodStanding, IdenticalInputsGiveIdenticalRuns) {
  auto run = [&]() {
    Simulator sim(desc, loadTerrainFile(hexapod_sim_test::terrainPath("random_blocks")), cfg);
    JointCommandData c = JointCommandData::hold(cfg.spawn_q, 200.0, 4.0);
    for (int k = 0; k < 1500; ++k) {
      c.position[1] = cfg.spawn_q[1] + 0.3 * std::sin(0.01 * k);
      sim.setCommand(c);
      sim.step();
    }
    return sim.state();
  };
  const SimState a = run(), b = run();
  EXPECT_EQ(a.base_position, b.base_position);
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.qd, b.qd);
}
