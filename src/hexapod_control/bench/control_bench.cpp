// hexapod_control_bench: control tick and CBC QP solve times of the ROS-free core (no simulator; the
// closed-loop and lockstep figures come from hexapod_integration's closed_loop_bench). Prints
// `BENCH <name> key=value ...` lines (make bench collects them).
#include "hexapod_control/balance_controller.h"
#include "hexapod_control/controller.h"

#include <hexapod_description/robot_description.h>
#include <hexapod_description/statistics.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <random>
#include <vector>

using namespace hexapod_control;
using Clock = std::chrono::steady_clock;

namespace {
struct Stats {
  double median, p99;
};
Stats stats(const std::vector<double>& v) {
  return {hexapod_description::percentile(v, 0.5), hexapod_description::percentile(v, 0.99)};
}

std::vector<Eigen::Vector3d> tripodFeet(const hexapod_description::RobotDescription& robot, const std::vector<int>& legs,
                                        double depth) {
  std::vector<Eigen::Vector3d> r;
  for (int i : legs) {
    const auto& leg = robot.legs[i];
    const double yaw = std::atan2(leg.joints[0].origin.linear()(1, 0), leg.joints[0].origin.linear()(0, 0));
    r.push_back(leg.hip_position + 0.24 * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0) - Eigen::Vector3d(0, 0, depth));
  }
  return r;
}
}  // namespace

int main() {
  const std::string dir = HEXAPOD_DESCRIPTION_DIR;
  const auto robot = hexapod_description::loadRobotDescription(dir + "/urdf/hexapod.urdf", dir + "/config/robot.yaml");

  // ---- CBC QP per solver: random tripod problems (feasible and constrained demands) ----
  std::mt19937 rng(11);
  std::normal_distribution<double> n01(0.0, 1.0);
  CentroidalBalanceController::Config cc;
  CentroidalBalanceController cbc(cc, robot.total_mass, robot.base_inertia);
  std::vector<QpProblem> problems;
  for (int k = 0; k < 20000; ++k) {
    BodyState d, e;
    e.position = Eigen::Vector3d(0.03 * n01(rng), 0.03 * n01(rng), 0.03 * n01(rng));
    e.velocity = Eigen::Vector3d(0.2 * n01(rng), 0.2 * n01(rng), 0.1 * n01(rng));
    e.rotation = Eigen::AngleAxisd(0.05 * n01(rng), Eigen::Vector3d::UnitX()).toRotationMatrix() *
                 Eigen::AngleAxisd(0.05 * n01(rng), Eigen::Vector3d::UnitY()).toRotationMatrix();
    e.angular_velocity = Eigen::Vector3d(0.3 * n01(rng), 0.3 * n01(rng), 0.3 * n01(rng));
    problems.push_back(cbc.buildQp(cbc.desiredWrench(d, e),
                                   tripodFeet(robot, k % 2 ? robot.tripod_groups[1] : robot.tripod_groups[0], 0.23)));
  }
  for (const std::string name : {"eiquadprog", "nlopt_slsqp"}) {
    auto solver = makeQpSolver(name);
    const size_t n = name == "eiquadprog" ? problems.size() : 2000;
    std::vector<double> us;
    int active = 0, failed = 0;
    Eigen::VectorXd x;
    for (size_t k = 0; k < n; ++k) {
      x = Eigen::VectorXd::Constant(9, 0.0);
      for (int i = 0; i < 3; ++i) x[3 * i + 2] = robot.total_mass * 9.81 / 3;  // same start for SLSQP
      const auto t0 = Clock::now();
      const bool ok = solver->solve(problems[k], x);
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      failed += !ok;
      if (ok && (problems[k].C * x + problems[k].c0).minCoeff() < 1e-6) ++active;
    }
    const Stats s = stats(us);
    std::printf("BENCH control.qp.%s median_us=%.2f p99_us=%.2f solves=%zu active_fraction=%.2f failures=%d\n",
                name.c_str(), s.median, s.p99, n, static_cast<double>(active) / n, failed);
  }

  // ---- control tick, kinematic replay: the controller walks against a consistent nominal state ----
  {
    Controller::Config cfg;
    cfg.stand_up_duration = 0.0;
    Controller c(robot, cfg);
    const SensorData standing = c.nominalStandingSensors();
    SensorData s = standing;
    VelocityCommand v;
    v.vx = 0.2;
    std::vector<double> us;
    const int init_ticks = static_cast<int>(cfg.estimator.init_duration * 1000) + 20;
    for (int k = 0; k < 30000 + init_ticks; ++k) {
      // the feet's loads follow the schedule so that the gait keeps cycling (swing legs unload)
      for (int i = 0; i < robot.numLegs(); ++i) {
        const bool loaded = !(c.legs()[i].scheduled_swing && c.legs()[i].swing_phase < 0.9);
        s.tau.segment<3>(3 * i) = loaded ? Eigen::Vector3d(standing.tau.segment<3>(3 * i)) : Eigen::Vector3d::Zero();
      }
      s.stamp = k * 0.001;
      s.tick = k;
      const auto t0 = Clock::now();
      const JointCommandData out = c.update(s, k < init_ticks + 10 ? VelocityCommand() : v);
      if (k >= init_ticks) us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      if (!out.effort.allFinite()) return 1;
    }
    const Stats st = stats(us);
    std::printf("BENCH control.tick median_us=%.2f p99_us=%.2f ticks=%zu steps=%u qp_failures=%u\n", st.median, st.p99,
                us.size(), c.currentStep(), c.qpFailures());
  }

  return 0;
}
