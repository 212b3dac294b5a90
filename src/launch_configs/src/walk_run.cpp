#include "launch_configs/walk_run.h"

#include <hexapod_description/validation.h>
#include <hexapod_sim/terrain.h>

#include <cmath>
#include <deque>
#include <memory>

namespace launch_configs {

void WalkRunConfig::validate() const {
  namespace v = hexapod_description::validation;
  v::requireRange("WalkRunConfig.speed", speed, -0.5, 0.5, "m/s");
  v::requireRange("WalkRunConfig.lateral_speed", lateral_speed, -0.5, 0.5, "m/s");
  v::requireRange("WalkRunConfig.yaw_rate", yaw_rate, -1.5, 1.5, "rad/s");
  v::requireRange("WalkRunConfig.distance", distance, 0.0, 100.0, "m");
  v::requireRange("WalkRunConfig.walk_duration", walk_duration, 0.0, 1000.0, "s");
  v::requireRange("WalkRunConfig.timeout", timeout, 1.0, 3600.0, "s");
  v::requireRange("WalkRunConfig.stand_time", stand_time, 0.0, 60.0, "s");
  v::requireRange("WalkRunConfig.stop_time", stop_time, 0.0, 60.0, "s");
  v::requireRange("WalkRunConfig.map_every", map_every, 1, 1000);
  v::requireRange("WalkRunConfig.estimate_every", estimate_every, 1, 1000);
}

namespace {

BodyState truthState(const hexapod_sim::SimState& s) {
  BodyState b;
  b.stamp = s.time;
  b.position = s.base_position;
  b.orientation = s.base_orientation;
  b.velocity = s.base_linear_velocity;
  return b;
}

BodyState estimateState(double t, const hexapod_control::BodyState& e) {
  BodyState b;
  b.stamp = t;
  b.position = e.position;
  b.orientation = Eigen::Quaterniond(e.rotation).normalized();
  b.velocity = e.velocity;
  return b;
}

}  // namespace

RunReport runWalk(const hexapod_description::RobotDescription& robot, hexapod_integration::Scenario scenario,
                  const WalkRunConfig& config) {
  config.validate();
  enum class Phase { kWaitStanding, kWalk, kStop, kDone };
  RunReport report;
  report.label = config.label;
  report.terrain = config.terrain_path;
  report.sensor_profile = config.sensor_profile;
  report.result = "timeout";

  const hexapod_sim::Terrain terrain =
      scenario.terrain_file.empty() ? hexapod_sim::flatTerrain(0.0) : hexapod_sim::loadTerrainFile(scenario.terrain_file);
  hexapod_sim::WalkMetrics metrics(robot.numLegs(), &terrain);
  EstimatorErrorMetrics estimator_error;
  MapErrorStats map_error;
  std::deque<StatePair> recent;  // the last second of (estimate, truth) pairs, one per tick, for the maps
  Phase phase = Phase::kWaitStanding;
  double walk_start = 0, walk_end = 0;
  Eigen::Vector2d p0 = Eigen::Vector2d::Zero(), p1 = Eigen::Vector2d::Zero();
  std::string reason = "timeout";
  double adjustment_sum = 0;
  int adjustment_n = 0;
  std::uint64_t maps_seen = 0, estimates = 0, tick = 0;
  bool fell = false;
  auto walking = [&](double stamp) {
    return phase != Phase::kWaitStanding && stamp >= walk_start && (phase == Phase::kWalk || stamp <= walk_end);
  };

  // Every plan and map as it reaches the controller (the recorder's /foothold_plan and /elevation_map).
  if (scenario.timeline) {
    scenario.timeline->on_plan = [&](const hexapod_integration::PlanEvent& e) {
      if (phase != Phase::kWalk) return;
      const auto status = static_cast<int>(e.result.status);
      ++report.plan_status[status];
      if (e.result.status == hexapod_planner::FootholdStatus::kOk && !e.result.footholds.empty()) {
        double moved = 0;
        for (std::size_t k = 0; k < e.result.footholds.size() && k < e.request.preplanned.size(); ++k)
          moved += (e.result.footholds[k] - e.request.preplanned[k]).head<2>().norm();
        adjustment_sum += moved / static_cast<double>(e.result.footholds.size());
        ++adjustment_n;
      }
    };
    scenario.timeline->on_map = [&](const hexapod_integration::MapProduct& m) {
      if (!walking(m.stamp)) return;
      if (maps_seen++ % static_cast<std::uint64_t>(config.map_every) != 0) return;
      const StatePair* best = nullptr;
      for (const auto& p : recent)
        if (!best || std::abs(p.truth.stamp - m.stamp) < std::abs(best->truth.stamp - m.stamp)) best = &p;
      if (!best || std::abs(best->truth.stamp - m.stamp) > 1e-6) {
        ++report.maps_unpaired;
        return;
      }
      const auto height = [&terrain](double x, double y) { return hexapod_sim::terrainHeightAt(terrain, x, y); };
      accumulateMapError(*m.grid, best->estimate, best->truth, height, config.map_options, map_error);
    };
  }

  BodyState truth_now;
  std::vector<bool> contact(robot.numLegs());
  std::vector<double> slip(robot.numLegs());
  std::vector<Eigen::Vector3d> point(robot.numLegs());
  scenario.driver = [&](double t, const hexapod_sim::SimState& st, const hexapod_control::Controller& ctrl,
                        hexapod_integration::VelocityCommand& cmd) {
    // the truth of this tick: contacts and attitude, estimator pairs (the estimate of the previous update)
    for (int i = 0; i < robot.numLegs(); ++i) {
      contact[i] = st.feet[i].in_contact;
      slip[i] = st.feet[i].slip_speed;
      point[i] = st.feet[i].point;
    }
    metrics.update(t, contact, slip, point, st.base_position, st.base_orientation, phase == Phase::kWalk);
    fell = fell || metrics.totals().fell;
    // the estimate here is the last update's, of the measurement of the previous tick: paired with that truth
    const BodyState truth_prev = truth_now;
    truth_now = truthState(st);
    if (tick > 0 && ctrl.estimator().ready()) {
      const StatePair pair{estimateState(truth_prev.stamp, ctrl.bodyEstimate()), truth_prev};
      recent.push_back(pair);
      while (recent.size() > 1000) recent.pop_front();
      if (tick % static_cast<std::uint64_t>(config.estimate_every) == 0) {
        ++estimates;
        if (walking(t)) estimator_error.add(pair);
      }
    }
    ++tick;
    const Eigen::Vector2d pos = st.base_position.head<2>();
    switch (phase) {
      case Phase::kWaitStanding:
        if (ctrl.mode() == hexapod_control::Controller::Mode::kStanding && t >= config.stand_time) {
          phase = Phase::kWalk;
          walk_start = t;
          p0 = pos;
        } else if (t > config.timeout) {
          reason = "controller never reported standing";
          return false;
        }
        break;
      case Phase::kWalk: {
        const double travelled = (pos - p0).norm();
        const bool reached =
            config.walk_duration > 0 ? t - walk_start >= config.walk_duration : travelled >= config.distance;
        if (reached || fell || t - walk_start > config.timeout) {
          walk_end = t;
          p1 = pos;
          phase = Phase::kStop;
          reason = reached ? "completed" : fell ? "fell" : "timeout";
        } else {
          cmd.vx = config.speed;
          cmd.vy = config.lateral_speed;
          cmd.yaw_rate = config.yaw_rate;
        }
        break;
      }
      case Phase::kStop:
        if (t - walk_end >= config.stop_time || fell) {
          phase = Phase::kDone;
          return false;
        }
        break;
      case Phase::kDone:
        return false;
    }
    return true;
  };
  // the harness's own end: well after the experimenter's timeouts
  scenario.settle_time = 0.0;
  scenario.duration = 2.0 * config.timeout + config.stand_time + config.stop_time + 10.0;
  scenario.tail_time = 0.0;
  const hexapod_integration::Result res = hexapod_integration::run(robot, scenario);
  if (!res.error.empty()) reason = "error: " + res.error;
  if (res.fell && phase == Phase::kWalk) {  // the harness stopped the run on a fall before the driver saw it
    walk_end = res.sim_time;
    reason = "fell";
  }
  if (phase == Phase::kWalk || (phase == Phase::kStop && p1 == Eigen::Vector2d::Zero())) p1 = p0;

  report.result = reason;
  report.walk = metrics.totals();
  report.walk.fell = report.walk.fell || res.fell;
  report.distance = (p1 - p0).norm();
  report.walk_time = walk_end - walk_start;
  report.mean_plan_adjustment = adjustment_n ? adjustment_sum / adjustment_n : 0.0;
  report.blind_steps = res.blind_steps;
  report.planned_steps = res.planned_steps;
  report.qp_failures = res.qp_failures;
  report.estimator = estimator_error.totals();
  report.estimator_messages = estimates;
  report.map = map_error;
  report.extra["clock"] = "sim";
  report.extra["sim_time"] = res.sim_time;
  if (scenario.timeline) {
    const hexapod_integration::TimelineStats& ts = res.timeline;
    report.extra["timeline"] = {
        {"map_latency", scenario.timeline->map_latency}, {"plan_latency", scenario.timeline->plan_latency},
        {"frames", ts.frames},   {"frames_without_pose", ts.frames_without_pose}, {"maps", ts.maps},
        {"requests", ts.requests}, {"plans_offered", ts.plans_offered},
        {"plans_applied", ts.plans_applied}, {"plans_late", ts.plans_late},
        {"plans_wrong_step", ts.plans_wrong_step}, {"plans_no_map", ts.plans_no_map}};
  }
  nlohmann::ordered_json wall = {{"run_wall_time", res.wall_time}, {"real_time_factor", res.rtf},
                                 {"tick_us_median", res.tick_us_median}, {"tick_us_p99", res.tick_us_p99}};
  if (scenario.timeline) {
    const hexapod_integration::TimelineStats& ts = res.timeline;
    wall["timeline_waits"] = ts.waits;
    wall["timeline_wait_ms"] = ts.wait_ms;
    wall["render_ms"] = ts.render_ms;
    wall["fusion_ms"] = ts.fusion_ms;
    wall["plan_ms"] = ts.plan_ms;
  }
  report.extra["wall"] = wall;
  return report;
}

}  // namespace launch_configs
