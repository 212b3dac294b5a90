#include "hexapod_integration/closed_loop_harness.h"

#include <hexapod_description/statistics.h>
#include <hexapod_sim/terrain.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

namespace hexapod_integration {
namespace {

double yawOf(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

hexapod_sim::Terrain makeTerrain(const Scenario& s) {
  if (s.terrain_file.empty()) return hexapod_sim::flatTerrain(0.0);
  if (s.seed < 0) return hexapod_sim::loadTerrainFile(s.terrain_file);
  std::ifstream in(s.terrain_file);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = std::regex_replace(ss.str(), std::regex("seed:\\s*[0-9]+"), "seed: " + std::to_string(s.seed));
  const auto slash = s.terrain_file.find_last_of('/');
  return hexapod_sim::parseTerrainYaml(text, s.terrain_file, slash == std::string::npos ? "." : s.terrain_file.substr(0, slash));
}

// Closest distance between segments [p0, p1] and [q0, q1].
double segmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                       const Eigen::Vector3d& q1) {
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a < 1e-12 && e < 1e-12) return r.norm();
  if (a < 1e-12) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double cc = d1.dot(r);
    if (e < 1e-12) {
      s = std::clamp(-cc / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), den = a * e - b * b;
      s = den > 1e-12 ? std::clamp((b * f - cc * e) / den, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-cc / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - cc) / a, 0.0, 1.0);
      }
    }
  }
  return ((p0 + d1 * s) - (q0 + d2 * t)).norm();
}

/// Smallest surface distance between collision shapes (cylinders as capsules, spheres) of different legs.
double legClearance(const hexapod_sim::Simulator& sim, const hexapod_description::RobotDescription& robot) {
  struct Seg {
    int leg;
    Eigen::Vector3d a, b;
    double r;
  };
  std::vector<Seg> segs;
  for (const auto& s : sim.robotShapes()) {
    int leg = -1;
    for (int i = 0; i < robot.numLegs(); ++i)
      if (s.link.rfind(robot.legs[i].name + "_", 0) == 0) leg = i;
    if (leg < 0 || s.type == hexapod_sim::RobotShape::kBox) continue;
    const Eigen::Isometry3d w = sim.linkPose(s.link) * s.origin;
    const double half = s.type == hexapod_sim::RobotShape::kCylinder ? 0.5 * s.size.z() : 0.0;
    segs.push_back({leg, w * Eigen::Vector3d(0, 0, -half), w * Eigen::Vector3d(0, 0, half), s.size.x()});
  }
  double best = 1e9;
  for (size_t i = 0; i < segs.size(); ++i)
    for (size_t j = i + 1; j < segs.size(); ++j)
      if (segs[i].leg != segs[j].leg)
        best = std::min(best, segmentDistance(segs[i].a, segs[i].b, segs[j].a, segs[j].b) - segs[i].r - segs[j].r);
  return best;
}

double rollOf(const Eigen::Matrix3d& r) { return std::atan2(r(2, 1), r(2, 2)); }
double pitchOf(const Eigen::Matrix3d& r) { return std::asin(std::clamp(-r(2, 0), -1.0, 1.0)); }
double yawOfR(const Eigen::Matrix3d& r) { return std::atan2(r(1, 0), r(0, 0)); }

/// The estimate's error against the truth at one tick.
struct EstimateError {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< estimate - truth [m]
  double yaw = 0.0, roll = 0.0, pitch = 0.0;           ///< estimate - truth [rad], wrapped
  double velocity = 0.0;                               ///< |v_est - v_true| [m/s]
};
EstimateError estimateError(const hexapod_control::BodyState& e, const hexapod_sim::SimState& st) {
  EstimateError d;
  const Eigen::Matrix3d rt = st.base_orientation.toRotationMatrix();
  d.position = e.position - st.base_position;
  d.yaw = std::remainder(yawOfR(e.rotation) - yawOfR(rt), 2 * M_PI);
  d.roll = std::remainder(rollOf(e.rotation) - rollOf(rt), 2 * M_PI);
  d.pitch = pitchOf(e.rotation) - pitchOf(rt);
  d.velocity = (e.velocity - st.base_linear_velocity).norm();
  return d;
}

}  // namespace

hexapod_description::RobotDescription loadRobot(const std::string& dir) {
  return hexapod_description::loadRobotDescription(dir + "/urdf/hexapod.urdf", dir + "/config/robot.yaml");
}

Result run(const hexapod_description::RobotDescription& robot, const Scenario& s,
           const std::function<void(double, const hexapod_sim::SimState&, const Controller&)>& on_tick) {
  Result res;
  const hexapod_sim::Terrain terrain = makeTerrain(s);
  hexapod_sim::SimConfig sc = s.sim ? *s.sim : hexapod_sim::SimConfig{};
  const double depth = s.controller.body.body_height - robot.legs[0].foot_radius;
  if (sc.spawn_q.size() == 0) sc.spawn_q = hexapod_description::stanceJointPositions(robot, s.controller.nominal_reach, depth);
  if (!s.sim) sc.spawn_position = Eigen::Vector3d(0, 0, s.controller.body.body_height + 0.01);
  hexapod_sim::SensorProfile profile =
      s.sensors ? *s.sensors : hexapod_sim::SensorProfile::byName(s.sensor_profile, "Scenario.sensor_profile");
  profile.foot_switches.enabled = s.foot_switches;
  if (!s.sim) {
    sc.actuators = s.actuator_profile.empty()
                       ? profile.actuators
                       : hexapod_sim::SensorProfile::byName(s.actuator_profile, "Scenario.actuator_profile").actuators;
    if (s.actuators) sc.actuators = *s.actuators;
  }
  hexapod_sim::Simulator sim(robot, terrain, sc);
  hexapod_sim::SensorModel sensors(profile, sim.jointEffort(), sc.dt, s.sensor_seed);
  hexapod_description::SensorData measured = sensors.measure(sim.state());
  Controller ctrl(robot, s.controller);
  if (!s.timeline && !s.blind && s.use_true_heights)
    ctrl.setHeightFunction([&terrain](double x, double y) { return hexapod_sim::terrainHeightAt(terrain, x, y); });
  std::unique_ptr<PerceptionTimeline> timeline;
  if (s.timeline) timeline = std::make_unique<PerceptionTimeline>(robot, *s.timeline, ctrl);
  hexapod_sim::WalkMetrics metrics(robot.numLegs(), &terrain);

  const double dt = sim.config().dt;
  const double t_cmd0 = s.settle_time, t_cmd1 = s.settle_time + s.duration;
  const double t_end = t_cmd1 + s.tail_time;
  const double stand_window0 = std::min(s.controller.stand_up_duration + 1.0, t_cmd0);
  bool commanding = false, stopped_early = false;
  Eigen::Vector3d p_cmd0 = Eigen::Vector3d::Zero();
  double yaw0 = 0, yaw_prev = 0, yaw_unwrapped = 0, t_stop = t_cmd1;
  // steady window for the mean speed: skip the first 1.5 s of the command (acceleration)
  Eigen::Vector3d p_steady0 = Eigen::Vector3d::Zero();
  double t_steady0 = -1;
  std::vector<double> tick_us;
  tick_us.reserve(static_cast<size_t>(t_end / dt) + 10);
  const auto wall0 = std::chrono::steady_clock::now();
  std::vector<bool> contact(robot.numLegs());
  std::vector<double> slip(robot.numLegs());
  std::vector<Eigen::Vector3d> cpoint(robot.numLegs());
  EstimateError err0, err;
  bool have_err0 = false, err_final = false;
  double rp_sq = 0.0, vel_sq = 0.0;
  long err_n = 0;
  try {
    while (sim.time() < t_end) {
      const hexapod_sim::SimState& st = sim.state();
      const double t = st.time;
      const double yaw = yawOf(st.base_orientation);
      yaw_unwrapped += std::remainder(yaw - yaw_prev, 2 * M_PI);
      yaw_prev = yaw;
      VelocityCommand cmd;
      const bool in_cmd = !s.driver && t >= t_cmd0 && t < t_cmd1 && !stopped_early;
      if (in_cmd) cmd = s.command;
      if (s.driver && !s.driver(t, st, ctrl, cmd)) break;
      if (in_cmd && !commanding) {
        commanding = true;
        p_cmd0 = st.base_position;
        yaw0 = yaw_unwrapped;
      }
      if (commanding && t_steady0 < 0 && t >= t_cmd0 + 1.5) {
        t_steady0 = t;
        p_steady0 = st.base_position;
      }
      if (commanding && !stopped_early && st.base_position.x() > s.stop_at_x) {
        stopped_early = true;
        t_stop = t;
      }
      if (commanding && (t >= t_cmd1 || stopped_early) && res.distance == 0.0) {
        const Eigen::Vector3d d = st.base_position - p_cmd0;
        res.distance_x = d.x();
        res.distance = d.head<2>().norm();
        res.yaw_change = yaw_unwrapped - yaw0;
        if (t_steady0 >= 0 && t > t_steady0 + 0.5) {
          const Eigen::Vector3d ds = st.base_position - p_steady0;
          const double T = t - t_steady0;
          Eigen::Vector2d dir(s.command.vx, s.command.vy);
          if (dir.norm() > 1e-9) {
            dir = Eigen::Rotation2Dd(yaw0) * dir.normalized();
            res.mean_speed = ds.head<2>().dot(dir) / T;
            res.lateral_speed = (ds.x() * -dir.y() + ds.y() * dir.x()) / T;
          }
        }
      }
      if (timeline) timeline->deliver(t);
      const auto c0 = std::chrono::steady_clock::now();
      const hexapod_description::JointCommandData jc = ctrl.update(measured, cmd);
      tick_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - c0).count());
      if (timeline) timeline->afterUpdate(t, sim, measured);
      // the estimate of this tick against the truth of this tick, over the command window
      if (commanding && !err_final && ctrl.estimator().ready()) {
        err = estimateError(ctrl.bodyEstimate(), st);
        if (!have_err0) {
          err0 = err;
          have_err0 = true;
        }
        rp_sq += err.roll * err.roll + err.pitch * err.pitch;
        vel_sq += err.velocity * err.velocity;
        err_n += 1;
        if (t >= t_cmd1 || stopped_early) err_final = true;
      }
      std::string why;
      if (!sim.setCommand(jc, &why)) {
        res.error = "command rejected: " + why;
        break;
      }
      sim.step();
      const hexapod_sim::SimState& st2 = sim.state();
      measured = sensors.measure(st2);
      for (int i = 0; i < robot.numLegs(); ++i) {
        contact[i] = st2.feet[i].in_contact;
        slip[i] = st2.feet[i].slip_speed;
        cpoint[i] = st2.feet[i].point;
      }
      // With a driver the experimenter keeps its own metrics (walk_run.cpp): no second set on the 1 kHz loop.
      if (!s.driver) {
        const bool recording = commanding && st2.time <= std::max(t_stop, t_cmd1) + 0.5;
        metrics.update(st2.time, contact, slip, cpoint, st2.base_position, st2.base_orientation, recording);
      }
      if (st2.time >= stand_window0 && st2.time < t_cmd0) {
        const double zt = ctrl.bodyTarget().position.z();
        res.height_err_max = std::max(res.height_err_max, std::abs(st2.base_position.z() - zt));
        const Eigen::Matrix3d r = st2.base_orientation.toRotationMatrix();
        const double roll = std::atan2(r(2, 1), r(2, 2)), pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
        res.roll_pitch_max = std::max({res.roll_pitch_max, std::abs(roll), std::abs(pitch)});
      }
      if (on_tick) on_tick(st2.time, st2, ctrl);
      if (st2.tick % 10 == 0) {  // self-collision check (capsule model of the legs' colliders)
        const double clearance = legClearance(sim, robot);
        res.min_leg_clearance = std::min(res.min_leg_clearance, clearance);
        if (clearance < 0.0) ++res.self_collision_samples;
      }
      // fall detection over the whole run (not only the recorded window)
      const Eigen::Matrix3d r = st2.base_orientation.toRotationMatrix();
      double ground = hexapod_sim::terrainHeightAt(terrain, st2.base_position.x(), st2.base_position.y());
      if (!std::isfinite(ground)) ground = 0.0;
      if (st2.base_position.z() - ground < 0.08 || r(2, 2) < std::cos(0.6)) {
        res.fell = true;
        break;
      }
    }
  } catch (const std::exception& e) {
    res.error = e.what();
  }
  if (timeline) {
    timeline->drain();
    res.timeline = timeline->stats();
  }
  res.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  res.sim_time = sim.time();
  res.rtf = res.wall_time > 0 ? res.sim_time / res.wall_time : 0.0;
  res.walk = metrics.totals();
  res.fell = res.fell || res.walk.fell;
  const double expected_yaw = s.command.yaw_rate * ((stopped_early ? t_stop : t_cmd1) - t_cmd0);
  res.yaw_change_total = commanding ? yaw_unwrapped - yaw0 : 0.0;
  res.commanded_yaw = expected_yaw;
  res.heading_drift = std::abs(res.yaw_change_total - expected_yaw);
  res.qp_failures = ctrl.qpFailures();
  res.steps = ctrl.currentStep();
  res.planned_steps = ctrl.plannedSteps();
  res.blind_steps = ctrl.blindSteps();
  res.final_x = sim.state().base_position.x();
  if (have_err0) {
    res.est_pos_drift = (err.position - err0.position).head<2>().norm();
    res.est_pos_drift_pct = res.distance > 1e-3 ? 100.0 * res.est_pos_drift / res.distance : 0.0;
    res.est_yaw_drift = std::abs(std::remainder(err.yaw - err0.yaw, 2 * M_PI));
    res.est_rp_rms = std::sqrt(rp_sq / (2.0 * static_cast<double>(err_n)));
    res.est_vel_rms = std::sqrt(vel_sq / static_cast<double>(err_n));
    res.est_z_err = std::abs(err.position.z());
  }
  if (!tick_us.empty()) {
    res.tick_us_median = hexapod_description::percentile(tick_us, 0.5);
    res.tick_us_p99 = hexapod_description::percentile(tick_us, 0.99);
  }
  return res;
}

}  // namespace hexapod_integration
