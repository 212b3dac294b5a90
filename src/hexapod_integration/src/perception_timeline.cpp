#include "hexapod_integration/perception_timeline.h"

#include <hexapod_description/validation.h>

#include <urdf_model/model.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace hexapod_integration {
namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

}  // namespace

void TimelineSetup::validate() const {
  namespace v = hexapod_description::validation;
  camera.validate();
  v::requireRangeOpenLow("TimelineSetup.camera_rate", camera_rate, 0.0, 1000.0, "Hz");
  mapper.validate();
  v::requireRange("TimelineSetup.self_filter_radius", self_filter_radius, 0.0, 0.3, "m");
  optimizer.validate("TimelineSetup.optimizer.");
  v::requireRangeOpenLow("TimelineSetup.map_timeout", map_timeout, 0.0, 3600.0, "s");
  v::requireRange("TimelineSetup.max_adjustment", max_adjustment, 0.0, 0.5, "m");
  v::requireRange("TimelineSetup.map_latency", map_latency, 0.0, 1.0, "s");
  v::requireRange("TimelineSetup.plan_latency", plan_latency, 0.0, 1.0, "s");
}

Eigen::Isometry3d linkInBase(const hexapod_description::RobotDescription& robot_, const std::string& link,
                             const Eigen::VectorXd& q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  std::string name = link;
  for (int guard = 0; name != robot_.base_link; ++guard) {
    const auto l = robot_.model->getLink(name);
    if (!l || !l->parent_joint || guard > 64)
      throw std::invalid_argument("PerceptionTimeline: no chain from '" + robot_.base_link + "' to link '" + link + "'");
    const urdf::Joint& j = *l->parent_joint;
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS) {
      double angle = 0.0;
      for (int l = 0; l < robot_.numLegs(); ++l)
        for (int k = 0; k < 3; ++k)
          if (robot_.legs[l].joints[k].name == j.name && 3 * l + k < q.size()) angle = q[3 * l + k];
      motion.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z).normalized()).toRotationMatrix();
    } else if (j.type != urdf::Joint::FIXED) {
      throw std::invalid_argument("PerceptionTimeline: joint '" + j.name + "' is neither fixed nor revolute");
    }
    t = toIsometry(j.parent_to_joint_origin_transform) * motion * t;
    name = j.parent_link_name;
  }
  return t;
}

struct PerceptionTimeline::FrameJob {
  // inputs (main thread, before dispatch)
  double stamp = 0.0;
  hexapod_perception::Cloud cloud;
  Eigen::Isometry3f map_T_sensor = Eigen::Isometry3f::Identity();
  hexapod_perception::RobotPose robot;
  std::vector<hexapod_perception::SelfCapsule> self;
  Eigen::Isometry3d estimate = Eigen::Isometry3d::Identity();
  // output (worker), read by the main thread once done
  std::shared_ptr<MapProduct> product;
  std::string error;
  bool done = false;
};

PerceptionTimeline::PerceptionTimeline(const hexapod_description::RobotDescription& robot, const TimelineSetup& setup,
                                       hexapod_control::Controller& controller)
    : robot_(robot), setup_(setup), controller_(controller), optimizer_([&] {
        hexapod_planner::FootholdOptimizerConfig c = setup.optimizer;
        c.max_time = 10.0;  // the limit of the range: no wall-time cut-off (iterations and tolerances stop a solve)
        return c;
      }()) {
  setup_.validate();
  setup_.optimizer.max_time = 10.0;
  camera_ = std::make_unique<hexapod_sim::DepthCamera>(setup_.camera);
  mapper_ = std::make_unique<hexapod_perception::ElevationMapper>(setup_.mapper);
  if (!robot_.model) throw std::invalid_argument("PerceptionTimeline: the robot description has no URDF model");
  base_T_optical_ = linkInBase(robot_, setup_.camera.optical_frame, Eigen::VectorXd::Zero(3 * robot_.numLegs()));
  if (setup_.self_filter) {
    for (const auto& leg : robot_.legs) {
      std::vector<std::string> chain;
      for (int k = 1; k < 3; ++k) {
        const auto joint = robot_.model->getJoint(leg.joints[k].name);
        if (!joint) throw std::invalid_argument("PerceptionTimeline: no URDF joint " + leg.joints[k].name);
        chain.push_back(joint->child_link_name);
      }
      chain.push_back(leg.foot_link);
      self_chains_.push_back(chain);
    }
  }
  controller_.setFootholdRequestCallback(
      [this](const hexapod_control::FootholdRequestData& r) { new_requests_.push_back(r); });
  if (setup_.parallel) thread_ = std::thread([this] { worker(); });
}

PerceptionTimeline::~PerceptionTimeline() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  work_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  controller_.setFootholdRequestCallback(nullptr);
}

std::vector<hexapod_perception::SelfCapsule> PerceptionTimeline::capsules(const Eigen::Isometry3d& odom_T_base,
                                                                          const Eigen::VectorXd& q) const {
  std::vector<hexapod_perception::SelfCapsule> out;
  const float r = static_cast<float>(setup_.self_filter_radius);
  for (const auto& chain : self_chains_) {
    Eigen::Vector3f prev = Eigen::Vector3f::Zero();
    for (std::size_t k = 0; k < chain.size(); ++k) {
      const Eigen::Vector3f p = (odom_T_base * linkInBase(robot_, chain[k], q)).translation().cast<float>();
      if (k > 0) out.push_back({prev, p, r});
      prev = p;
    }
  }
  return out;
}

void PerceptionTimeline::fuse(FrameJob& job) {
  const auto t0 = std::chrono::steady_clock::now();
  auto product = std::make_shared<MapProduct>();
  const hexapod_perception::FusionStats fs = mapper_->insert(job.cloud, job.map_T_sensor, job.robot, job.self);
  auto grid = std::make_shared<hexapod_description::TerrainGrid>(mapper_->extract(job.robot));
  product->stamp = job.stamp;
  product->visible_at = job.stamp + setup_.map_latency;
  product->elevation = std::make_shared<hexapod_planner::GridLayer>(grid->geometry, grid->elevation);
  product->costmap = std::make_shared<hexapod_planner::NdciCostmap>(
      hexapod_planner::GridLayer(grid->geometry, grid->edge), setup_.ndci);
  product->grid = std::move(grid);
  product->estimate_position = job.estimate.translation();
  product->estimate_rotation = job.estimate.linear();
  product->points_in = fs.counts.input;
  product->points_out = fs.counts.output;
  product->fusion_ms = msSince(t0);
  job.product = std::move(product);
  // deferred crop after the map is out (the nodelet's order; the next frame sees the cropped map either way)
  if (setup_.mapper.map.deferred_crop) mapper_->maintain();
}

void PerceptionTimeline::worker() {
  for (;;) {
    std::shared_ptr<FrameJob> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_cv_.wait(lock, [this] { return stop_ || !todo_.empty(); });
      if (todo_.empty()) return;  // stop_ and nothing left
      job = todo_.front();
      todo_.pop_front();
    }
    try {
      fuse(*job);
    } catch (const std::exception& e) {
      job->error = e.what();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job->done = true;
    }
    done_cv_.notify_all();
  }
}

void PerceptionTimeline::deliver(double t) {
  const double eps = 1e-9;
  // maps due at or before t, in stamp order
  for (;;) {
    std::shared_ptr<FrameJob> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (jobs_.empty() || jobs_.front()->stamp + setup_.map_latency > t + eps) break;
      job = jobs_.front();
      if (!job->done) {
        const auto w0 = std::chrono::steady_clock::now();
        done_cv_.wait(lock, [&] { return job->done; });
        ++stats_.waits;
        stats_.wait_ms += msSince(w0);
      }
      jobs_.pop_front();
    }
    if (!job->error.empty()) throw std::runtime_error("perception: " + job->error);
    ++stats_.maps;
    stats_.fusion_ms += job->product->fusion_ms;
    visible_map_ = job->product;
    if (setup_.use_elevation_map) controller_.setElevationMap(job->product->grid, job->product->stamp);
    if (setup_.on_map) setup_.on_map(*job->product);
  }
  // plans due at or before t
  while (!pending_plans_.empty() && pending_plans_.front().requested_at + setup_.plan_latency <= t + eps) {
    PlanEvent& e = pending_plans_.front();
    e.delivered_at = t;
    const auto s = e.result.status;
    e.offered = s == hexapod_planner::FootholdStatus::kOk || s == hexapod_planner::FootholdStatus::kMaxIterations;
    if (e.offered) {
      ++stats_.plans_offered;
      e.verdict = controller_.applyPlan(e.request.step_id, e.request.legs, e.result.footholds);
      using V = hexapod_control::Controller::PlanVerdict;
      if (e.verdict == V::kApplied) ++stats_.plans_applied;
      if (e.verdict == V::kLate) ++stats_.plans_late;
      if (e.verdict == V::kWrongStep) ++stats_.plans_wrong_step;
    }
    if (setup_.on_plan) setup_.on_plan(e);
    pending_plans_.pop_front();
  }
}

void PerceptionTimeline::afterUpdate(double t, const hexapod_sim::Simulator& sim,
                                     const hexapod_description::SensorData& measured) {
  // 1. the requests of this update, solved against the map visible now (the planner nodelet's checks)
  for (const auto& r : new_requests_) {
    ++stats_.requests;
    PlanEvent e;
    e.request = r;
    e.requested_at = t;
    e.result.preplanned = r.preplanned;
    e.result.footholds = r.preplanned;
    e.result.solver = setup_.optimizer.solver;
    if (!visible_map_) {
      e.result.status = hexapod_planner::FootholdStatus::kNoMap;
      e.result.status_text = "no elevation map received";
      ++stats_.plans_no_map;
    } else if (r.stamp - visible_map_->stamp > setup_.map_timeout) {
      e.result.status = hexapod_planner::FootholdStatus::kNoMap;
      e.result.status_text = "elevation map is stale";
      ++stats_.plans_no_map;
    } else {
      const auto p0 = std::chrono::steady_clock::now();
      e.result = optimizer_.solve(*visible_map_->costmap, visible_map_->elevation.get(), r.preplanned,
                                  setup_.max_adjustment);
      stats_.plan_ms += msSince(p0);
      e.result.solve_time = 0.0;  // wall time: not part of a reproducible result
    }
    pending_plans_.push_back(std::move(e));
  }
  new_requests_.clear();

  // 2. the camera frame due at t; none is fused before the estimator is ready (in the ROS stack there is
  //    no TF odom -> base_link until then, and perception drops those clouds)
  if (t + 1e-9 < next_frame_) return;
  next_frame_ = t + 1.0 / setup_.camera_rate - 1e-9;
  ++stats_.frames;
  if (!controller_.estimator().ready()) {
    ++stats_.frames_without_pose;
    return;
  }
  const auto r0 = std::chrono::steady_clock::now();
  const hexapod_sim::DepthFrame frame = camera_->render(sim);
  stats_.render_ms += msSince(r0);
  auto job = std::make_shared<FrameJob>();
  job->stamp = t;
  job->cloud.points.reserve(frame.points.size());
  for (const auto& p : frame.points) job->cloud.points.emplace_back(p.x(), p.y(), p.z());
  job->cloud.width = static_cast<std::uint32_t>(job->cloud.points.size());
  job->cloud.height = 1;
  job->cloud.is_dense = true;
  const hexapod_control::BodyState& est = controller_.bodyEstimate();
  Eigen::Isometry3d odom_T_base = Eigen::Isometry3d::Identity();
  odom_T_base.linear() = est.rotation;
  odom_T_base.translation() = est.position;
  job->estimate = odom_T_base;
  job->map_T_sensor = (odom_T_base * base_T_optical_).cast<float>();
  job->robot.position = est.position;
  job->robot.yaw = std::atan2(est.rotation(1, 0), est.rotation(0, 0));
  job->robot.stamp_ns = static_cast<std::uint64_t>(std::llround(t * 1e9));
  if (setup_.self_filter) job->self = capsules(odom_T_base, measured.q);
  if (!setup_.parallel) {
    fuse(*job);
    job->done = true;
    std::lock_guard<std::mutex> lock(mutex_);
    jobs_.push_back(job);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    jobs_.push_back(job);
    todo_.push_back(job);
  }
  work_cv_.notify_one();
}

void PerceptionTimeline::drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  done_cv_.wait(lock, [this] {
    for (const auto& j : jobs_)
      if (!j->done) return false;
    return true;
  });
}

}  // namespace hexapod_integration
