// walk_experiment: drives one walking run of the paper's experiment (Section 6) and records its
// ground-truth metrics with hexapod_sim::WalkMetrics: waits until the controller stands, commands a
// forward walk over `distance`, stops, and writes the run's metrics as JSON, then shuts down (the launch
// file marks it required, so the whole stack ends with it).
//
// The robot walks on its estimated state (/odometry, TF odom -> base_link from the controller); this node
// is the experimenter, so it judges on the simulator's truth: slips from /ground_truth/foot_contacts,
// attitude and distance from /ground_truth/odom. It also records the estimator's error (the estimate paired
// with the truth by stamp) and the elevation map's error against the true terrain
// (launch_configs/estimation_metrics.h).
#include <ros/ros.h>

#include <geometry_msgs/Twist.h>
#include <hexapod_description/ros/grid_conversions.h>
#include <hexapod_description/ros/param_reader.h>
#include <hexapod_msgs/ElevationMap.h>
#include <hexapod_msgs/FootContactArray.h>
#include <hexapod_msgs/FootholdPlan.h>
#include <hexapod_msgs/GaitState.h>
#include <hexapod_sim/terrain.h>
#include <hexapod_sim/walk_metrics.h>
#include <launch_configs/estimation_metrics.h>
#include <launch_configs/run_report.h>
#include <nav_msgs/Odometry.h>
#include <nlohmann/json.hpp>
#include <tf2_eigen/tf2_eigen.h>

#include <cmath>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <string>

namespace {

using hexapod_description::ros_params::read;
using hexapod_description::ros_params::readInRange;

class WalkExperiment {
 public:
  explicit WalkExperiment(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    speed_ = readInRange(pnh, "speed", 0.15, -0.5, 0.5, "m/s");
    lateral_ = readInRange(pnh, "lateral_speed", 0.0, -0.5, 0.5, "m/s");
    yaw_rate_ = readInRange(pnh, "yaw_rate", 0.0, -1.5, 1.5, "rad/s");
    distance_ = readInRange(pnh, "distance", 2.0, 0.0, 100.0, "m");
    duration_ = readInRange(pnh, "walk_duration", 0.0, 0.0, 1000.0, "s");  // > 0: walk this long instead of a distance
    timeout_ = readInRange(pnh, "timeout", 90.0, 1.0, 3600.0, "s");
    stand_time_ = readInRange(pnh, "stand_time", 2.0, 0.0, 60.0, "s");
    stop_time_ = readInRange(pnh, "stop_time", 1.0, 0.0, 60.0, "s");
    output_ = read<std::string>(pnh, "output", "walk_experiment.json");
    // the simulator's sensors/profile as launched (recorded only; "unknown" when the launch does not say)
    sensor_profile_ = hexapod_description::ros_params::readChoice(pnh, "sensor_profile", "unknown",
                                                                  {"realistic", "ideal", "unknown"});
    pairer_ = launch_configs::StampPairer(readInRange(pnh, "pair_tolerance", 0.005, 0.0, 0.1, "s"));  // estimate ~ truth
    map_every_ = readInRange(pnh, "map_every", 5, 1, 1000, "maps");   // compare every n-th elevation map
    map_options_.footprint_half_x = readInRange(pnh, "map_footprint_half_x", 0.5, 0.05, 2.0, "m");
    map_options_.footprint_half_y = readInRange(pnh, "map_footprint_half_y", 0.4, 0.05, 2.0, "m");
    map_options_.edge_tolerance = readInRange(pnh, "map_edge_tolerance", 0.01, 0.001, 0.2, "m");
    map_options_.edge_threshold = readInRange(pnh, "map_edge_threshold", 0.06, 0.005, 1.0, "m");
    label_ = read<std::string>(pnh, "label", "");
    const std::string terrain_path = read<std::string>(pnh, "terrain", "");
    if (!terrain_path.empty()) terrain_ = std::make_unique<hexapod_sim::Terrain>(hexapod_sim::loadTerrainFile(terrain_path));
    terrain_path_ = terrain_path;

    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);
    const auto hints = ros::TransportHints().tcpNoDelay();
    // Large queues: the stack runs at several times real time and a dropped truth message is a lost metric.
    contacts_sub_ = nh.subscribe("ground_truth/foot_contacts", 5000, &WalkExperiment::onContacts, this, hints);
    odom_sub_ = nh.subscribe("ground_truth/odom", 2000, &WalkExperiment::onOdom, this, hints);
    estimate_sub_ = nh.subscribe("odometry", 2000, &WalkExperiment::onEstimate, this, hints);
    map_sub_ = nh.subscribe("elevation_map", 20, &WalkExperiment::onMap, this);
    gait_sub_ = nh.subscribe("gait_state", 10, &WalkExperiment::onGait, this);
    plan_sub_ = nh.subscribe("foothold_plan", 10, &WalkExperiment::onPlan, this);
    timer_ = nh.createTimer(ros::Duration(0.02), &WalkExperiment::onTimer, this);
  }

 private:
  enum class Phase { kWaitStanding, kWalk, kStop, kDone };

  static launch_configs::BodyState bodyState(const nav_msgs::Odometry& m) {
    launch_configs::BodyState s;
    s.stamp = m.header.stamp.toSec();
    tf2::fromMsg(m.pose.pose.position, s.position);
    tf2::fromMsg(m.pose.pose.orientation, s.orientation);
    s.orientation.normalize();
    Eigen::Vector3d v_body;
    tf2::fromMsg(m.twist.twist.linear, v_body);  // nav_msgs: the twist is in child_frame_id (base_link)
    s.velocity = s.orientation * v_body;
    return s;
  }

  void onOdom(const nav_msgs::Odometry::ConstPtr& m) {
    odom_ = m;
    if (!have_start_time_) {
      start_time_ = m->header.stamp.toSec();
      have_start_time_ = true;
    }
    pairer_.addTruth(bodyState(*m), [this](const launch_configs::StatePair& p) { onPair(p); });
  }
  void onEstimate(const nav_msgs::Odometry::ConstPtr& m) {
    ++estimates_;
    pairer_.addEstimate(bodyState(*m), [this](const launch_configs::StatePair& p) { onPair(p); });
  }
  // An estimate and the truth of one stamp: the estimator's error while walking, and the pose errors the
  // map comparison reads at the stamps of the maps.
  void onPair(const launch_configs::StatePair& p) {
    if (walking(p.truth.stamp)) estimator_error_.add(p);
    pairs_.push_back(p);
    while (pairs_.size() > 1000) pairs_.pop_front();  // 5 s at 200 Hz
    processMaps();
  }
  // During the walk: between the walk's start and end stamps (the end is open while walking).
  bool walking(double stamp) const {
    return phase_ != Phase::kWaitStanding && stamp >= walk_start_t_ && (phase_ == Phase::kWalk || stamp <= walk_end_t_);
  }
  void onMap(const hexapod_msgs::ElevationMap::ConstPtr& m) {
    if (!terrain_ || !walking(m->header.stamp.toSec())) return;
    if (maps_seen_++ % map_every_ != 0) return;
    PendingMap pm;
    std::string why;
    if (!hexapod_description::fromMessage(*m, pm.grid, &why)) {
      ROS_WARN_THROTTLE(5.0, "walk_experiment: elevation map not compared: %s", why.c_str());
      return;
    }
    pm.stamp = m->header.stamp.toSec();
    pending_maps_.push_back(std::move(pm));
    while (pending_maps_.size() > 20) pending_maps_.pop_front(), ++maps_unpaired_;
    processMaps();
  }
  // Compares each pending map once the pose pair nearest its stamp is known (a pair at or after the stamp).
  void processMaps() {
    while (!pending_maps_.empty() && !pairs_.empty() && pairs_.back().truth.stamp >= pending_maps_.front().stamp) {
      const PendingMap& pm = pending_maps_.front();
      const launch_configs::StatePair* best = nullptr;
      for (const auto& p : pairs_)
        if (!best || std::abs(p.truth.stamp - pm.stamp) < std::abs(best->truth.stamp - pm.stamp)) best = &p;
      if (best && std::abs(best->truth.stamp - pm.stamp) <= 0.005 + 1e-9) {
        const auto height = [this](double x, double y) { return hexapod_sim::terrainHeightAt(*terrain_, x, y); };
        launch_configs::accumulateMapError(pm.grid, best->estimate, best->truth, height, map_options_, map_error_);
      } else {
        ++maps_unpaired_;
      }
      pending_maps_.pop_front();
    }
  }
  void onGait(const hexapod_msgs::GaitState::ConstPtr& m) { gait_ = m; }
  void onPlan(const hexapod_msgs::FootholdPlan::ConstPtr& m) {
    if (phase_ == Phase::kWalk) ++plan_status_[m->status];
    if (phase_ == Phase::kWalk && m->status == hexapod_msgs::FootholdPlan::STATUS_OK) {
      double moved = 0;
      for (size_t k = 0; k < m->footholds.size() && k < m->preplanned.size(); ++k)
        moved += std::hypot(m->footholds[k].x - m->preplanned[k].x, m->footholds[k].y - m->preplanned[k].y);
      plan_adjustment_sum_ += moved / std::max<size_t>(1, m->footholds.size());
      ++plan_adjustment_n_;
    }
  }

  void onContacts(const hexapod_msgs::FootContactArray::ConstPtr& m) {
    // the simulator publishes one array per tick: a gap in the tick counter is messages lost in transport
    if (have_contact_tick_ && m->tick > last_contact_tick_ + 1) contact_msgs_dropped_ += m->tick - last_contact_tick_ - 1;
    if (!have_contact_tick_ || m->tick > last_contact_tick_) last_contact_tick_ = m->tick;
    have_contact_tick_ = true;
    if (!odom_) return;
    const size_t n = m->contacts.size();
    if (!metrics_) metrics_ = std::make_unique<hexapod_sim::WalkMetrics>(static_cast<int>(n), terrain_.get());
    in_contact_.resize(n);
    slip_.resize(n);
    point_.resize(n);
    for (size_t i = 0; i < n; ++i) {
      in_contact_[i] = m->contacts[i].in_contact;
      slip_[i] = m->contacts[i].slip_speed;
      tf2::fromMsg(m->contacts[i].point, point_[i]);
    }
    Eigen::Vector3d position;
    Eigen::Quaterniond orientation;
    tf2::fromMsg(odom_->pose.pose.position, position);
    tf2::fromMsg(odom_->pose.pose.orientation, orientation);
    metrics_->update(m->header.stamp.toSec(), in_contact_, slip_, point_, position, orientation, phase_ == Phase::kWalk);
  }

  void publishCmd(double vx, double vy, double wz) {
    geometry_msgs::Twist t;
    t.linear.x = vx;
    t.linear.y = vy;
    t.angular.z = wz;
    cmd_pub_.publish(t);
  }

  void onTimer(const ros::TimerEvent&) {
    if (!odom_ || !have_start_time_) return;
    const double now = odom_->header.stamp.toSec();
    const auto& pos = odom_->pose.pose.position;
    const bool fell = metrics_ && metrics_->totals().fell;
    switch (phase_) {
      case Phase::kWaitStanding: {
        const bool standing = gait_ && gait_->mode == hexapod_msgs::GaitState::MODE_STANDING;
        if (standing && now - start_time_ >= stand_time_) {
          phase_ = Phase::kWalk;
          walk_start_t_ = now;
          x0_ = pos.x, y0_ = pos.y;
          ROS_INFO("walk_experiment: walking at %.2f m/s from x = %.3f", speed_, x0_);
        } else if (now - start_time_ > timeout_) {
          finish("controller never reported standing");
        }
        publishCmd(0, 0, 0);
        break;
      }
      case Phase::kWalk: {
        const double travelled = std::hypot(pos.x - x0_, pos.y - y0_);
        const bool reached = duration_ > 0 ? now - walk_start_t_ >= duration_ : travelled >= distance_;
        if (reached || fell || now - walk_start_t_ > timeout_) {
          walk_end_t_ = now;
          x1_ = pos.x, y1_ = pos.y;
          phase_ = Phase::kStop;
          reason_ = reached ? "completed" : fell ? "fell" : "timeout";
          publishCmd(0, 0, 0);
        } else {
          publishCmd(speed_, lateral_, yaw_rate_);
        }
        break;
      }
      case Phase::kStop:
        publishCmd(0, 0, 0);
        if (now - walk_end_t_ >= stop_time_ || fell) finish(reason_);
        break;
      case Phase::kDone:
        break;
    }
  }

  void finish(const std::string& reason) {
    phase_ = Phase::kDone;
    const hexapod_sim::WalkMetrics::Totals t = metrics_ ? metrics_->totals() : hexapod_sim::WalkMetrics::Totals{};
    const double walked = walk_end_t_ - walk_start_t_;
    const double dist = std::hypot(x1_ - x0_, y1_ - y0_);
    launch_configs::RunReport r;
    r.label = label_;
    r.terrain = terrain_path_;
    r.result = reason;
    r.sensor_profile = sensor_profile_;
    r.walk = t;
    r.distance = dist;
    r.walk_time = walked;
    for (const auto& kv : plan_status_) r.plan_status[int(kv.first)] = kv.second;
    r.mean_plan_adjustment = plan_adjustment_n_ ? plan_adjustment_sum_ / plan_adjustment_n_ : 0.0;
    r.blind_steps = gait_ ? gait_->blind_steps : 0;
    r.planned_steps = gait_ ? gait_->planned_steps : 0;
    r.qp_failures = gait_ ? gait_->qp_failures : 0;
    r.estimator = estimator_error_.totals();
    const launch_configs::EstimatorErrorMetrics::Totals& est = r.estimator;
    r.estimator_messages = estimates_;
    r.estimator_unpaired = pairer_.unpaired();
    r.estimator_pair_dt_max_ms = 1e3 * pairer_.maxStampDifference();
    r.map = map_error_;
    r.maps_unpaired = maps_unpaired_;
    r.contact_msgs_dropped = contact_msgs_dropped_;
    r.extra["clock"] = "wall";
    const nlohmann::ordered_json report = launch_configs::toJson(r);
    std::ofstream(output_) << report.dump(2) << "\n";
    ROS_INFO("walk_experiment: %s — %d slips, %d/%d edge touchdowns, %.3f m in %.1f s; estimator drift %.3f m, "
             "yaw %.2f deg; map RMSE %.4f m over %llu cells; wrote %s",
             reason.c_str(), t.slips, t.edge_touchdowns, t.touchdowns, dist, walked, est.pos_drift_m, est.yaw_drift_deg,
             map_error_.rmse(), static_cast<unsigned long long>(map_error_.cells), output_.c_str());
    ros::shutdown();
  }

  double speed_, lateral_, yaw_rate_, distance_, duration_, timeout_, stand_time_, stop_time_;
  struct PendingMap {
    double stamp = 0;
    hexapod_description::TerrainGrid grid;
  };

  std::string output_, label_, terrain_path_, sensor_profile_, reason_ = "timeout";
  int map_every_ = 5;
  launch_configs::MapErrorOptions map_options_;
  std::unique_ptr<hexapod_sim::Terrain> terrain_;
  std::unique_ptr<hexapod_sim::WalkMetrics> metrics_;
  ros::Publisher cmd_pub_;
  ros::Subscriber contacts_sub_, odom_sub_, estimate_sub_, map_sub_, gait_sub_, plan_sub_;
  ros::Timer timer_;
  nav_msgs::Odometry::ConstPtr odom_;
  hexapod_msgs::GaitState::ConstPtr gait_;
  Phase phase_ = Phase::kWaitStanding;
  bool have_start_time_ = false;
  double start_time_ = 0, walk_start_t_ = 0, walk_end_t_ = 0, x0_ = 0, y0_ = 0, x1_ = 0, y1_ = 0;
  std::vector<bool> in_contact_;
  std::vector<double> slip_;
  std::vector<Eigen::Vector3d> point_;
  std::map<uint8_t, int> plan_status_;
  double plan_adjustment_sum_ = 0;
  int plan_adjustment_n_ = 0;
  launch_configs::StampPairer pairer_{0.005};
  launch_configs::EstimatorErrorMetrics estimator_error_;
  std::deque<launch_configs::StatePair> pairs_;
  std::deque<PendingMap> pending_maps_;
  launch_configs::MapErrorStats map_error_;
  std::uint64_t estimates_ = 0, maps_seen_ = 0, maps_unpaired_ = 0, contact_msgs_dropped_ = 0, last_contact_tick_ = 0;
  bool have_contact_tick_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "walk_experiment");
  ros::NodeHandle nh, pnh("~");
  try {
    WalkExperiment e(nh, pnh);
    ros::spin();
  } catch (const std::exception& ex) {
    ROS_FATAL("walk_experiment: %s", ex.what());
    return 1;
  }
  return 0;
}
