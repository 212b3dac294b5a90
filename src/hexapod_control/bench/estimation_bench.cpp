// hexapod_estimation_bench: StateEstimator::update() time on a synthetic walk (no simulator): the body
// moves forward with small oscillations over feet on the ground (rolling without slipping); the IMU carries the realistic noise
// (BMI088-class densities) and a gyro bias, the encoders are the IK of the feet quantised to 14 bits. Two
// cases: a tripod gait (3 stance feet, alternating every 0.3 s) and all six feet in stance (the body sways
// over them). Prints `BENCH estimation.update median_us=... p99_us=...` (the worse of the two cases) with
// both cases as extra keys, and the synthetic walk's final errors (make bench collects the lines).
#include "hexapod_control/leg_kinematics.h"
#include "hexapod_control/state_estimator.h"

#include <hexapod_description/robot_description.h>
#include <hexapod_description/statistics.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

using namespace hexapod_control;
using Clock = std::chrono::steady_clock;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {
constexpr double kDt = 0.001;
constexpr double kPi = 3.14159265358979323846;
constexpr double kStance = 0.3;  // [s]

struct Pose {
  Vector3d p;
  Matrix3d R;
};
/// Body pose at t: forward at vx (tripod) or swaying in place (six feet), roll/pitch/yaw oscillations.
Pose pose(double t, bool walk) {
  // every term starts at rest at t = 0 (the estimator initialised standing still)
  Pose s;
  const double w = 2 * kPi / 0.6, tau = 0.3;
  auto c = [t](double A, double f) { return A * (1 - std::cos(f * t)); };     // position
  if (walk) {
    s.p = Vector3d(0.2 * (t - tau * (1 - std::exp(-t / tau))), c(0.01, w), 0.25 + c(0.005, 2 * w));
  } else {
    s.p = Vector3d(c(0.03, w), c(0.02, 0.5 * w), 0.25 + c(0.01, w));
  }
  s.R = (Eigen::AngleAxisd(c(0.05, 0.5 * w), Vector3d::UnitZ()) * Eigen::AngleAxisd(c(0.015, 2 * w), Vector3d::UnitY()) *
         Eigen::AngleAxisd(c(0.02, w), Vector3d::UnitX()))
            .toRotationMatrix();
  return s;
}
/// The IMU sample of the tick ending at t, as the simulator gives it: the mean body rate over the tick and
/// the specific force from the velocity change over it, in the body frame at its end (before bias, noise).
void imuSample(double t, bool walk, Vector3d& gyro, Vector3d& accel) {
  const Pose b = pose(t, walk), a = pose(t - kDt, walk);
  const Eigen::AngleAxisd aa(a.R.transpose() * b.R);
  gyro = aa.angle() * aa.axis() / kDt;
  const double h = 1e-6;
  auto vel = [&](double u) { return Vector3d((pose(u + h, walk).p - pose(u - h, walk).p) / (2 * h)); };
  accel = b.R.transpose() * ((vel(t) - vel(t - kDt)) / kDt + Vector3d(0, 0, 9.81));
}

struct CaseResult {
  double median, p99, pos_err, yaw_err_deg;
  size_t ticks;
};

CaseResult runCase(const hexapod_description::RobotDescription& robot, bool tripod, int ticks) {
  const int n = robot.numLegs();
  std::vector<LegKinematics> kin;
  for (const auto& leg : robot.legs) kin.emplace_back(leg);
  auto nominal = [&](int i, double t) {  // foothold of leg i for the body at t, ground z = 0
    const Pose b = pose(t, tripod);
    const double yaw = std::atan2(b.R(1, 0), b.R(0, 0));
    const double m = kin[i].mountYaw();
    Vector3d f = robot.legs[i].hip_position + 0.24 * Vector3d(std::cos(m), std::sin(m), 0);
    f = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()) * f;
    return Vector3d(b.p.x() + f.x(), b.p.y() + f.y(), robot.legs[i].foot_radius);
  };
  std::vector<Vector3d> foot(n), lift(n), target(n);
  std::vector<double> t_lift(n, 0.0);
  std::vector<bool> stance(n, true), was_stance(n, false);
  std::vector<Matrix3d> foot_rot(n, Matrix3d::Identity());
  for (int i = 0; i < n; ++i) foot[i] = nominal(i, 0.0);

  std::mt19937 rng(17);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double sg = 2.44e-4 / std::sqrt(kDt), sa = 1.72e-3 / std::sqrt(kDt), step = 2 * kPi / 16384;
  const Vector3d gyro_bias(0.004, -0.003, 0.005);
  const double t_walk = 1.0;  // standing (initialisation) before the timed ticks
  StateEstimator est(robot, StateEstimator::Config());
  hexapod_description::SensorData s;
  s.q.resize(robot.numJoints());
  s.qd.setZero(robot.numJoints());
  s.tau.setZero(robot.numJoints());
  std::vector<double> us;
  us.reserve(ticks);
  const int total = static_cast<int>(t_walk / kDt) + ticks;
  for (int k = 1; k <= total; ++k) {
    const double t = k * kDt;
    const double tb = std::max(t - t_walk, 0.0);  // the body moves after t_walk
    const Pose b = pose(tb, tripod);
    const int phase = tripod && tb > 0 ? static_cast<int>(tb / kStance) % 2 : -1;
    for (int i = 0; i < n; ++i) {
      const auto& g = robot.tripod_groups[0];
      const bool st = phase < 0 || (phase == 0) == (std::find(g.begin(), g.end(), i) != g.end());
      if (st && !stance[i]) foot[i] = nominal(i, tb + kStance / 2);
      if (!st && stance[i]) {
        lift[i] = foot[i];
        target[i] = nominal(i, tb + 1.5 * kStance);
        t_lift[i] = tb;
      }
      stance[i] = st;
      Vector3d w = foot[i];
      if (!st) {
        const double u = std::min((tb - t_lift[i]) / kStance, 1.0);
        w = lift[i] + u * (target[i] - lift[i]) + Vector3d(0, 0, 0.05 * std::sin(kPi * u));
      }
      Vector3d q;
      kin[i].inverse(b.R.transpose() * (w - b.p) - robot.legs[i].hip_position, q);
      // the sphere foot rolls without slipping: its centre follows the foot's rotation
      const Matrix3d rf = b.R * Eigen::AngleAxisd(kin[i].mountYaw() + q[0], Vector3d::UnitZ()) *
                          Eigen::AngleAxisd(q[1] + q[2], robot.legs[i].joints[1].axis.normalized());
      if (st && was_stance[i]) {
        const Eigen::AngleAxisd d(rf * foot_rot[i].transpose());
        foot[i] += robot.legs[i].foot_radius * (d.angle() * d.axis()).cross(Vector3d::UnitZ());
      }
      foot_rot[i] = rf;
      was_stance[i] = st;
      for (int j = 0; j < 3; ++j) s.q[3 * i + j] = std::round(q[j] / step) * step;
    }
    s.tick = k;
    s.stamp = t;
    s.imu_valid = true;
    Vector3d gyro = Vector3d::Zero(), accel = b.R.transpose() * Vector3d(0, 0, 9.81);
    if (tb > kDt) imuSample(tb, tripod, gyro, accel);
    s.gyro = gyro + gyro_bias + sg * Vector3d(n01(rng), n01(rng), n01(rng));
    s.accel = accel + sa * Vector3d(n01(rng), n01(rng), n01(rng));
    const auto t0 = Clock::now();
    est.update(s, stance);
    const double dt_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    if (t > t_walk && est.ready()) us.push_back(dt_us);
  }
  const Pose b = pose(std::max(total * kDt - t_walk, 0.0), tripod);
  const Matrix3d dR = b.R * est.estimate().rotation.transpose();
  return {hexapod_description::percentile(us, 0.5), hexapod_description::percentile(us, 0.99),
          (est.estimate().position - b.p).head<2>().norm(), std::atan2(dR(1, 0), dR(0, 0)) * 180 / kPi,
          us.size()};
}
}  // namespace

int main() {
  const std::string dir = HEXAPOD_DESCRIPTION_DIR;
  const auto robot = hexapod_description::loadRobotDescription(dir + "/urdf/hexapod.urdf", dir + "/config/robot.yaml");
  const int ticks = 30000;
  const CaseResult c3 = runCase(robot, true, ticks);
  const CaseResult c6 = runCase(robot, false, ticks);
  std::printf("BENCH estimation.update median_us=%.2f p99_us=%.2f stance3_median_us=%.2f stance3_p99_us=%.2f "
              "stance6_median_us=%.2f stance6_p99_us=%.2f ticks=%zu\n",
              std::max(c3.median, c6.median), std::max(c3.p99, c6.p99), c3.median, c3.p99, c6.median, c6.p99,
              c3.ticks + c6.ticks);
  std::printf("BENCH estimation.synthetic_walk pos_err_m=%.4f yaw_err_deg=%.3f distance_m=%.2f\n", c3.pos_err,
              std::abs(c3.yaw_err_deg), pose(ticks * kDt, true).p.x());
  return 0;
}
