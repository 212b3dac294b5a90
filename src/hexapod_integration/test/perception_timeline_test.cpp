// The deterministic lockstep mode's timeline (PerceptionTimeline in the closed-loop harness): the camera pose
// and self-filter chains against the simulator's own link poses, the latencies as the controller sees them,
// and the same run twice (and with the fusion on the loop's own thread) giving the same result bit for bit.
#include "hexapod_integration/closed_loop_harness.h"

#include <gtest/gtest.h>
#include <urdf_model/model.h>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace hexapod_integration;

namespace {
const hexapod_description::RobotDescription& robot() {
  static const auto r = loadRobot(HEXAPOD_DESCRIPTION_DIR);
  return r;
}

/// A perceptive walk of `distance` m over the strips course (seed 3), stopping on the truth's x.
Scenario perceptiveStrips(double distance) {
  Scenario s;
  s.terrain_file = std::string(HEXAPOD_SIM_TERRAIN_DIR) + "/strips.yaml";
  s.seed = 3;
  s.command.vx = 0.15;
  s.duration = distance / 0.15 + 4.0;
  s.stop_at_x = distance;
  s.tail_time = 0.5;
  s.timeline = TimelineSetup{};
  return s;
}

/// Everything a run's outcome is made of, for an exact comparison.
struct Trace {
  std::vector<double> touchdown_x, touchdown_y;  // every foot's position on each map delivery
  std::vector<double> map_stamps, plan_times;
  std::vector<double> footholds;
  Result result;
};

Trace runTraced(Scenario s) {
  Trace tr;
  s.timeline->on_map = [&](const MapProduct& m) { tr.map_stamps.push_back(m.stamp); };
  s.timeline->on_plan = [&](const PlanEvent& e) {
    tr.plan_times.push_back(e.delivered_at);
    for (const auto& f : e.result.footholds) tr.footholds.insert(tr.footholds.end(), {f.x(), f.y(), f.z()});
  };
  tr.result = run(robot(), s, [&](double, const hexapod_sim::SimState& st, const Controller&) {
    for (const auto& f : st.feet)
      if (f.in_contact) {
        tr.touchdown_x.push_back(f.point.x());
        tr.touchdown_y.push_back(f.point.y());
      }
  });
  return tr;
}
}  // namespace

TEST(PerceptionTimeline, LinkPosesMatchTheSimulator) {
  hexapod_sim::SimConfig sc;
  sc.spawn_q = hexapod_description::stanceJointPositions(robot(), 0.24, 0.23);
  for (int i = 0; i < sc.spawn_q.size(); ++i) sc.spawn_q[i] += 0.1 * std::sin(1.7 * i);  // not a symmetric pose
  hexapod_sim::Simulator sim(robot(), hexapod_sim::flatTerrain(0.0), sc);
  const Eigen::Isometry3d base = sim.linkPose(robot().base_link);
  std::vector<std::string> links = {robot().camera_optical_frame};
  for (const auto& leg : robot().legs) links.push_back(leg.foot_link);
  for (const auto& leg : robot().legs)
    for (const auto& j : leg.joints) links.push_back(robot().model->getJoint(j.name)->child_link_name);
  for (const auto& link : links) {
    const Eigen::Isometry3d expected = base.inverse() * sim.linkPose(link);
    const Eigen::Isometry3d got = linkInBase(robot(), link, sim.state().q);
    EXPECT_LT((got.translation() - expected.translation()).norm(), 1e-6) << link;
    EXPECT_LT((got.linear() - expected.linear()).norm(), 1e-6) << link;
  }
  EXPECT_THROW(linkInBase(robot(), "no_such_link", sim.state().q), std::invalid_argument);
}

TEST(PerceptionTimeline, MapsAndPlansAreUsedExactlyAtTheirLatency) {
  Scenario s = perceptiveStrips(1.5);
  s.timeline->map_latency = 0.040;
  s.timeline->plan_latency = 0.020;
  const double dt = 0.001;
  int maps = 0, plans = 0;
  s.timeline->on_map = [&](const MapProduct& m) {
    ++maps;
    EXPECT_NEAR(m.visible_at, m.stamp + 0.040, 1e-12);
  };
  s.timeline->on_plan = [&](const PlanEvent& e) {
    ++plans;
    EXPECT_GE(e.delivered_at, e.requested_at + 0.020 - 1e-9);  // never before request + L_plan
    EXPECT_LT(e.delivered_at, e.requested_at + 0.020 + dt - 1e-9);  // and at the first tick after it
  };
  // The controller's own clock on each map: setElevationMap is called with the frame's stamp, at the tick
  // stamp + L_map: check from the loop that no map newer than t - L_map is ever in use.
  double newest_visible = -1;
  s.timeline->on_map = [&, inner = s.timeline->on_map](const MapProduct& m) {
    inner(m);
    newest_visible = m.stamp;
  };
  const Result r = run(robot(), s, [&](double t, const hexapod_sim::SimState&, const Controller&) {
    if (newest_visible >= 0) {
      EXPECT_LE(newest_visible + 0.040, t + 1e-9);
    }
  });
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_FALSE(r.fell);
  EXPECT_GT(maps, 100);
  EXPECT_GT(plans, 10);
  EXPECT_EQ(r.timeline.maps, static_cast<std::uint64_t>(maps));
  EXPECT_GT(r.timeline.plans_applied, 10u);
  EXPECT_EQ(r.timeline.plans_late, 0u);
  std::printf("[latency] %lu frames, %lu maps, %lu requests, %lu applied, %lu waits, %.0f ms waited, rtf %.1f\n",
              (unsigned long)r.timeline.frames, (unsigned long)r.timeline.maps, (unsigned long)r.timeline.requests,
              (unsigned long)r.timeline.plans_applied, (unsigned long)r.timeline.waits, r.timeline.wait_ms, r.rtf);
}

TEST(PerceptionTimeline, APlanLaterThanTheDeadlineIsNeverUsed) {
  Scenario s = perceptiveStrips(0.6);
  s.timeline->plan_latency = s.controller.plan_deadline + 0.01;
  const Result r = run(robot(), s);
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_GT(r.timeline.plans_offered, 3u);
  EXPECT_EQ(r.timeline.plans_applied, 0u);
  EXPECT_EQ(r.timeline.plans_late, r.timeline.plans_offered);
  EXPECT_EQ(r.planned_steps, 0u);
}

TEST(PerceptionTimeline, TheSameRunTwiceIsIdenticalWithOrWithoutTheWorker) {
  const Scenario s = perceptiveStrips(1.5);
  const Trace a = runTraced(s);
  const Trace b = runTraced(s);
  Scenario serial = s;
  serial.timeline->parallel = false;
  const Trace c = runTraced(serial);
  for (const Trace* t : {&b, &c}) {
    EXPECT_EQ(t->touchdown_x, a.touchdown_x);
    EXPECT_EQ(t->touchdown_y, a.touchdown_y);
    EXPECT_EQ(t->map_stamps, a.map_stamps);
    EXPECT_EQ(t->plan_times, a.plan_times);
    EXPECT_EQ(t->footholds, a.footholds);
    EXPECT_EQ(t->result.walk.slips, a.result.walk.slips);
    EXPECT_EQ(t->result.final_x, a.result.final_x);
    EXPECT_EQ(t->result.est_pos_drift, a.result.est_pos_drift);
  }
  EXPECT_GT(a.footholds.size(), 30u);
  EXPECT_GT(a.result.planned_steps, 5u);
  std::printf("[determinism] %zu contact samples, %zu maps, %zu plans, %d slips, final x %.6f m; rtf %.1f / %.1f / "
              "%.1f (serial)\n",
              a.touchdown_x.size(), a.map_stamps.size(), a.plan_times.size(), a.result.walk.slips, a.result.final_x,
              a.result.rtf, b.result.rtf, c.result.rtf);
}
