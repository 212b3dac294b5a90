// PerceptionTimeline: the depth camera, the elevation map and the foothold plans as events on the simulated
// timeline (ROS-free), for the deterministic lockstep mode of the closed-loop harness.
//
//  - Frame k is rendered at its stamp t_k (the camera rate's schedule of the bullet_sim nodelet), from the
//    simulator's state at that tick, and fused with the pose the robot knows at t_k: the state estimate,
//    the URDF camera mount and the measured joint angles for the self-filter capsules (what TF gives the
//    perception nodelet).
//  - The map built from it (ElevationMapper insert + extract, and the planner's NDCI costmap of it) becomes
//    visible to the controller and the planner at t_k + map_latency.
//  - A foothold request made at lift-off t_r is solved against the map visible at t_r and its plan reaches
//    the controller at t_r + plan_latency.
//  - The loop does not step past the time at which a result is due until the result exists (deliver()
//    waits), so the run is the same whatever the machine's speed: with a seed and settings fixed, the same
//    touchdowns and the same slips, bit for bit. Fusion runs on a worker thread in parallel with the
//    physics (`parallel`); the result does not depend on it.
//
// The latencies are sim-time parameters; the defaults are make bench's p95 (docs/performance.md), so the
// robot gets no fresher data than the ROS stack gives it on this machine.
#pragma once

#include <hexapod_control/controller.h>
#include <hexapod_description/grid.h>
#include <hexapod_description/robot_description.h>
#include <hexapod_perception/elevation_mapper.h>
#include <hexapod_planner/foothold_optimizer.h>
#include <hexapod_planner/ndci_costmap.h>
#include <hexapod_sim/depth_camera.h>
#include <hexapod_sim/simulator.h>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace hexapod_integration {

/// One map as its consumers see it.
struct MapProduct {
  double stamp = 0.0;       ///< the frame's stamp [s] (sim time)
  double visible_at = 0.0;  ///< stamp + map_latency [s]
  std::shared_ptr<const hexapod_description::TerrainGrid> grid;        ///< elevation + edge (the /elevation_map)
  std::shared_ptr<const hexapod_planner::GridLayer> elevation;          ///< the planner's copy of the elevation layer
  std::shared_ptr<const hexapod_planner::NdciCostmap> costmap;          ///< the planner's costmap of it
  Eigen::Vector3d estimate_position = Eigen::Vector3d::Zero();          ///< base position estimate at the stamp
  Eigen::Matrix3d estimate_rotation = Eigen::Matrix3d::Identity();
  std::size_t points_in = 0, points_out = 0;
  double fusion_ms = 0.0;   ///< wall time of insert + extract + costmap on the worker [ms]
};

/// One foothold plan, as requested and as delivered.
struct PlanEvent {
  hexapod_control::FootholdRequestData request;
  hexapod_planner::FootholdResult result;
  double requested_at = 0.0, delivered_at = 0.0;  ///< [s] sim time
  bool offered = false;  ///< OK / max-iterations: handed to Controller::applyPlan (else the preplanned stay)
  hexapod_control::Controller::PlanVerdict verdict = hexapod_control::Controller::PlanVerdict::kRejected;
};

struct TimelineSetup {
  hexapod_sim::CameraConfig camera;
  double camera_rate = 30.0;                       ///< [Hz] (bullet_sim rates/camera)
  hexapod_perception::ElevationMapperConfig mapper;
  bool self_filter = true;                         ///< remove the legs from the clouds (perception self_filter/enabled)
  double self_filter_radius = 0.04;                ///< [m]
  hexapod_planner::NdciConfig ndci;
  hexapod_planner::FootholdOptimizerConfig optimizer;  ///< max_time is raised to its maximum: a wall-time limit
                                                       ///< would make the plan depend on the machine's load
  double map_timeout = 1.0;                        ///< [s] a map older than this at the request: no plan
  double max_adjustment = 0.0;                     ///< [m] sent with each request; <= 0: the planner's default
  bool use_elevation_map = true;                   ///< the controller's Eq. 3 heights from the map
  double map_latency = 0.012;                      ///< [s] sim time from a frame's stamp to its map's use
  double plan_latency = 0.001;                     ///< [s] sim time from a request to its plan's use
  bool parallel = true;                            ///< fuse on a worker thread (same result either way)
  std::function<void(const MapProduct&)> on_map;   ///< each map, when it becomes visible
  std::function<void(const PlanEvent&)> on_plan;   ///< each plan, when it is delivered
  /// Throws hexapod_description::ParameterError naming the field ("TimelineSetup.map_latency").
  void validate() const;
};

struct TimelineStats {
  std::uint64_t frames = 0, frames_without_pose = 0, maps = 0, requests = 0, plans_offered = 0, plans_applied = 0, plans_late = 0,
                plans_wrong_step = 0, plans_no_map = 0;
  std::uint64_t waits = 0;      ///< deliveries that had to wait for the worker
  double wait_ms = 0.0;         ///< wall time the loop waited for results [ms]
  double render_ms = 0.0;       ///< wall time of the camera renders [ms]
  double fusion_ms = 0.0;       ///< wall time of the fusion jobs [ms]
  double plan_ms = 0.0;         ///< wall time of the solves [ms]
};

/// Pose of a URDF link in the base link's frame for joint angles q (leg order: 3 per leg, as SensorData::q),
/// through the URDF's fixed and revolute joints (what robot_state_publisher gives TF). Throws
/// std::invalid_argument if the link has no chain to the base link.
Eigen::Isometry3d linkInBase(const hexapod_description::RobotDescription& robot, const std::string& link,
                             const Eigen::VectorXd& q);

class PerceptionTimeline {
 public:
  /// Registers itself as `controller`'s foothold request callback.
  PerceptionTimeline(const hexapod_description::RobotDescription& robot, const TimelineSetup& setup,
                     hexapod_control::Controller& controller);
  ~PerceptionTimeline();
  PerceptionTimeline(const PerceptionTimeline&) = delete;
  PerceptionTimeline& operator=(const PerceptionTimeline&) = delete;

  /// Before the controller's update at sim time t: hands over every map and plan due at or before t
  /// (waiting for the worker if a map is not ready yet).
  void deliver(double t);
  /// After the controller's update at sim time t (the simulator not yet stepped): solves the requests made
  /// in that update, and renders and dispatches the frame due at t.
  void afterUpdate(double t, const hexapod_sim::Simulator& sim, const hexapod_description::SensorData& measured);
  /// Waits for the worker to finish its queue (end of a run).
  void drain();

  const TimelineStats& stats() const { return stats_; }
  const TimelineSetup& setup() const { return setup_; }

 private:
  struct FrameJob;
  void worker();
  void fuse(FrameJob& job);
  std::vector<hexapod_perception::SelfCapsule> capsules(const Eigen::Isometry3d& odom_T_base,
                                                        const Eigen::VectorXd& q) const;

  const hexapod_description::RobotDescription& robot_;
  TimelineSetup setup_;
  hexapod_control::Controller& controller_;
  std::unique_ptr<hexapod_sim::DepthCamera> camera_;
  std::unique_ptr<hexapod_perception::ElevationMapper> mapper_;  // the worker's
  hexapod_planner::FootholdOptimizer optimizer_;
  Eigen::Isometry3d base_T_optical_ = Eigen::Isometry3d::Identity();
  std::vector<std::vector<std::string>> self_chains_;  // per leg: thigh, shank, foot link

  double next_frame_ = 0.0;
  std::vector<hexapod_control::FootholdRequestData> new_requests_;
  std::deque<PlanEvent> pending_plans_;  // in request order = due order
  std::shared_ptr<const MapProduct> visible_map_;

  // frames in flight (main thread pushes, worker fills, main thread pops in order)
  std::mutex mutex_;
  std::condition_variable work_cv_, done_cv_;
  std::deque<std::shared_ptr<FrameJob>> jobs_;  // dispatched, not yet delivered (due order)
  std::deque<std::shared_ptr<FrameJob>> todo_;  // for the worker
  bool stop_ = false;
  std::thread thread_;
  TimelineStats stats_;
};

}  // namespace hexapod_integration
