// hexapod_closed_loop: runs one closed-loop scenario (Bullet + controller, no ROS) and prints metrics.
//   hexapod_closed_loop [--scenario stand|walk|turn|side|strips] [--seed N] [--vx V] [--vy V] [--wz W]
//                       [--duration S] [--stop-x X] [--tsw S] [--hz M] [--no-wait] [--true-heights] [--set field=value] [--trace FILE]
//                       [--terrain FILE] [--perceptive [--map-latency S] [--plan-latency S] [--serial]]
//   --perceptive: camera -> elevation map -> foothold plans on the simulated timeline (PerceptionTimeline, the
//   deterministic lockstep mode) with the cores' default configurations (the experiment's deterministic_walk
//   reads the packages' YAML files instead).
#include "hexapod_integration/closed_loop_harness.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#ifndef HEXAPOD_DESCRIPTION_DIR
#define HEXAPOD_DESCRIPTION_DIR ""
#endif
#ifndef HEXAPOD_SIM_TERRAIN_DIR
#define HEXAPOD_SIM_TERRAIN_DIR ""
#endif

using namespace hexapod_integration;

int main(int argc, char** argv) {
  std::string scenario = "walk", trace, desc_dir = HEXAPOD_DESCRIPTION_DIR, terrain_dir = HEXAPOD_SIM_TERRAIN_DIR;
  Scenario s;
  s.command.vx = 0.2;
  s.duration = 15.0;
  bool vx_set = false, dur_set = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "missing value for %s\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--scenario") scenario = next();
    else if (a == "--seed") s.seed = std::atoi(next());
    else if (a == "--vx") { s.command.vx = std::atof(next()); vx_set = true; }
    else if (a == "--vy") s.command.vy = std::atof(next());
    else if (a == "--wz") s.command.yaw_rate = std::atof(next());
    else if (a == "--duration") { s.duration = std::atof(next()); dur_set = true; }
    else if (a == "--stop-x") s.stop_at_x = std::atof(next());
    else if (a == "--tsw") s.controller.gait.swing_duration = s.controller.gait.stance_duration = std::atof(next());
    else if (a == "--hz") s.controller.swing.step_height = std::atof(next());
    else if (a == "--height") s.controller.body.body_height = std::atof(next());
    else if (a == "--no-wait") s.controller.gait.wait_for_touchdown = false;
    else if (a == "--true-heights") {  // Eq. 3 heights from the true terrain (a perfect elevation map, no planner)
      s.blind = false;
      s.use_true_heights = true;
    }
    else if (a == "--set") {  // tuning: --set name=value for a few controller fields
      const std::string kv = next();
      const auto eq = kv.find('=');
      const std::string k = kv.substr(0, eq);
      const double v = std::atof(kv.substr(eq + 1).c_str());
      auto& c = s.controller;
      if (k == "early_touchdown_phase") c.early_touchdown_phase = v;
      else if (k == "stance_kp") c.joints.stance_kp = v;
      else if (k == "stance_kd") c.joints.stance_kd = v;
      else if (k == "swing_kp") c.joints.swing_kp = v;
      else if (k == "search_speed") c.swing.search_speed = v;
      else if (k == "max_touchdown_wait") c.gait.max_touchdown_wait = v;
      else if (k == "impedance_kp") c.impedance.kp.setConstant(v);
      else if (k == "impedance_kd") c.impedance.kd.setConstant(v);
      else if (k == "mu") c.cbc.mu = v;
      else if (k == "contact_force_on") c.contact.force_on = v;
      else if (k == "touchdown_max_speed") c.touchdown_max_speed = v;
      else if (k == "init_duration") c.estimator.init_duration = v;
      else if (k == "gyro_bias_walk") c.estimator.gyro_bias_walk = v;
      else if (k == "contact_force_off") c.contact.force_off = v;
      else if (k == "height_time_constant") c.body.height_time_constant = v;
      else if (k.rfind("act_", 0) == 0) {  // the actuator model: act_tau, act_delay, act_coulomb, act_viscous
        if (!s.actuators) s.actuators = hexapod_sim::SensorProfile::byName(s.sensor_profile).actuators;
        if (k == "act_tau") s.actuators->time_constant = v;
        else if (k == "act_delay") s.actuators->delay_ticks = static_cast<int>(v);
        else if (k == "act_coulomb") s.actuators->coulomb_friction = v;
        else if (k == "act_viscous") s.actuators->viscous_friction = v;
        else {
          std::fprintf(stderr, "unknown --set field %s\n", k.c_str());
          return 2;
        }
      }
      else {
        std::fprintf(stderr, "unknown --set field %s\n", k.c_str());
        return 2;
      }
    }
    else if (a == "--profile") s.sensor_profile = next();
    else if (a == "--actuators") s.actuator_profile = next();
    else if (a == "--no-foot-switches") s.foot_switches = false;
    else if (a == "--sensor-seed") s.sensor_seed = std::strtoull(next(), nullptr, 10);
    else if (a == "--trace") trace = next();
    else if (a == "--terrain") s.terrain_file = next();
    else if (a == "--perceptive") {
      if (!s.timeline) s.timeline = TimelineSetup{};
    } else if (a == "--map-latency") {
      if (!s.timeline) s.timeline = TimelineSetup{};
      s.timeline->map_latency = std::atof(next());
    } else if (a == "--plan-latency") {
      if (!s.timeline) s.timeline = TimelineSetup{};
      s.timeline->plan_latency = std::atof(next());
    } else if (a == "--serial") {
      if (!s.timeline) s.timeline = TimelineSetup{};
      s.timeline->parallel = false;
    }
    else if (a == "--description-dir") desc_dir = next();
    else if (a == "--terrain-dir") terrain_dir = next();
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (scenario == "stand") {
    s.command = VelocityCommand();
    s.settle_time = 12.0;
    s.duration = 0.0;
    s.tail_time = 0.0;
  } else if (scenario == "turn") {
    if (!vx_set) s.command.vx = 0.0;
    if (s.command.yaw_rate == 0.0) s.command.yaw_rate = 0.5;
    if (!dur_set) s.duration = M_PI / 2 / std::abs(s.command.yaw_rate);
  } else if (scenario == "side") {
    if (!vx_set) s.command.vx = 0.0;
    if (s.command.vy == 0.0) s.command.vy = 0.1;
    if (!dur_set) s.duration = 10.0;
  } else if (scenario == "strips") {
    if (s.terrain_file.empty()) s.terrain_file = terrain_dir + "/strips.yaml";
    if (!vx_set) s.command.vx = 0.15;
    if (!dur_set) s.duration = 30.0;
    if (s.stop_at_x > 1e8) s.stop_at_x = 3.0;
  } else if (scenario != "walk") {
    std::fprintf(stderr, "unknown scenario %s\n", scenario.c_str());
    return 2;
  }
  std::ofstream tr;
  if (!trace.empty()) tr.open(trace);
  const auto robot = loadRobot(desc_dir);
  const auto r = run(robot, s, [&](double t, const hexapod_sim::SimState& st, const Controller& c) {
    if (!tr.is_open() || static_cast<long>(std::lround(t * 1000)) % 10) return;
    tr << t << ' ' << st.base_position.transpose() << ' ' << c.bodyTarget().position.transpose() << ' '
       << c.bodyEstimate().position.transpose() << ' ' << static_cast<int>(c.mode());
    for (int i = 0; i < static_cast<int>(c.legs().size()); ++i) {
      const auto& l = c.legs()[i];
      tr << ' ' << static_cast<int>(l.mode) << ' ' << l.contact << ' ' << l.force.z() << ' ' << c.contacts().force(i).z()
         << ' ' << st.feet[i].in_contact << ' ' << l.swing_phase << ' ' << l.foot_velocity.z();
    }
    tr << '\n';
  });
  std::printf("scenario=%s seed=%d fell=%d error='%s' sim_time=%.2f rtf=%.1f dist_x=%.3f dist=%.3f mean_speed=%.4f "
              "lateral_speed=%.4f yaw_change_deg=%.2f yaw_total_deg=%.2f heading_drift_deg=%.2f stand_height_err=%.4f "
              "stand_roll_pitch_deg=%.3f slips=%d touchdowns=%d edge_touchdowns=%d roll_var=%.2e pitch_var=%.2e "
              "qp_failures=%u steps=%u final_x=%.3f tick_us_median=%.2f tick_us_p99=%.2f self_collisions=%d "
              "min_leg_clearance=%.4f profile=%s est_pos_drift=%.4f est_pos_drift_pct=%.2f est_yaw_drift_deg=%.3f "
              "est_rp_rms_deg=%.3f est_vel_rms=%.4f est_z_err=%.4f\n",
              scenario.c_str(), s.seed, r.fell, r.error.c_str(), r.sim_time, r.rtf, r.distance_x, r.distance,
              r.mean_speed, r.lateral_speed, r.yaw_change * 180 / M_PI, r.yaw_change_total * 180 / M_PI, r.heading_drift * 180 / M_PI,
              r.height_err_max, r.roll_pitch_max * 180 / M_PI, r.walk.slips, r.walk.touchdowns,
              r.walk.edge_touchdowns, r.walk.roll_variance, r.walk.pitch_variance, r.qp_failures, r.steps, r.final_x,
              r.tick_us_median, r.tick_us_p99, r.self_collision_samples, r.min_leg_clearance, s.sensor_profile.c_str(),
              r.est_pos_drift, r.est_pos_drift_pct, r.est_yaw_drift * 180 / M_PI, r.est_rp_rms * 180 / M_PI,
              r.est_vel_rms, r.est_z_err);
  if (s.timeline)
    std::printf("timeline: frames=%lu maps=%lu requests=%lu plans_applied=%lu plans_late=%lu no_map=%lu planned_steps=%u "
                "blind_steps=%u waits=%lu wait_ms=%.0f render_ms=%.0f fusion_ms=%.0f plan_ms=%.1f\n",
                (unsigned long)r.timeline.frames, (unsigned long)r.timeline.maps, (unsigned long)r.timeline.requests,
                (unsigned long)r.timeline.plans_applied, (unsigned long)r.timeline.plans_late,
                (unsigned long)r.timeline.plans_no_map, r.planned_steps, r.blind_steps, (unsigned long)r.timeline.waits,
                r.timeline.wait_ms, r.timeline.render_ms, r.timeline.fusion_ms, r.timeline.plan_ms);
  return r.fell || !r.error.empty() ? 1 : 0;
}
