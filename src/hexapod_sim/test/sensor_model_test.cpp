// SensorModel against the truth it is given (noise levels, white-noise density by the std of block means,
// biases, determinism, encoder quantisation, finite-difference velocity, torque noise, the ideal profile),
// the accelerometer's specific force against the body's own motion, and the actuator model (torque lag
// fitted from SimState::tau, transport delay, Coulomb stiction, viscous friction) against analytic
// single-joint dynamics.
#include "test_util.h"

#include <hexapod_sim/sensor_model.h>
#include <hexapod_sim/simulator.h>

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

using namespace hexapod_sim;
using hexapod_sim_test::boxUrdf;
using hexapod_sim_test::writeTemp;

namespace {

constexpr double kDt = 1e-3;

/// A truth state of n joints at tick k with given angles, rates and torques, level and at rest otherwise.
SimState truthState(uint64_t k, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& tau) {
  SimState s;
  s.tick = k;
  s.time = k * kDt;
  s.q = q;
  s.qd = qd;
  s.tau = tau;
  s.imu.angular_velocity = Eigen::Vector3d(0.1, -0.2, 0.3);
  s.imu.linear_acceleration = Eigen::Vector3d(0.5, -0.4, 9.81);
  return s;
}

double stdOf(const std::vector<double>& x) {
  double m = 0;
  for (double v : x) m += v;
  m /= x.size();
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / (x.size() - 1));
}

SensorProfile noWalk() {
  SensorProfile p = SensorProfile::realistic();
  p.imu.gyro_bias_walk = 0;
  p.imu.accel_bias_walk = 0;
  return p;
}

/// Single hinge about y at the world, bob of mass 1 kg with its COM 0.5 m below (I about the pivot 0.26 kg m^2).
std::string pendulumUrdf() {
  return writeTemp(
      "<robot name='p'><link name='world_anchor'><inertial><mass value='1'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' "
      "iyz='0' izz='1'/></inertial></link><link name='bob'><inertial><origin xyz='0 0 -0.5'/><mass value='1'/>"
      "<inertia ixx='0.01' ixy='0' ixz='0' iyy='0.01' iyz='0' izz='0.01'/></inertial>"
      "<collision><origin xyz='0 0 -0.5'/><geometry><sphere radius='0.01'/></geometry></collision></link>"
      "<joint name='hinge' type='continuous'><parent link='world_anchor'/><child link='bob'/><axis xyz='0 1 0'/>"
      "<origin xyz='0 0 2'/><limit effort='40' velocity='100'/></joint></robot>",
      ".urdf");
}
constexpr double kPendulumInertia = 0.01 + 1.0 * 0.5 * 0.5;

SimConfig pendulumConfig(const ActuatorConfig& act, bool gravity) {
  SimConfig cfg;
  cfg.fixed_base = true;
  cfg.spawn_above_terrain = false;
  cfg.spawn_position = Eigen::Vector3d::Zero();
  cfg.spawn_q = Eigen::VectorXd::Zero(1);
  if (!gravity) cfg.gravity = Eigen::Vector3d::Zero();
  cfg.actuators = act;
  return cfg;
}

JointCommandData effortCommand(double tau) {
  JointCommandData c = JointCommandData::hold(Eigen::VectorXd::Zero(1), 0.0, 0.0);
  c.effort[0] = tau;
  return c;
}

}  // namespace

// ------------------------------------------------------------------------------------------ profiles

TEST(SensorProfile, RealisticValuesAreTheIssuesFigures) {
  const SensorProfile p = SensorProfile::realistic();
  EXPECT_EQ(p.name, "realistic");
  EXPECT_NEAR(p.imu.gyro_noise_density, 0.014 * M_PI / 180, 1e-12);
  EXPECT_NEAR(p.imu.accel_noise_density, 175e-6 * 9.80665, 1e-12);
  EXPECT_NEAR(p.imu.gyro_bias_max, 0.3 * M_PI / 180, 1e-12);
  EXPECT_FALSE(p.imu.provides_orientation);
  EXPECT_EQ(p.encoders.bits_per_turn, 14);
  EXPECT_TRUE(p.encoders.finite_difference_velocity);
  EXPECT_DOUBLE_EQ(p.effort_noise, 0.02);
  EXPECT_DOUBLE_EQ(p.actuators.time_constant, 0.003);
  EXPECT_EQ(p.actuators.delay_ticks, 1);
  EXPECT_GT(p.actuators.coulomb_friction, 0);
  EXPECT_GT(p.actuators.viscous_friction, 0);
  EXPECT_TRUE(SensorProfile::ideal().actuators.ideal());
  EXPECT_EQ(SensorProfile::byName("ideal").name, "ideal");
  EXPECT_EQ(SensorProfile::byName("realistic").name, "realistic");
}

TEST(SensorProfile, BadValuesAreRejectedWithTheirName) {
  using hexapod_sim_test::rejectedParameter;
  EXPECT_EQ(rejectedParameter([] { SensorProfile::byName("perfect", "/bullet_sim/sensors/profile"); }),
            "/bullet_sim/sensors/profile = \"perfect\"");
  SensorProfile p = SensorProfile::realistic();
  p.imu.gyro_noise_density = -1;
  EXPECT_EQ(rejectedParameter([&] { p.validate(); }), "SensorProfile.imu.gyro_noise_density = -1");
  p = SensorProfile::realistic();
  p.encoders.velocity_window_ticks = 0;
  EXPECT_EQ(rejectedParameter([&] { p.validate(); }), "SensorProfile.encoders.velocity_window_ticks = 0");
  p = SensorProfile::realistic();
  p.actuators.delay_ticks = -1;
  EXPECT_EQ(rejectedParameter([&] { p.validate(); }), "ActuatorConfig.delay_ticks = -1");
  SimConfig cfg;
  cfg.actuators.time_constant = std::nan("");
  EXPECT_EQ(rejectedParameter([&] { cfg.validate(); }), "ActuatorConfig.time_constant = nan");
}

// ------------------------------------------------------------------------------------------ sensor model

TEST(SensorModel, IdealProfileIsExactTruth) {
  const int n = 3;
  SensorModel m(SensorProfile::ideal(), Eigen::VectorXd::Constant(n, 40.0), kDt, 5);
  for (uint64_t k = 0; k < 50; ++k) {
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(n, 0.123456789 + 0.01 * k);
    const SimState s = truthState(k, q, Eigen::VectorXd::Constant(n, 10.0), Eigen::VectorXd::Constant(n, -3.3));
    const auto d = m.measure(s);
    EXPECT_EQ(d.tick, k);
    EXPECT_DOUBLE_EQ(d.stamp, s.time);
    EXPECT_TRUE(d.imu_valid);
    EXPECT_EQ(d.q, s.q);
    EXPECT_EQ(d.qd, s.qd);
    EXPECT_EQ(d.tau, s.tau);
    EXPECT_EQ(d.gyro, s.imu.angular_velocity);
    EXPECT_EQ(d.accel, s.imu.linear_acceleration);
  }
  EXPECT_EQ(m.gyroBias(), Eigen::Vector3d::Zero());
  EXPECT_EQ(m.accelBias(), Eigen::Vector3d::Zero());
}

TEST(SensorModel, ImuWhiteNoiseHasTheDatasheetDensity) {
  SensorModel m(noWalk(), Eigen::VectorXd::Constant(1, 40.0), kDt, 11);
  const double sg = 0.014 * M_PI / 180 / std::sqrt(kDt), sa = 175e-6 * 9.80665 / std::sqrt(kDt);
  EXPECT_NEAR(m.gyroSigma(), sg, 1e-12);
  EXPECT_NEAR(m.accelSigma(), sa, 1e-12);
  const int N = 40000, M = 100;  // samples; block length for the std of the block means
  std::vector<std::vector<double>> g(3), a(3), gm(3), am(3);
  Eigen::Vector3d gsum = Eigen::Vector3d::Zero(), asum = Eigen::Vector3d::Zero();
  const SimState s0 = truthState(0, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
  for (int k = 0; k < N; ++k) {
    SimState s = s0;
    s.tick = k;
    const auto d = m.measure(s);
    const Eigen::Vector3d eg = d.gyro - s.imu.angular_velocity - m.gyroBias();
    const Eigen::Vector3d ea = d.accel - s.imu.linear_acceleration - m.accelBias();
    gsum += eg;
    asum += ea;
    for (int i = 0; i < 3; ++i) {
      g[i].push_back(eg[i]);
      a[i].push_back(ea[i]);
    }
    if ((k + 1) % M == 0) {
      for (int i = 0; i < 3; ++i) {
        gm[i].push_back(gsum[i] / M);
        am[i].push_back(asum[i] / M);
      }
      gsum.setZero();
      asum.setZero();
    }
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(stdOf(g[i]), sg, 0.02 * sg);  // 40000 samples: std of the std ~0.4 %
    EXPECT_NEAR(stdOf(a[i]), sa, 0.02 * sa);
    // white: the mean of M samples has std sigma / sqrt(M), i.e. density / sqrt(M dt) (400 blocks: ~4 %)
    EXPECT_NEAR(stdOf(gm[i]), sg / std::sqrt(M), 0.15 * sg / std::sqrt(M));
    EXPECT_NEAR(stdOf(am[i]), sa / std::sqrt(M), 0.15 * sa / std::sqrt(M));
  }
}

TEST(SensorModel, BiasesAreWithinBoundsConstantPerSeedAndRecoveredByAveraging) {
  const SensorProfile p = noWalk();
  Eigen::Vector3d max_seen = Eigen::Vector3d::Zero();
  for (uint64_t seed = 0; seed < 200; ++seed) {
    SensorModel m(p, Eigen::VectorXd::Constant(1, 40.0), kDt, seed);
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(std::abs(m.gyroBias()[k]), p.imu.gyro_bias_max);
      EXPECT_LE(std::abs(m.accelBias()[k]), p.imu.accel_bias_max);
      max_seen[k] = std::max(max_seen[k], std::abs(m.gyroBias()[k]));
    }
    SensorModel again(p, Eigen::VectorXd::Constant(1, 40.0), kDt, seed);
    EXPECT_EQ(m.gyroBias(), again.gyroBias());
    EXPECT_EQ(m.accelBias(), again.accelBias());
  }
  for (int k = 0; k < 3; ++k) EXPECT_GT(max_seen[k], 0.9 * p.imu.gyro_bias_max);  // uniform over the range
  SensorModel a(p, Eigen::VectorXd::Constant(1, 40.0), kDt, 1), b(p, Eigen::VectorXd::Constant(1, 40.0), kDt, 2);
  EXPECT_NE(a.gyroBias(), b.gyroBias());

  // a stationary IMU's mean output minus the truth is the bias (no walk: constant over the run)
  const Eigen::Vector3d b0 = a.gyroBias();
  Eigen::Vector3d mg = Eigen::Vector3d::Zero(), ma = Eigen::Vector3d::Zero();
  const int N = 20000;
  SimState s = truthState(0, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
  for (int k = 0; k < N; ++k) {
    const auto d = a.measure(s);
    mg += (d.gyro - s.imu.angular_velocity) / N;
    ma += (d.accel - s.imu.linear_acceleration) / N;
  }
  EXPECT_EQ(a.gyroBias(), b0);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(mg[k], b0[k], 4 * a.gyroSigma() / std::sqrt(N));
    EXPECT_NEAR(ma[k], a.accelBias()[k], 4 * a.accelSigma() / std::sqrt(N));
  }
}

TEST(SensorModel, BiasRandomWalkHasItsRate) {
  // over T seconds the walk spreads the bias by walk * sqrt(T) (std over many seeds)
  const SensorProfile p = SensorProfile::realistic();
  const int ticks = 4000, seeds = 200;
  std::vector<double> dg, da;
  SimState s = truthState(0, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
  for (int seed = 0; seed < seeds; ++seed) {
    SensorModel m(p, Eigen::VectorXd::Constant(1, 40.0), kDt, 1000 + seed);
    const Eigen::Vector3d g0 = m.gyroBias(), a0 = m.accelBias();
    for (int k = 0; k < ticks; ++k) m.measure(s);
    dg.push_back(m.gyroBias().x() - g0.x());
    da.push_back(m.accelBias().y() - a0.y());
  }
  const double T = ticks * kDt;
  EXPECT_NEAR(stdOf(dg), p.imu.gyro_bias_walk * std::sqrt(T), 0.2 * p.imu.gyro_bias_walk * std::sqrt(T));
  EXPECT_NEAR(stdOf(da), p.imu.accel_bias_walk * std::sqrt(T), 0.2 * p.imu.accel_bias_walk * std::sqrt(T));
}

TEST(SensorModel, SameSeedSameSequenceOtherSeedOther) {
  const SensorProfile p = SensorProfile::realistic();
  SensorModel a(p, Eigen::VectorXd::Constant(2, 40.0), kDt, 42), b(p, Eigen::VectorXd::Constant(2, 40.0), kDt, 42),
      c(p, Eigen::VectorXd::Constant(2, 40.0), kDt, 43);
  bool differs = false;
  for (uint64_t k = 0; k < 200; ++k) {
    const SimState s = truthState(k, Eigen::VectorXd::Constant(2, 0.01 * k), Eigen::VectorXd::Constant(2, 10.0),
                                  Eigen::VectorXd::Constant(2, 5.0));
    const auto da = a.measure(s), db = b.measure(s), dc = c.measure(s);
    EXPECT_EQ(da.gyro, db.gyro);
    EXPECT_EQ(da.accel, db.accel);
    EXPECT_EQ(da.tau, db.tau);
    EXPECT_EQ(da.q, db.q);
    EXPECT_EQ(da.qd, db.qd);
    differs = differs || da.gyro != dc.gyro;
  }
  EXPECT_TRUE(differs);
}

TEST(SensorModel, EncoderQuantisesTo14BitsPerTurn) {
  SensorModel m(SensorProfile::realistic(), Eigen::VectorXd::Constant(1, 40.0), kDt, 3);
  const double step = 2 * M_PI / 16384.0;
  EXPECT_NEAR(m.encoderStep(), step, 1e-15);
  std::set<long> codes;
  const int samples = static_cast<int>(3 * 5.4 / step);  // three samples per step
  for (int k = 0; k < samples; ++k) {
    const double q = -2.7 + 5.4 * k / samples;
    const auto d = m.measure(truthState(k, Eigen::VectorXd::Constant(1, q), Eigen::VectorXd::Zero(1),
                                        Eigen::VectorXd::Zero(1)));
    EXPECT_LE(std::abs(d.q[0] - q), 0.5 * step + 1e-12);
    const double code = d.q[0] / step;
    EXPECT_NEAR(code, std::round(code), 1e-6);
    codes.insert(std::lround(code));
  }
  // the 5.4 rad sweep passes every code once
  EXPECT_NEAR(static_cast<double>(codes.size()), 5.4 / step, 2.0);
}

TEST(SensorModel, FiniteDifferenceVelocityFollowsAMovingJoint) {
  // q = A sin(w t): the driver's velocity (window N) is the mean slope over the last N ticks, i.e. the
  // true velocity N/2 ticks ago, within the quantisation resolution step / (N dt)
  const SensorProfile p = SensorProfile::realistic();
  const int N = p.encoders.velocity_window_ticks;
  SensorModel m(p, Eigen::VectorXd::Constant(1, 40.0), kDt, 3);
  const double A = 0.8, w = 2 * M_PI * 1.5;
  double sq = 0, sq_delay = 0;
  int count = 0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * kDt;
    const auto d = m.measure(truthState(k, Eigen::VectorXd::Constant(1, A * std::sin(w * t)),
                                        Eigen::VectorXd::Constant(1, A * w * std::cos(w * t)), Eigen::VectorXd::Zero(1)));
    if (k == 0) {
      EXPECT_EQ(d.qd[0], 0.0);  // no history yet: a driver reports 0
    }
    if (k < N) continue;
    const double truth_delayed = A * w * std::cos(w * (t - 0.5 * N * kDt));
    EXPECT_LE(std::abs(d.qd[0] - truth_delayed), m.encoderStep() / (N * kDt) + 1e-3) << k;
    sq += std::pow(d.qd[0] - A * w * std::cos(w * t), 2);
    sq_delay += std::pow(d.qd[0] - truth_delayed, 2);
    ++count;
  }
  EXPECT_LT(std::sqrt(sq_delay / count), 0.5 * m.encoderStep() / (N * kDt));
  // against the undelayed truth: the N/2-tick delay costs A w^2 (N dt / 2) / sqrt(2) RMS (0.1 rad/s here)
  EXPECT_LT(std::sqrt(sq / count), 1.1 * A * w * w * 0.5 * N * kDt / std::sqrt(2.0) + 0.5 * m.encoderStep() / (N * kDt));
  // reset: the history is gone, the epoch advances
  EXPECT_EQ(m.epoch(), 0u);
  m.reset();
  EXPECT_EQ(m.epoch(), 1u);
  const auto d = m.measure(truthState(5000, Eigen::VectorXd::Constant(1, 0.3), Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1)));
  EXPECT_EQ(d.qd[0], 0.0);
  EXPECT_EQ(d.epoch, 1u);
}

TEST(SensorModel, EffortNoiseIsTwoPercentOfEachLimit) {
  Eigen::VectorXd limits(3);
  limits << 40.0, 60.0, 60.0;
  SensorModel m(SensorProfile::realistic(), limits, kDt, 9);
  std::vector<std::vector<double>> e(3);
  for (int k = 0; k < 20000; ++k) {
    const auto d = m.measure(truthState(k, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), Eigen::VectorXd::Constant(3, 7.0)));
    for (int i = 0; i < 3; ++i) e[i].push_back(d.tau[i] - 7.0);
  }
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(stdOf(e[i]), 0.02 * limits[i], 0.03 * 0.02 * limits[i]);
}

// ------------------------------------------------------------------------------------------ specific force

TEST(Accelerometer, RestingBodyFeelsMinusGravityInItsFrame) {
  const std::string urdf = writeTemp(boxUrdf(0.3, 0.2, 0.1, 2.0), ".urdf");
  SimConfig cfg;
  cfg.spawn_position = Eigen::Vector3d(0, 0, 0.051);
  cfg.spawn_yaw = 0.7;
  Simulator sim(urdf, {}, {}, flatTerrain(), cfg);
  for (int k = 0; k < 500; ++k) sim.step();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int k = 0; k < 500; ++k) {
    sim.step();
    mean += sim.state().imu.linear_acceleration / 500;
  }
  EXPECT_LT((mean - Eigen::Vector3d(0, 0, 9.81)).norm(), 0.02) << mean.transpose();
}

TEST(Accelerometer, SpecificForceIntegratesToTheVelocityChangeThroughATouchdown) {
  // A tilted box dropped 0.2 m: free fall (f ~ 0), the impact (f >> g) and rest (f = -g). Integrated in
  // odom, R f + g over the run equals the change of the body's velocity (its origin is the IMU's).
  const std::string urdf = writeTemp(boxUrdf(0.3, 0.2, 0.1, 2.0), ".urdf");
  SimConfig cfg;
  cfg.spawn_position = Eigen::Vector3d(0, 0, 0.3);
  Simulator sim(urdf, {}, {}, flatTerrain(), cfg);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(0, 0, 0.3);
  sim.resetRobot(pose);
  const Eigen::Vector3d v0 = sim.state().base_linear_velocity;
  Eigen::Vector3d integral = Eigen::Vector3d::Zero();
  double peak = 0, free_fall_max = 0;
  for (int k = 0; k < 600; ++k) {
    sim.step();
    const auto& s = sim.state();
    const Eigen::Vector3d f = s.imu.linear_acceleration;
    integral += (s.base_orientation * f + cfg.gravity) * cfg.dt;
    peak = std::max(peak, f.norm());
    if (k > 2 && k < 100) free_fall_max = std::max(free_fall_max, f.norm());  // still in the air (0.2 s fall)
    EXPECT_LT((integral - (s.base_linear_velocity - v0)).norm(), 1e-6) << k;
  }
  EXPECT_LT(free_fall_max, 1e-3);
  EXPECT_GT(peak, 3 * 9.81);  // the touchdown impact reaches the accelerometer
  EXPECT_LT(sim.state().base_linear_velocity.norm(), 0.05);
}

// ------------------------------------------------------------------------------------------ actuators

TEST(Actuators, TorqueLagHasTheConfiguredTimeConstant) {
  for (int substeps : {1, 4}) {
    ActuatorConfig act;
    act.time_constant = 0.003;
    SimConfig cfg = pendulumConfig(act, false);
    cfg.substeps = substeps;
    Simulator sim(pendulumUrdf(), {}, {}, flatTerrain(-10.0), cfg);
    ASSERT_TRUE(sim.setCommand(effortCommand(5.0)));
    // least-squares fit of ln(1 - tau / tau0) = -t / T through the origin over the first 15 ms
    double num = 0, den = 0;
    for (int k = 1; k <= 15; ++k) {
      sim.step();
      const double tau = sim.state().tau[0], t = k * cfg.dt;
      ASSERT_LT(tau, 5.0);
      ASSERT_GT(tau, 0.0);
      const double y = std::log(1.0 - tau / 5.0);
      num += t * y;
      den += t * t;
    }
    EXPECT_NEAR(-den / num, 0.003, 1e-9) << substeps << " substeps";
  }
  // no lag: the torque is there at the next tick
  Simulator ideal(pendulumUrdf(), {}, {}, flatTerrain(-10.0), pendulumConfig(ActuatorConfig(), false));
  ASSERT_TRUE(ideal.setCommand(effortCommand(5.0)));
  ideal.step();
  EXPECT_DOUBLE_EQ(ideal.state().tau[0], 5.0);
}

TEST(Actuators, CommandTakesEffectExactlyDelayTicksLate) {
  for (int delay : {0, 1, 3}) {
    ActuatorConfig act;
    act.delay_ticks = delay;
    Simulator sim(pendulumUrdf(), {}, {}, flatTerrain(-10.0), pendulumConfig(act, false));
    for (int k = 0; k < 10; ++k) sim.step();
    ASSERT_TRUE(sim.setCommand(effortCommand(2.0)));  // answers the state of tick 10
    int first = -1;
    for (int k = 0; k < 10 && first < 0; ++k) {
      sim.step();
      if (sim.state().tau[0] != 0.0) first = static_cast<int>(sim.tick());
    }
    EXPECT_EQ(first, 11 + delay) << delay;
    EXPECT_EQ(sim.appliedCommand().effort[0], 2.0);
  }
}

TEST(Actuators, CoulombFrictionHoldsBelowItsLevelAndBrakesAboveIt) {
  ActuatorConfig act;
  act.coulomb_friction = 0.6;
  {
    Simulator sim(pendulumUrdf(), {}, {}, flatTerrain(-10.0), pendulumConfig(act, false));
    ASSERT_TRUE(sim.setCommand(effortCommand(0.5)));
    for (int k = 0; k < 1000; ++k) sim.step();
    EXPECT_LT(std::abs(sim.state().q[0]), 1e-6);
    EXPECT_LT(std::abs(sim.state().qd[0]), 1e-6);
    EXPECT_DOUBLE_EQ(sim.state().tau[0], 0.5);  // the motor torque, before friction
  }
  {
    Simulator sim(pendulumUrdf(), {}, {}, flatTerrain(-10.0), pendulumConfig(act, false));
    ASSERT_TRUE(sim.setCommand(effortCommand(1.6)));
    for (int k = 0; k < 500; ++k) sim.step();
    // net torque 1.6 - 0.6 = 1.0 N m: qd = t / I
    EXPECT_NEAR(sim.state().qd[0], 1.0 / kPendulumInertia * 0.5, 0.01 * 0.5 / kPendulumInertia);
  }
  {  // without friction the same small torque turns the joint
    Simulator sim(pendulumUrdf(), {}, {}, flatTerrain(-10.0), pendulumConfig(ActuatorConfig(), false));
    ASSERT_TRUE(sim.setCommand(effortCommand(0.5)));
    for (int k = 0; k < 1000; ++k) sim.step();
    EXPECT_NEAR(sim.state().qd[0], 0.5 / kPendulumInertia, 0.01 * 0.5 / kPendulumInertia);
  }
}

TEST(Actuators, ViscousFrictionSlowsAsCTimesVelocity) {
  // I qdd = tau0 - c qd: qd(t) = tau0 / c (1 - exp(-c t / I))
  ActuatorConfig act;
  act.viscous_friction = 0.5;
  Simulator sim(pendulumUrdf(), {}, {}, flatTerrain(-10.0), pendulumConfig(act, false));
  const double tau0 = 1.0, c = 0.5;
  ASSERT_TRUE(sim.setCommand(effortCommand(tau0)));
  for (int k = 1; k <= 3000; ++k) {
    sim.step();
    if (k % 500 == 0) {
      const double t = k * 1e-3;
      const double expected = tau0 / c * (1 - std::exp(-c * t / kPendulumInertia));
      EXPECT_NEAR(sim.state().qd[0], expected, 0.01 * expected) << t;
    }
  }
}

TEST(Actuators, HexapodStandsOnRealisticActuatorsAsOnIdealOnes) {
  // same spawn, same hold command: lag, delay and friction change the transient, not where it settles
  const auto desc = hexapod_sim_test::loadDesc();
  SimConfig a;
  a.spawn_q = hexapod_description::stanceJointPositions(desc, 0.24, 0.23);
  SimConfig b = a;
  b.actuators = SensorProfile::realistic().actuators;
  Simulator sa(desc, flatTerrain(), a), sb(desc, flatTerrain(), b);
  const auto hold = JointCommandData::hold(a.spawn_q, 150.0, 3.0);
  ASSERT_TRUE(sa.setCommand(hold));
  ASSERT_TRUE(sb.setCommand(hold));
  for (int k = 0; k < 1500; ++k) {
    sa.step();
    sb.step();
  }
  EXPECT_NEAR(sb.state().base_position.z(), sa.state().base_position.z(), 0.01);
  EXPECT_LT(sb.state().base_linear_velocity.norm(), 1e-2);
  // 0.6 N m of friction against kp = 150: at most 4 mrad of joint error more than the ideal actuators
  EXPECT_LT((sb.state().q - sa.state().q).cwiseAbs().maxCoeff(), 0.6 / 150.0 + 1e-3);
  // the feet carry the weight: the contacts' share of the joint friction is in the reported loads
  double fz = 0, fz_motor = 0;
  for (const auto& f : sb.state().feet) fz += f.normal_force;
  const double weight = sb.totalMass() * 9.81;
  EXPECT_NEAR(fz, weight, 0.02 * weight);
  SimConfig c = b;
  c.actuators.coulomb_solver = CoulombSolver::kBulletMotor;
  Simulator sc(desc, flatTerrain(), c);
  ASSERT_TRUE(sc.setCommand(hold));
  for (int k = 0; k < 1500; ++k) sc.step();
  for (const auto& f : sc.state().feet) fz_motor += f.normal_force;
  EXPECT_NEAR(fz_motor, weight, 0.02 * weight);  // (how six feet share it is statically indeterminate)
}

TEST(Actuators, BulletMotorFrictionNeedsACollisionShapeOnTheMovingLink) {
  // Bullet solves a joint constraint only in a collider's island: a silent no-op would be worse than an error.
  // The implicit friction (the default) acts on the multibody itself and needs no shape.
  const std::string urdf = writeTemp(
      "<robot name='p'><link name='a'><inertial><mass value='1'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' "
      "izz='1'/></inertial></link><link name='b'><inertial><mass value='1'/><inertia ixx='0.01' ixy='0' ixz='0' "
      "iyy='0.01' iyz='0' izz='0.01'/></inertial></link><joint name='j' type='continuous'><parent link='a'/>"
      "<child link='b'/><axis xyz='0 1 0'/></joint></robot>",
      ".urdf");
  ActuatorConfig act;
  act.coulomb_friction = 0.5;
  act.coulomb_solver = CoulombSolver::kBulletMotor;
  try {
    Simulator sim(urdf, {}, {}, flatTerrain(-10.0), pendulumConfig(act, false));
    FAIL() << "expected SimError";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("'b'"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(Simulator(urdf, {}, {}, flatTerrain(-10.0), pendulumConfig(ActuatorConfig(), false)));
  act.coulomb_solver = CoulombSolver::kImplicit;
  Simulator sim(urdf, {}, {}, flatTerrain(-10.0), pendulumConfig(act, false));
  ASSERT_TRUE(sim.setCommand(effortCommand(0.4)));
  for (int k = 0; k < 500; ++k) sim.step();
  EXPECT_EQ(sim.state().qd[0], 0.0);  // 0.4 < 0.5 N m: held (I about the axis 0.01 kg m^2)
  ASSERT_TRUE(sim.setCommand(effortCommand(0.6)));
  for (int k = 0; k < 500; ++k) sim.step();
  EXPECT_NEAR(sim.state().qd[0], 0.1 / 0.01 * 0.5, 1e-9);
}

// The implicit Coulomb friction against analytic mechanics of one joint of known inertia (the pendulum
// without gravity, I = 0.26 kg m^2 about its hinge).

TEST(Actuators, KineticFrictionDeceleratesAJointAtCOverIAndStopsItDead) {
  ActuatorConfig act;
  act.coulomb_friction = 0.6;
  Simulator sim(pendulumUrdf(), {}, {}, flatTerrain(-10.0), pendulumConfig(act, false));
  ASSERT_TRUE(sim.setCommand(effortCommand(1.6)));  // spin up: net 1.0 N m for 0.3 s
  for (int k = 0; k < 300; ++k) sim.step();
  const double qd0 = sim.state().qd[0], h = 1e-3, decel = 0.6 / kPendulumInertia;
  EXPECT_NEAR(qd0, 0.3 / kPendulumInertia, 1e-9);
  EXPECT_NEAR(sim.state().friction_tau[0], -0.6, 1e-12);
  ASSERT_TRUE(sim.setCommand(effortCommand(0.0)));
  // qd_k = qd0 - k h c / I until the step that would reverse it, which ends at exactly 0
  const int stop = static_cast<int>(std::ceil(qd0 / (decel * h)));
  for (int k = 1; k <= stop + 2000; ++k) {
    sim.step();
    const double expected = std::max(0.0, qd0 - k * h * decel);
    ASSERT_NEAR(sim.state().qd[0], expected, 1e-9) << k;
    if (k < stop) {
      ASSERT_NEAR(sim.state().friction_tau[0], -0.6, 1e-9) << k;
    } else if (k > stop) {  // at rest and unloaded: no chatter, no friction torque (round-off only)
      ASSERT_LT(std::abs(sim.state().qd[0]), 1e-15) << k;
      ASSERT_LT(std::abs(sim.state().friction_tau[0]), 1e-12) << k;
    }
  }
}

TEST(Actuators, CoulombFrictionHoldsUpToItsLevelWithoutCreepAndSlipsJustAbove) {
  ActuatorConfig act;
  act.coulomb_friction = 0.6;
  for (double fraction : {0.9, 0.99, -0.999}) {
    Simulator sim(pendulumUrdf(), {}, {}, flatTerrain(-10.0), pendulumConfig(act, false));
    ASSERT_TRUE(sim.setCommand(effortCommand(fraction * 0.6)));
    for (int k = 0; k < 3000; ++k) sim.step();
    // 3 s under the load: not a nanoradian of creep (the goal is < 1 mrad/s), friction = -load exactly
    EXPECT_LT(std::abs(sim.state().q[0]), 1e-9) << fraction;
    EXPECT_EQ(sim.state().qd[0], 0.0) << fraction;
    EXPECT_NEAR(sim.state().friction_tau[0], -fraction * 0.6, 1e-12) << fraction;
  }
  {  // 5 % above: accelerates with the excess, 0.03 N m / I
    Simulator sim(pendulumUrdf(), {}, {}, flatTerrain(-10.0), pendulumConfig(act, false));
    ASSERT_TRUE(sim.setCommand(effortCommand(1.05 * 0.6)));
    for (int k = 0; k < 1000; ++k) sim.step();
    EXPECT_NEAR(sim.state().qd[0], 0.03 / kPendulumInertia * 1.0, 1e-9);
  }
}

namespace {
/// The hexapod floating without gravity far above the ground, its joints driven by a PD towards targets that
/// move (some joints stick, some slide): the joints are coupled through the body and each other.
std::vector<Eigen::VectorXd> floatingHexapodRun(const ActuatorConfig& act, std::vector<Eigen::VectorXd>* friction) {
  const auto desc = hexapod_sim_test::loadDesc();
  SimConfig cfg;
  cfg.gravity = Eigen::Vector3d::Zero();
  cfg.spawn_q = hexapod_description::stanceJointPositions(desc, 0.24, 0.23);
  cfg.actuators = act;
  Simulator sim(desc, flatTerrain(-10.0), cfg);
  std::vector<Eigen::VectorXd> q;
  JointCommandData cmd = JointCommandData::hold(cfg.spawn_q, 3.0, 0.05);
  for (int k = 0; k < 600; ++k) {
    for (int i = 0; i < 18; ++i) cmd.position[i] = cfg.spawn_q[i] + 0.3 * std::sin(0.01 * k * (1 + i % 5) + i);
    EXPECT_TRUE(sim.setCommand(cmd));
    sim.step();
    q.push_back(sim.state().q);
    if (friction) friction->push_back(sim.state().friction_tau);
  }
  return q;
}
}  // namespace

TEST(Actuators, ImplicitFrictionMatchesBulletsJointMotorsOnTheFloatingHexapod) {
  // no contacts: both solve the same LCP of 18 coupled joints (Bullet's by sequential impulses), so the runs
  // agree; the friction matters (a run without it is far off) and both stick and slide occur
  ActuatorConfig act;
  act.coulomb_friction = 0.6;
  std::vector<Eigen::VectorXd> fi, fm;
  const auto implicit = floatingHexapodRun(act, &fi);
  act.coulomb_solver = CoulombSolver::kBulletMotor;
  const auto motor = floatingHexapodRun(act, &fm);
  const auto none = floatingHexapodRun(ActuatorConfig(), nullptr);
  double diff = 0, effect = 0;
  int stuck = 0, sliding = 0;
  for (size_t k = 0; k < implicit.size(); ++k) {
    diff = std::max(diff, (implicit[k] - motor[k]).cwiseAbs().maxCoeff());
    effect = std::max(effect, (implicit[k] - none[k]).cwiseAbs().maxCoeff());
    for (int i = 0; i < 18; ++i) {
      if (std::abs(std::abs(fi[k][i]) - 0.6) < 1e-9) ++sliding;
      else ++stuck;
    }
    EXPECT_LT((fi[k] - fm[k]).cwiseAbs().maxCoeff(), 0.02) << k;
  }
  EXPECT_LT(diff, 1e-5);
  EXPECT_GT(effect, 0.05);
  std::printf("implicit vs Bullet motors: max |dq| %.3g rad; without friction: %.3g rad; %d stuck, %d sliding\n", diff,
              effect, stuck, sliding);
  EXPECT_GT(stuck, 1000);
  EXPECT_GT(sliding, 1000);
}

TEST(SensorModel, DriverVelocityOfASwingingPendulumMatchesTheTruthHalfAWindowAgo) {
  // the simulator's own joint: the finite difference of the 14-bit angles against SimState::qd
  ActuatorConfig act;
  Simulator sim(pendulumUrdf(), {}, {}, flatTerrain(-10.0), pendulumConfig(act, true));
  sim.resetRobot(sim.spawnPose(), Eigen::VectorXd::Constant(1, 0.6));
  ASSERT_TRUE(sim.setCommand(effortCommand(0.0)));
  const SensorProfile p = SensorProfile::realistic();
  const int N = p.encoders.velocity_window_ticks;
  SensorModel m(p, sim.jointEffort(), sim.config().dt, 4);
  std::vector<double> qd_truth;
  double sq = 0, peak = 0;
  int count = 0;
  for (int k = 0; k < 3000; ++k) {
    sim.step();
    const auto d = m.measure(sim.state());
    qd_truth.push_back(sim.state().qd[0]);
    peak = std::max(peak, std::abs(sim.state().qd[0]));
    if (k < N + 1) continue;
    // Bullet integrates semi-implicitly (q[j] = q[j-1] + dt qd[j]): the true slope over [k - N, k] is the
    // mean of qd[k-N+1..k]; the two rounded angles add at most one encoder step
    double mean = 0;
    for (int j = k - N + 1; j <= k; ++j) mean += qd_truth[j];
    mean /= N;
    EXPECT_LE(std::abs(d.qd[0] - mean), m.encoderStep() / (N * sim.config().dt) + 1e-6) << k;
    sq += std::pow(d.qd[0] - mean, 2);
    ++count;
  }
  EXPECT_GT(peak, 1.0);  // it swings
  EXPECT_LT(std::sqrt(sq / count), 0.5 * m.encoderStep() / (N * sim.config().dt));
}

// ------------------------------------------------------------------------------------------ foot switches

TEST(FootSwitch, ThresholdOnTheVerticalLoadWithItsLatency) {
  SensorProfile p = SensorProfile::ideal();
  p.foot_switches.threshold = 10.0;
  p.foot_switches.latency_ticks = 3;
  SensorModel m(p, Eigen::VectorXd::Constant(3, 40.0), kDt, 1);
  auto state = [](uint64_t k, double force, double normal_z) {
    SimState s = truthState(k, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3));
    s.feet.resize(2);
    s.feet[0].in_contact = force > 0;
    s.feet[0].normal_force = force;
    s.feet[0].normal = Eigen::Vector3d(std::sqrt(1 - normal_z * normal_z), 0, normal_z);
    return s;
  };
  // loaded with 30 N from tick 5: the bit rises at tick 5 + 3
  for (uint64_t k = 0; k < 12; ++k) {
    const auto d = m.measure(state(k, k >= 5 ? 30.0 : 0.0, 1.0));
    ASSERT_EQ(d.foot_switch.size(), 2u);
    EXPECT_EQ(d.foot_switch[0], k >= 8 ? 1 : 0) << "tick " << k;
    EXPECT_EQ(d.foot_switch[1], 0);
  }
  // 30 N on a face tilted 80 degrees: 5 N vertical, under the threshold
  SensorModel m2(p, Eigen::VectorXd::Constant(3, 40.0), kDt, 1);
  for (uint64_t k = 0; k < 10; ++k) EXPECT_EQ(m2.measure(state(k, 30.0, std::cos(80.0 * M_PI / 180))).foot_switch[0], 0);
  // disabled: no switches at all
  p.foot_switches.enabled = false;
  SensorModel m3(p, Eigen::VectorXd::Constant(3, 40.0), kDt, 1);
  EXPECT_TRUE(m3.measure(state(0, 30.0, 1.0)).foot_switch.empty());
}

TEST(FootSwitch, NoiseFlipsTheBitNearTheThresholdOnly) {
  SensorProfile p = SensorProfile::realistic();  // 10 N threshold, 2 N noise
  SensorModel m(p, Eigen::VectorXd::Constant(3, 40.0), kDt, 7);
  uint64_t tick = 0;
  auto pressedFraction = [&](double force) {
    int on = 0;
    for (int k = -p.foot_switches.latency_ticks; k < 4000; ++k, ++tick) {  // the first ticks report the last load
      SimState s = truthState(tick, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3));
      s.feet.resize(1);
      s.feet[0].in_contact = true;
      s.feet[0].normal_force = force;
      const int bit = m.measure(s).foot_switch[0];
      if (k >= 0) on += bit;
    }
    return on / 4000.0;
  };
  EXPECT_EQ(pressedFraction(2.0), 0.0);    // 4 sigma below
  EXPECT_EQ(pressedFraction(18.0), 1.0);   // 4 sigma above
  EXPECT_NEAR(pressedFraction(10.0), 0.5, 0.05);  // at the threshold: half the samples
  EXPECT_NEAR(pressedFraction(12.0), 0.841, 0.03);  // one sigma above: Phi(1)
}
