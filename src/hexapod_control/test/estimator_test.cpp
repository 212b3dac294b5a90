// StateEstimator against an independent synthetic truth: an analytic body motion (position and roll,
// pitch, yaw as smooth functions of time), the IMU sampled from it as the simulator samples it (over each
// tick: the mean body rate from the rotation, the specific force from the velocity change) with the noise
// and biases the test injects, and the encoder angles by IK (LegKinematics::inverse) of the feet on the
// ground, which roll without slipping, quantised to 14 bits. The filter only sees SensorData and the stance
// flags.
#include "hexapod_control/leg_kinematics.h"
#include "hexapod_control/state_estimator.h"
#include "test_robot.h"

#include <hexapod_description/validation.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

using hexapod_control::LegKinematics;
using hexapod_control::StateEstimator;
using hexapod_control::test::robot;
using hexapod_description::SensorData;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {
constexpr double kDt = 0.001;
constexpr double kPi = 3.14159265358979323846;
constexpr double kGyroDensity = 2.44e-4;   // [rad/s/sqrt(Hz)] 0.014 deg/s/sqrt(Hz)
constexpr double kAccelDensity = 1.72e-3;  // [m/s^2/sqrt(Hz)] 175 ug/sqrt(Hz)
constexpr double kEncoderStep = 2.0 * kPi / 16384.0;  // 14 bit per turn
constexpr double kBodyHeight = 0.25;       // [m] base_link above the ground
constexpr double kReach = 0.24;            // [m] foot from the hip yaw axis

/// c + A (1 - cos(w tau)) for tau > 0, c before: starts at rest.
struct Wave {
  double c = 0, A = 0, w = 1;
  double x(double tau) const { return tau > 0 ? c + A * (1 - std::cos(w * tau)) : c; }
  double xd(double tau) const { return tau > 0 ? A * w * std::sin(w * tau) : 0; }
};

struct Truth {
  Vector3d p, v;  // odom
  Matrix3d R;     // base_link -> odom
};

Matrix3d rpy(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Vector3d::UnitY()) *
          Eigen::AngleAxisd(r, Vector3d::UnitX()))
      .toRotationMatrix();
}
Vector3d logSO3(const Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// The synthetic robot: stands until t_walk, then walks forward at vx with a tripod gait (period 2 x
/// stance_time) and small body oscillations.
struct Scenario {
  double t_walk = 1.0;       ///< [s]
  double vx = 0.2;           ///< [m/s]
  double ramp = 0.5;         ///< [s] speed ramp
  double stance_time = 0.3;  ///< [s]
  Wave y{0, 0.01, 2 * kPi / 0.6}, z{kBodyHeight, 0.008, 2 * kPi / 0.3};
  Wave roll{0, 0.02, 2 * kPi / 0.6}, pitch{0, 0.015, 2 * kPi / 0.3}, yaw{0, 0.1, 2 * kPi / 4.0};
  double yaw_rate_always = 0.0;  ///< [rad/s] rotation also while "standing" (the moving-init test)
  Vector3d gyro_bias = Vector3d::Zero(), accel_bias = Vector3d::Zero();
  double gyro_density = kGyroDensity, accel_density = kAccelDensity;
  double foot_noise = 0.0;  ///< [m] white kinematic model error added to each foot point before IK
  bool quantise = true;
  /// The sphere feet roll on the ground without slipping (as in the simulator): a stance foot's centre moves
  /// by r (dphi x z) when the foot (rigid with the shank) turns by dphi in the world.
  bool rolling = true;
  bool walk = true;
  // faults
  int slip_leg = -1;
  double slip_start = 0, slip_duration = 0.1;
  Vector3d slip{0.05, 0, 0};
  double late_touchdown = 0.0;  ///< [s] the stance flag rises this long before the foot lands (1 cm higher)
  int glitch_joint = -1;
  double glitch_time = 0;
  double nan_imu_time = -1;
  double imu_gap_start = -1, imu_gap = 0.2;

  double xPos(double tau) const {
    if (!walk || tau <= 0) return 0;
    if (tau < ramp) return vx * (tau / 2 - ramp / (2 * kPi) * std::sin(kPi * tau / ramp));
    return vx * (tau - ramp / 2);
  }
  double xVel(double tau) const {
    if (!walk || tau <= 0) return 0;
    return tau < ramp ? vx * (1 - std::cos(kPi * tau / ramp)) / 2 : vx;
  }
  Matrix3d rot(double t) const {
    const double tau = walk ? t - t_walk : -1;
    return rpy(roll.x(tau), pitch.x(tau), yaw.x(tau) + yaw_rate_always * t);
  }
  Truth truth(double t) const {
    const double tau = walk ? t - t_walk : -1;
    Truth s;
    s.p = Vector3d(xPos(tau), y.x(tau), z.x(tau));
    s.v = Vector3d(xVel(tau), y.xd(tau), z.xd(tau));
    s.R = rot(t);
    return s;
  }
  /// Tripod phase: -1 standing (all feet down), else 0 / 1 = group in stance.
  int phase(double t) const {
    if (!walk || t < t_walk + 0.2) return -1;
    return static_cast<int>(std::floor((t - t_walk - 0.2) / stance_time)) % 2;
  }
};

/// Runs a scenario tick by tick, holding the world feet and producing SensorData.
class Sim {
 public:
  explicit Sim(const Scenario& sc, unsigned seed = 1) : sc_(sc), rng_(seed) {
    for (const auto& leg : robot().legs) kin_.emplace_back(leg);
    const int n = robot().numLegs();
    foot_.resize(n);
    lift_.resize(n);
    target_.resize(n);
    t_lift_.assign(n, 0.0);
    t_down_.assign(n, -1.0);
    foot_rot_.resize(n);
    was_stance_.assign(n, false);
    stance_.assign(n, true);
    for (int i = 0; i < n; ++i) foot_[i] = nominalFoot(i, sc_.truth(0));
  }

  const Scenario& scenario() const { return sc_; }
  double time() const { return k_ * kDt; }
  const Truth& truth() const { return truth_; }
  const std::vector<bool>& stance() const { return stance_; }
  const Vector3d& worldFoot(int i) const { return foot_[i]; }

  /// Advances one tick and returns the sensors for it.
  SensorData step() {
    ++k_;
    const double t = time();
    truth_ = sc_.truth(t);
    // gait: a group entering stance touches down at its foothold for mid-stance
    const int ph = sc_.phase(t);
    const int n = robot().numLegs();
    for (int i = 0; i < n; ++i) {
      const bool in_a = std::find(robot().tripod_groups[0].begin(), robot().tripod_groups[0].end(), i) !=
                        robot().tripod_groups[0].end();
      const bool st = ph < 0 || (ph == 0) == in_a;
      if (st && !stance_[i]) {
        foot_[i] = nominalFoot(i, sc_.truth(t + sc_.stance_time / 2));
        t_down_[i] = t;
      }
      if (!st && stance_[i]) {  // lift-off: swing to the next foothold (continuous joint angles)
        lift_[i] = foot_[i];
        target_[i] = nominalFoot(i, sc_.truth(t + 1.5 * sc_.stance_time));
        t_lift_[i] = t;
      }
      stance_[i] = st;
    }
    if (sc_.slip_leg >= 0 && t > sc_.slip_start && t <= sc_.slip_start + sc_.slip_duration)
      foot_[sc_.slip_leg] += sc_.slip * (kDt / sc_.slip_duration);

    SensorData s;
    s.tick = k_;
    s.stamp = t;
    const int nj = robot().numJoints();
    s.q.resize(nj);
    s.qd.setZero(nj);
    s.tau.setZero(nj);
    std::normal_distribution<double> n01(0, 1);
    for (int i = 0; i < n; ++i) {
      const auto& leg = robot().legs[i];
      Vector3d fb;  // foot centre in base_link
      if (stance_[i]) {
        Vector3d w = foot_[i];
        const double since = t - t_down_[i];
        if (since < sc_.late_touchdown) w.z() += 0.01 * (1.0 - since / sc_.late_touchdown);
        fb = truth_.R.transpose() * (w - truth_.p);
      }
      else {
        const double u = std::min((t - t_lift_[i]) / sc_.stance_time, 1.0);
        const Vector3d w = lift_[i] + u * (target_[i] - lift_[i]) + Vector3d(0, 0, 0.05 * std::sin(kPi * u));
        fb = truth_.R.transpose() * (w - truth_.p);
      }
      fb += sc_.foot_noise * Vector3d(n01(rng_), n01(rng_), n01(rng_));
      Vector3d q;
      kin_[i].inverse(fb - leg.hip_position, q);
      if (sc_.rolling) {
        // foot orientation: hip yaw about z, then the two pitch joints about the thigh joint's axis
        const Matrix3d rf = truth_.R * Eigen::AngleAxisd(kin_[i].mountYaw() + q[0], Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(q[1] + q[2], leg.joints[1].axis.normalized());
        if (stance_[i] && was_stance_[i]) {
          const Vector3d dphi = logSO3(rf * foot_rot_[i].transpose());
          foot_[i] += leg.foot_radius * dphi.cross(Vector3d::UnitZ());
        }
        foot_rot_[i] = rf;
      }
      was_stance_[i] = stance_[i];
      for (int j = 0; j < 3; ++j)
        s.q[3 * i + j] = sc_.quantise ? std::round(q[j] / kEncoderStep) * kEncoderStep : q[j];
    }
    if (sc_.glitch_joint >= 0 && std::abs(t - sc_.glitch_time) < kDt / 2) s.q[sc_.glitch_joint] += 0.5;
    const double sg = sc_.gyro_density / std::sqrt(kDt), sa = sc_.accel_density / std::sqrt(kDt);
    s.imu_valid = true;
    // IMU samples as the simulator's: the means over the tick that ends now (the rotation and the velocity
    // change over the tick), the specific force in the body frame at its end
    const Truth before = sc_.truth(t - kDt);
    s.gyro = logSO3(before.R.transpose() * truth_.R) / kDt + sc_.gyro_bias + sg * Vector3d(n01(rng_), n01(rng_), n01(rng_));
    s.accel = truth_.R.transpose() * ((truth_.v - before.v) / kDt + Vector3d(0, 0, 9.81)) + sc_.accel_bias +
              sa * Vector3d(n01(rng_), n01(rng_), n01(rng_));
    if (std::abs(t - sc_.nan_imu_time) < kDt / 2) s.gyro.x() = std::numeric_limits<double>::quiet_NaN();
    if (sc_.imu_gap_start >= 0 && t > sc_.imu_gap_start && t <= sc_.imu_gap_start + sc_.imu_gap) {
      s.imu_valid = false;
      s.gyro.setZero();
      s.accel.setZero();
    }
    return s;
  }

 private:
  Vector3d nominalBase(int i) const {
    const auto& leg = robot().legs[i];
    const double yaw = kin_[i].mountYaw();
    Vector3d f = leg.hip_position + kReach * Vector3d(std::cos(yaw), std::sin(yaw), 0);
    f.z() = -kBodyHeight + leg.foot_radius;
    return f;
  }
  /// The foothold of leg i under the body pose `b` (level, yaw of b), on the ground z = 0.
  Vector3d nominalFoot(int i, const Truth& b) const {
    const double yaw = std::atan2(b.R(1, 0), b.R(0, 0));
    Vector3d f = Vector3d(b.p.x(), b.p.y(), 0) + Eigen::AngleAxisd(yaw, Vector3d::UnitZ()) * nominalBase(i);
    f.z() = robot().legs[i].foot_radius;
    return f;
  }

  Scenario sc_;
  std::mt19937 rng_;
  std::vector<LegKinematics> kin_;
  std::vector<Vector3d> foot_, lift_, target_;  ///< world feet; swing start and end
  std::vector<double> t_lift_, t_down_;
  std::vector<Matrix3d> foot_rot_;
  std::vector<bool> was_stance_;
  std::vector<bool> stance_;
  Truth truth_;
  long k_ = 0;
};

StateEstimator::Config realisticConfig() {
  StateEstimator::Config c;
  c.gyro_noise_density = kGyroDensity;
  c.accel_noise_density = kAccelDensity;
  return c;
}

struct Errors {
  Vector3d p, th, v;
};
Errors errors(const StateEstimator& e, const Truth& t) {
  return {e.estimate().position - t.p, logSO3(t.R * e.estimate().rotation.transpose()), e.estimate().velocity - t.v};
}
double nees(const StateEstimator& e, const Truth& t) {
  const Errors er = errors(e, t);
  Eigen::Matrix<double, 9, 1> x;
  x << er.p, er.th, er.v;
  return x.dot(e.poseVelocityCovariance().ldlt().solve(x));
}

/// Runs until time t_end; calls f(sim, est) after every tick.
template <typename F>
void run(Sim& sim, StateEstimator& est, double t_end, F&& f) {
  while (sim.time() < t_end - kDt / 2) {
    const SensorData s = sim.step();
    est.update(s, sim.stance());
    f(sim, est);
  }
}
void run(Sim& sim, StateEstimator& est, double t_end) {
  run(sim, est, t_end, [](const Sim&, const StateEstimator&) {});
}

double rad2deg(double r) { return r * 180.0 / kPi; }
}  // namespace

TEST(StateEstimator, ConfigValidationNamesTheField) {
  StateEstimator::Config c;
  EXPECT_NO_THROW(c.validate());
  c.slip_gate = -1;
  try {
    c.validate();
    FAIL() << "no throw";
  } catch (const hexapod_description::ParameterError& e) {
    EXPECT_EQ(e.name(), "estimator.slip_gate");
  }
  c = StateEstimator::Config();
  c.gyro_noise_density = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(c.validate(), hexapod_description::ParameterError);
  EXPECT_THROW(StateEstimator(robot(), c), hexapod_description::ParameterError);
}

TEST(StateEstimator, EveryConfigFieldIsRangeChecked) {
  using C = StateEstimator::Config;
  const std::vector<std::pair<double C::*, std::string>> fields = {
      {&C::gyro_noise_density, "gyro_noise_density"}, {&C::accel_noise_density, "accel_noise_density"},
      {&C::gyro_bias_walk, "gyro_bias_walk"},         {&C::accel_bias_walk, "accel_bias_walk"},
      {&C::foot_walk, "foot_walk"},                   {&C::encoder_sigma, "encoder_sigma"},
      {&C::kinematic_sigma, "kinematic_sigma"},       {&C::slip_gate, "slip_gate"},
      {&C::init_duration, "init_duration"},           {&C::init_max_rate, "init_max_rate"},
      {&C::imu_timeout, "imu_timeout"},               {&C::initial_gyro_bias_sigma, "initial_gyro_bias_sigma"},
      {&C::initial_accel_bias_sigma, "initial_accel_bias_sigma"}, {&C::gravity, "gravity"},
      {&C::touchdown_settle, "touchdown_settle"}};
  for (const auto& [field, name] : fields) {
    for (const double bad : {std::numeric_limits<double>::quiet_NaN(), -1.0, 1e6}) {
      C c;
      c.*field = bad;
      try {
        c.validate();
        ADD_FAILURE() << name << " = " << bad << " accepted";
      } catch (const hexapod_description::ParameterError& e) {
        EXPECT_EQ(e.name(), "estimator." + name);
      }
    }
  }
}

TEST(StateEstimator, ShortStanceVectorAndResetReinitialise) {
  Scenario sc;
  sc.walk = false;
  Sim sim(sc, 19);
  StateEstimator est(robot(), realisticConfig());
  run(sim, est, 1.0);
  ASSERT_TRUE(est.ready());
  // a stance vector shorter than the legs: the missing legs are taken as swinging, nothing breaks
  for (int k = 0; k < 50; ++k) est.update(sim.step(), std::vector<bool>{true, true, true});
  EXPECT_TRUE(est.estimate().position.allFinite());
  EXPECT_LT(errors(est, sim.truth()).p.norm(), 5e-3);
  est.reset();
  EXPECT_EQ(est.status(), StateEstimator::Status::kInitialising);
  run(sim, est, 2.0);
  EXPECT_EQ(est.status(), StateEstimator::Status::kReady);
  EXPECT_LT(errors(est, sim.truth()).p.norm(), 5e-3);
}

TEST(StateEstimator, InitialisesOnGravityAndGyroMean) {
  Scenario sc;
  sc.walk = false;
  sc.roll.c = 0.04;  // the robot stands tilted: 2.3 deg roll, -1.7 deg pitch
  sc.pitch.c = -0.03;
  sc.gyro_bias = Vector3d(0.004, -0.005, 0.003);  // up to 0.3 deg/s
  Sim sim(sc, 3);
  const auto cfg = realisticConfig();
  StateEstimator est(robot(), cfg);
  EXPECT_EQ(est.status(), StateEstimator::Status::kInitialising);
  EXPECT_FALSE(est.ready());
  double t_ready = -1;
  while (!est.ready() && sim.time() < 2.0) {
    const SensorData s = sim.step();
    est.update(s, sim.stance());
    if (!est.ready()) {
      EXPECT_EQ(est.status(), StateEstimator::Status::kInitialising);
    }
  }
  t_ready = sim.time();
  ASSERT_TRUE(est.ready());
  EXPECT_EQ(est.status(), StateEstimator::Status::kReady);
  EXPECT_NEAR(t_ready, cfg.init_duration, 0.01);
  // gyro bias: the mean over init_duration, error ~ density / sqrt(T) = 3.5e-4 rad/s
  EXPECT_LT((est.gyroBias() - sc.gyro_bias).cwiseAbs().maxCoeff(), 1.5e-3);
  const Errors er = errors(est, sim.truth());
  EXPECT_LT(rad2deg(er.th.head<2>().norm()), 0.05);
  const Matrix3d& Re = est.estimate().rotation;
  EXPECT_LT(std::abs(std::atan2(Re(1, 0), Re(0, 0))), 1e-9);  // yaw = 0 defines odom
  EXPECT_LT(er.p.head<2>().norm(), 1e-9);
  EXPECT_NEAR(est.estimate().position.z(), sim.truth().p.z(), 2e-3);  // ground under the feet at z = 0
  for (int i = 0; i < robot().numLegs(); ++i)
    EXPECT_LT((est.footPosition(i) - sim.worldFoot(i)).norm(), 5e-3) << "leg " << i;
  est.reset();
  EXPECT_EQ(est.status(), StateEstimator::Status::kInitialising);
}

TEST(StateEstimator, RobotMovingDuringInitKeepsInitialising) {
  Scenario sc;
  sc.walk = false;
  sc.yaw_rate_always = 0.2;  // [rad/s] turning on the spot
  Sim sim(sc);
  StateEstimator est(robot(), realisticConfig());
  run(sim, est, 2.0);
  EXPECT_EQ(est.status(), StateEstimator::Status::kInitialising);
}

TEST(StateEstimator, StationaryConvergesToInjectedBiases) {
  Scenario sc;
  sc.walk = false;
  sc.roll.c = 0.03;
  sc.gyro_bias = Vector3d(-0.005, 0.003, 0.0052);
  sc.accel_bias = Vector3d(0.03, -0.02, 0.04);
  Sim sim(sc, 5);
  StateEstimator est(robot(), realisticConfig());
  run(sim, est, 20.0);
  ASSERT_TRUE(est.ready());
  const Vector3d eg = est.gyroBias() - sc.gyro_bias;
  EXPECT_LT(eg.cwiseAbs().maxCoeff(), 2e-4) << eg.transpose();  // every axis, yaw included
  // accelerometer: only the component along gravity is observable standing still (the horizontal part is
  // indistinguishable from tilt); compare that component
  const Vector3d g_b = sim.truth().R.transpose() * Vector3d::UnitZ();
  EXPECT_NEAR(est.accelBias().dot(g_b), sc.accel_bias.dot(g_b), 5e-3);
  const Errors er = errors(est, sim.truth());
  // the tilt error is what the horizontal accelerometer bias implies: |b_h| / g
  const double tilt_from_bias = (sc.accel_bias - sc.accel_bias.dot(g_b) * g_b).norm() / 9.81;
  EXPECT_LT(er.th.head<2>().norm(), tilt_from_bias + 2e-4);
  EXPECT_LT(std::abs(rad2deg(er.th.z())), 0.05);  // yaw drift over 20 s with the bias estimated
  EXPECT_LT(er.p.norm(), 5e-3);
  EXPECT_LT(er.v.norm(), 2e-3);
}

namespace {
struct WalkResult {
  double pos_err_end = 0, yaw_err_end = 0, rp_rms = 0, vel_rms = 0, z_err_end = 0, nees_mean = 0, dist = 0;
  double pos_err_max = 0;
  StateEstimator::Counters counters;
};
WalkResult walk(const Scenario& sc, const StateEstimator::Config& cfg, unsigned seed, double t_end) {
  Sim sim(sc, seed);
  StateEstimator est(robot(), cfg);
  WalkResult r;
  double rp2 = 0, v2 = 0, ns = 0;
  int n = 0;
  run(sim, est, t_end, [&](const Sim& s, const StateEstimator& e) {
    if (!e.ready() || s.time() < sc.t_walk) return;
    const Errors er = errors(e, s.truth());
    rp2 += er.th.head<2>().squaredNorm();
    v2 += er.v.squaredNorm();
    ns += nees(e, s.truth());
    r.pos_err_max = std::max(r.pos_err_max, er.p.head<2>().norm());
    ++n;
  });
  const Errors er = errors(est, sim.truth());
  r.pos_err_end = er.p.head<2>().norm();
  r.yaw_err_end = std::abs(rad2deg(er.th.z()));
  r.z_err_end = std::abs(er.p.z());
  r.rp_rms = rad2deg(std::sqrt(rp2 / std::max(n, 1)));
  r.vel_rms = std::sqrt(v2 / std::max(n, 1));
  r.nees_mean = ns / std::max(n, 1);
  r.dist = sim.truth().p.head<2>().norm();
  r.counters = est.counters();
  return r;
}
Scenario walkScenario() {
  Scenario sc;
  sc.gyro_bias = Vector3d(0.004, -0.003, 0.005);
  sc.accel_bias = Vector3d(0.02, -0.03, 0.03);
  sc.foot_noise = 1e-3;
  return sc;
}
}  // namespace

TEST(StateEstimator, WalkErrorsBoundedAndCovarianceConsistent) {
  const Scenario sc = walkScenario();
  auto cfg = realisticConfig();
  cfg.kinematic_sigma = 1.5e-3;  // the test's foot noise (1 mm) and IK/quantisation
  double nees_sum = 0;
  const int seeds = 4;
  for (int seed = 1; seed <= seeds; ++seed) {
    const WalkResult r = walk(sc, cfg, seed, 12.0);
    std::printf("seed %d: dist %.2f m pos_end %.4f m (max %.4f) yaw %.3f deg rp_rms %.3f deg vel_rms %.4f m/s "
                "z %.4f m NEES %.2f slips %lu\n",
                seed, r.dist, r.pos_err_end, r.pos_err_max, r.yaw_err_end, r.rp_rms, r.vel_rms, r.z_err_end,
                r.nees_mean, static_cast<unsigned long>(r.counters.slips_rejected));
    EXPECT_GT(r.dist, 2.0);
    EXPECT_LT(r.pos_err_end, 0.01 * r.dist) << "seed " << seed;
    EXPECT_LT(r.yaw_err_end, 1.0) << "seed " << seed;
    EXPECT_LT(r.rp_rms, 0.5) << "seed " << seed;
    EXPECT_LT(r.vel_rms, 0.03) << "seed " << seed;
    EXPECT_LT(r.z_err_end, 0.02) << "seed " << seed;
    EXPECT_LT(r.counters.slips_rejected, 20u) << "seed " << seed;  // no slips in this walk: few false alarms
    nees_sum += r.nees_mean;
  }
  // consistency: the mean NEES of (p, theta, v) within the 95 % band of chi^2(9)
  const double nees = nees_sum / seeds;
  EXPECT_GT(nees, 2.70);
  EXPECT_LT(nees, 19.02);
}

TEST(StateEstimator, SlippingStanceFootIsRejected) {
  Scenario sc = walkScenario();
  sc.slip_leg = robot().tripod_groups[0][0];
  // the slip happens in the middle of a stance phase of group A (phase 0)
  sc.slip_start = sc.t_walk + 0.2 + 4 * sc.stance_time + 0.1;
  auto cfg = realisticConfig();
  const WalkResult gated = walk(sc, cfg, 7, sc.slip_start + 1.0);
  cfg.slip_gate = 1000.0;  // effectively no gate
  const WalkResult open = walk(sc, cfg, 7, sc.slip_start + 1.0);
  std::printf("slip 5 cm: gated pos err max %.4f m (rejected %lu), ungated %.4f m\n", gated.pos_err_max,
              static_cast<unsigned long>(gated.counters.slips_rejected), open.pos_err_max);
  EXPECT_GT(gated.counters.slips_rejected, 0u);
  EXPECT_LT(gated.pos_err_max, 0.01);
  EXPECT_LT(gated.pos_err_max, 0.5 * open.pos_err_max);  // the gate matters
}

TEST(StateEstimator, EncoderGlitchIsGatedOut) {
  Scenario sc = walkScenario();
  const double t_glitch = sc.t_walk + 0.2 + 2 * sc.stance_time + 0.1;
  const int leg = robot().tripod_groups[0][1];  // a stance leg then
  Scenario bad = sc;
  bad.glitch_joint = 3 * leg + 1;
  bad.glitch_time = t_glitch;
  Sim a(sc, 9), b(bad, 9);
  StateEstimator ea(robot(), realisticConfig()), eb(robot(), realisticConfig());
  double max_diff = 0;
  while (a.time() < t_glitch + 1.0) {
    const SensorData sa = a.step(), sb = b.step();
    ea.update(sa, a.stance());
    eb.update(sb, b.stance());
    ASSERT_TRUE(b.stance()[leg] || a.time() < t_glitch - 0.1 || a.time() > t_glitch + 0.1);
    max_diff = std::max(max_diff, (ea.estimate().position - eb.estimate().position).norm());
  }
  // caught as a reading no joint can produce (faster than its velocity limit), not as a slip
  EXPECT_EQ(eb.counters().encoder_rejected, 1u);
  EXPECT_EQ(eb.counters().slips_rejected, ea.counters().slips_rejected);
  EXPECT_LT(max_diff, 1e-3);
  EXPECT_LT((ea.footPosition(leg) - eb.footPosition(leg)).norm(), 1e-3);
}

TEST(StateEstimator, NanImuSampleDroppedAndCounted) {
  Scenario sc = walkScenario();
  sc.nan_imu_time = sc.t_walk + 1.0005;
  Sim sim(sc, 11);
  StateEstimator est(robot(), realisticConfig());
  run(sim, est, sc.t_walk + 2.0, [&](const Sim&, const StateEstimator& e) {
    ASSERT_TRUE(e.estimate().position.allFinite());
    ASSERT_TRUE(e.poseVelocityCovariance().allFinite());
  });
  EXPECT_EQ(est.counters().imu_rejected, 1u);
  EXPECT_EQ(est.status(), StateEstimator::Status::kReady);
  EXPECT_LT(errors(est, sim.truth()).p.norm(), 0.01);
}

TEST(StateEstimator, ImuGapPropagatesOnKinematics) {
  Scenario sc = walkScenario();
  sc.imu_gap_start = sc.t_walk + 2.0;
  Sim sim(sc, 13);
  const auto cfg = realisticConfig();
  StateEstimator est(robot(), cfg);
  bool saw_no_imu = false;
  double max_err = 0, max_att = 0;
  run(sim, est, sc.imu_gap_start + 1.0, [&](const Sim& s, const StateEstimator& e) {
    const double t = s.time();
    if (t > sc.imu_gap_start + cfg.imu_timeout + 2 * kDt && t < sc.imu_gap_start + sc.imu_gap) {
      EXPECT_EQ(e.status(), StateEstimator::Status::kNoImu) << "t " << t;
      saw_no_imu = true;
    }
    if (t > sc.t_walk) {
      const Errors er = errors(e, s.truth());
      max_err = std::max(max_err, er.p.norm());
      max_att = std::max(max_att, rad2deg(er.th.norm()));
    }
  });
  EXPECT_TRUE(saw_no_imu);
  EXPECT_EQ(est.status(), StateEstimator::Status::kReady);
  EXPECT_EQ(est.counters().imu_missing, 200u);
  std::printf("IMU gap 0.2 s: max position error %.4f m, max attitude error %.3f deg\n", max_err, max_att);
  EXPECT_LT(max_err, 0.02);
  EXPECT_LT(max_att, 2.0);
}

TEST(StateEstimator, NonFiniteEncoderDropped) {
  Scenario sc = walkScenario();
  Sim sim(sc, 15);
  StateEstimator est(robot(), realisticConfig());
  run(sim, est, sc.t_walk + 0.5);
  SensorData s = sim.step();
  s.q[4] = std::numeric_limits<double>::infinity();
  est.update(s, sim.stance());
  EXPECT_EQ(est.counters().encoder_rejected, 1u);
  run(sim, est, sc.t_walk + 1.0);
  EXPECT_TRUE(est.estimate().position.allFinite());
  EXPECT_LT(errors(est, sim.truth()).p.norm(), 0.01);
}

TEST(StateEstimator, RollingFeetAreModelled) {
  // the synthetic feet roll (Scenario::rolling); taking their centres as fixed drifts by the rolling
  const Scenario sc = walkScenario();
  auto cfg = realisticConfig();
  cfg.kinematic_sigma = 1.5e-3;
  const WalkResult rolling = walk(sc, cfg, 21, 12.0);
  cfg.foot_rolling = false;
  const WalkResult fixed = walk(sc, cfg, 21, 12.0);
  std::printf("rolling feet: drift %.4f m modelled, %.4f m with fixed centres (%.2f m walked)\n", rolling.pos_err_end,
              fixed.pos_err_end, rolling.dist);
  EXPECT_LT(rolling.pos_err_end, 0.005 * rolling.dist);
  EXPECT_GT(fixed.pos_err_end, 4.0 * rolling.pos_err_end);
}

TEST(StateEstimator, LateTouchdownSettles) {
  // the stance flag rises 8 ms before the foot lands (it is still 1 cm up and descending)
  Scenario sc = walkScenario();
  sc.late_touchdown = 0.008;
  auto cfg = realisticConfig();
  const WalkResult settled = walk(sc, cfg, 23, 8.0);
  cfg.touchdown_settle = 0.0;
  const WalkResult raw = walk(sc, cfg, 23, 8.0);
  std::printf("late touchdown: z error %.4f m with touchdown_settle, %.4f m without; pos %.4f / %.4f m\n",
              settled.z_err_end, raw.z_err_end, settled.pos_err_end, raw.pos_err_end);
  EXPECT_LT(settled.z_err_end, 0.005);
  EXPECT_LT(settled.z_err_end, 0.5 * raw.z_err_end);
}

TEST(StateEstimator, CourseLengthWalkWithinDriftGoals) {
  // the course: 4.5 m, here at 0.1 m/s (45 s of walking), biases at the top of the realistic range
  Scenario sc = walkScenario();
  sc.vx = 0.1;
  sc.gyro_bias = Vector3d(0.005, -0.005, 0.005);  // 0.3 deg/s per axis
  const auto cfg = realisticConfig();            // defaults: kinematic_sigma 3 mm, encoder 4e-4 rad
  for (unsigned seed : {31u, 32u}) {
    const WalkResult r = walk(sc, cfg, seed, sc.t_walk + 45.0 + sc.ramp / 2);
    std::printf("course seed %u: %.2f m walked, drift %.4f m (%.2f %%), yaw %.3f deg, rp_rms %.3f deg, vel_rms "
                "%.4f m/s, z %.4f m, NEES %.2f\n",
                seed, r.dist, r.pos_err_end, 100 * r.pos_err_end / r.dist, r.yaw_err_end, r.rp_rms, r.vel_rms,
                r.z_err_end, r.nees_mean);
    EXPECT_GT(r.dist, 4.4);
    EXPECT_LT(r.pos_err_end, 0.045);
    EXPECT_LT(r.yaw_err_end, 1.0);
    EXPECT_LT(r.rp_rms, 0.5);
    EXPECT_LT(r.vel_rms, 0.03);
    EXPECT_LT(r.z_err_end, 0.02);
  }
}
