// Closed loop without ROS: the controller drives hexapod_sim's Bullet simulator in-process, lockstep at
// 1 kHz, on the realistic sensor profile (noisy IMU with bias, quantised encoders, measured torques, actuator
// lag and friction): the controller sees only SensorData and walks on its own state estimate. Judged on the
// simulator's ground truth (body pose, contacts, slip speed) with the shared hexapod_sim::WalkMetrics rules;
// the estimator's drift against the same truth. The targets are the issues' acceptance figures.
#include "hexapod_integration/closed_loop_harness.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace hexapod_integration;

namespace {
const hexapod_description::RobotDescription& robot() {
  static const auto r = loadRobot(HEXAPOD_DESCRIPTION_DIR);
  return r;
}
void print(const char* name, const Result& r) {
  std::printf("[%s] fell=%d err='%s' dist_x=%.3f mean_speed=%.4f lateral=%.4f yaw_total=%.2f deg drift=%.2f deg "
              "slips=%d touchdowns=%d edge=%d stand_err=%.4f m stand_rp=%.3f deg qp_fail=%u rtf=%.1f "
              "leg_clearance=%.3f m self_collisions=%d | estimator: pos drift %.4f m (%.2f %%) yaw %.3f deg "
              "rp rms %.3f deg vel rms %.4f m/s z %.4f m\n",
              name, r.fell, r.error.c_str(), r.distance_x, r.mean_speed, r.lateral_speed,
              r.yaw_change_total * 180 / M_PI, r.heading_drift * 180 / M_PI, r.walk.slips, r.walk.touchdowns,
              r.walk.edge_touchdowns, r.height_err_max, r.roll_pitch_max * 180 / M_PI, r.qp_failures, r.rtf,
              r.min_leg_clearance, r.self_collision_samples, r.est_pos_drift, r.est_pos_drift_pct,
              r.est_yaw_drift * 180 / M_PI, r.est_rp_rms * 180 / M_PI, r.est_vel_rms, r.est_z_err);
}
/// The estimator's bounds of issue #10 (docs/estimation.md).
void expectEstimatorWithinBounds(const char* name, const Result& r) {
  EXPECT_LE(r.est_pos_drift_pct, 1.0) << name;
  EXPECT_LE(r.est_yaw_drift, 1.0 * M_PI / 180) << name;
  EXPECT_LE(r.est_rp_rms, 0.5 * M_PI / 180) << name;
  EXPECT_LE(r.est_vel_rms, 0.03) << name;
  EXPECT_LE(r.est_z_err, 0.02) << name;
}
/// Runs a scenario, prints its figures and checks what every scenario must give: no error, no fall, no
/// self-collision.
Result runUpright(const char* name, const Scenario& s) {
  const Result r = run(robot(), s);
  print(name, r);
  EXPECT_TRUE(r.error.empty()) << name << ": " << r.error;
  EXPECT_FALSE(r.fell) << name;
  EXPECT_EQ(r.self_collision_samples, 0) << name;
  return r;
}
constexpr double kDeg = M_PI / 180.0;
}  // namespace

TEST(ClosedLoop, StandsTenSeconds) {
  Scenario s;
  s.settle_time = s.controller.stand_up_duration + 1.0 + 10.0;  // stand-up, 1 s settling, 10 s judged
  s.duration = 0.0;
  s.tail_time = 0.0;
  const auto r = runUpright("stand", s);
  EXPECT_LT(r.height_err_max, 0.01);
  EXPECT_LT(r.roll_pitch_max, 1.0 * kDeg);
  EXPECT_EQ(r.qp_failures, 0u);
}

TEST(ClosedLoop, WalksThreeMetresOnFlat) {
  Scenario s;
  s.command.vx = 0.2;
  s.duration = 16.0;
  s.stop_at_x = 3.0;
  const auto r = runUpright("walk", s);
  EXPECT_GE(r.distance_x, 2.95);
  EXPECT_NEAR(r.mean_speed, 0.2, 0.05 * 0.2);
  EXPECT_LT(r.heading_drift, 3.0 * kDeg);
  EXPECT_EQ(r.walk.slips, 0);
  EXPECT_GT(r.walk.touchdowns, 100);  // it really stepped
  expectEstimatorWithinBounds("walk", r);
}

TEST(ClosedLoop, TurnsNinetyDegreesInPlace) {
  Scenario s;
  s.command.yaw_rate = 0.5;
  s.duration = M_PI / 2 / 0.5;
  s.tail_time = 1.5;
  const auto r = runUpright("turn", s);
  EXPECT_NEAR(r.yaw_change_total, M_PI / 2, 5.0 * kDeg);
  EXPECT_LT(r.distance, 0.1);
  EXPECT_EQ(r.walk.slips, 0);
}

TEST(ClosedLoop, WalksSideways) {
  Scenario s;
  s.command.vy = 0.1;
  s.duration = 10.0;
  const auto r = runUpright("side", s);
  EXPECT_NEAR(r.mean_speed, 0.1, 0.05 * 0.1);
  EXPECT_LT(std::abs(r.lateral_speed), 0.01);
  EXPECT_LT(r.heading_drift, 3.0 * kDeg);
  EXPECT_EQ(r.walk.slips, 0);
}

TEST(ClosedLoop, CrossesTheStripsBlindOnThreeSeeds) {
  int crossed = 0;
  for (int seed : {1, 2, 3}) {
    Scenario s;
    s.terrain_file = std::string(HEXAPOD_SIM_TERRAIN_DIR) + "/strips.yaml";
    s.seed = seed;
    s.command.vx = 0.15;
    s.duration = 30.0;
    s.stop_at_x = 3.0;  // past the first four strips
    char name[32];
    std::snprintf(name, sizeof name, "strips seed %d", seed);
    s.sensor_seed = static_cast<uint64_t>(seed);
    const auto r = runUpright(name, s);
    EXPECT_GE(r.distance_x, 2.9) << "seed " << seed;
    expectEstimatorWithinBounds(name, r);
    crossed += !r.fell && r.distance_x >= 2.9;
  }
  EXPECT_EQ(crossed, 3);
}

TEST(ClosedLoop, IdealProfileEstimatorIsNearlyExact) {
  // With ideal sensors and actuators the estimate must follow the truth far inside the realistic bounds: a
  // check of the estimator's kinematics and frames independent of the noise.
  Scenario s;
  s.sensor_profile = "ideal";
  s.command.vx = 0.2;
  s.duration = 10.0;
  const auto r = runUpright("walk ideal", s);
  EXPECT_LE(r.est_pos_drift_pct, 0.5);
  EXPECT_LE(r.est_rp_rms, 0.2 * M_PI / 180);
  EXPECT_LE(r.est_yaw_drift, 0.3 * M_PI / 180);
}
