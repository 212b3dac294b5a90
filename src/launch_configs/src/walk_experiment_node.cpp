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
//
// Everything is decided on the simulated timeline, by stamps, not by when a message happens to be
// processed: the phase (standing, walking, stopping, done) advances on each /ground_truth/odom message
// from that message's stamp and pose, so the walk ends at the first truth sample that has travelled
// `distance`, however far behind the stack this node runs; each contact sample is taken in stamp order
// against the truth pose of its stamp (the latest odometry at or before it) and counts when its stamp
// lies within the walk. The truth streams (contacts, odometry, the estimate, the gait state, the plans)
// have their own callback queue and thread and large queues; the elevation maps arrive on the global
// queue (the main thread converts them) and are compared on the truth thread once the truth reaches their
// stamp. Lost contact messages (gaps in the simulator's tick counter) and truth odometry gaps are counted.
#include <ros/ros.h>
#include <ros/callback_queue.h>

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
#include <launch_configs/ros/walk_params.h>
#include <launch_configs/run_report.h>
#include <nav_msgs/Odometry.h>
#include <nlohmann/json.hpp>
#include <tf2_eigen/tf2_eigen.h>

#include <array>
#include <atomic>
#include <cmath>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace {

using hexapod_description::ros_params::read;
using hexapod_description::ros_params::readInRange;

class WalkExperiment {
 public:
  explicit WalkExperiment(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    const launch_configs::WalkRunConfig wc = launch_configs::ros_layer::loadWalkRunConfig(pnh);
    speed_ = wc.speed;
    lateral_ = wc.lateral_speed;
    yaw_rate_ = wc.yaw_rate;
    distance_ = wc.distance;
    duration_ = wc.walk_duration;
    timeout_ = wc.timeout;
    stand_time_ = wc.stand_time;
    stop_time_ = wc.stop_time;
    cmd_period_ = readInRange(pnh, "cmd_period", 0.02, 0.001, 0.2, "s");  // /cmd_vel repeat, sim time
    output_ = read<std::string>(pnh, "output", "walk_experiment.json");
    // the simulator's sensors/profile as launched (recorded only; "unknown" when the launch does not say)
    sensor_profile_ = hexapod_description::ros_params::readChoice(pnh, "sensor_profile", "unknown",
                                                                  {"realistic", "ideal", "unknown"});
    pairer_ = launch_configs::StampPairer(readInRange(pnh, "pair_tolerance", 0.005, 0.0, 0.1, "s"));  // estimate ~ truth
    map_every_ = wc.map_every;
    map_options_ = wc.map_options;
    const int contacts_queue = readInRange(pnh, "contacts_queue", 20000, 100, 1000000, "messages");
    const int odom_queue = readInRange(pnh, "odom_queue", 5000, 100, 1000000, "messages");
    label_ = wc.label;
    const std::string terrain_path = read<std::string>(pnh, "terrain", "");
    if (!terrain_path.empty()) terrain_ = std::make_unique<hexapod_sim::Terrain>(hexapod_sim::loadTerrainFile(terrain_path));
    terrain_path_ = terrain_path;

    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);
    const auto hints = ros::TransportHints().tcpNoDelay();
    // The truth streams on their own queue and thread, with large queues: the stack runs at several times
    // real time and a dropped truth message is a lost metric.
    ros::NodeHandle tnh(nh);
    tnh.setCallbackQueue(&truth_queue_);
    contacts_sub_ = tnh.subscribe("ground_truth/foot_contacts", contacts_queue, &WalkExperiment::onContacts, this, hints);
    odom_sub_ = tnh.subscribe("ground_truth/odom", odom_queue, &WalkExperiment::onOdom, this, hints);
    estimate_sub_ = tnh.subscribe("odometry", odom_queue, &WalkExperiment::onEstimate, this, hints);
    gait_sub_ = tnh.subscribe("gait_state", 1000, &WalkExperiment::onGait, this, hints);
    plan_sub_ = tnh.subscribe("foothold_plan", 1000, &WalkExperiment::onPlan, this, hints);
    // the maps on the global queue: the main thread converts them, the truth thread compares them
    map_sub_ = nh.subscribe("elevation_map", 20, &WalkExperiment::onMap, this);
    truth_spinner_.start();
  }

 private:
  enum class Phase { kWaitStanding, kWalk, kStop, kDone };
  struct Pose {
    double stamp = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  };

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

  // --- truth thread -------------------------------------------------------------------------------------

  // One truth sample: the contacts before its stamp are taken first (a fall there ends the walk at this
  // stamp), then the phase advances on this stamp and pose, then the contacts of this stamp are taken and
  // the estimate is paired with it.
  void onOdom(const nav_msgs::Odometry::ConstPtr& m) {
    if (phase_ == Phase::kDone) return;
    Pose p;
    p.stamp = m->header.stamp.toSec();
    tf2::fromMsg(m->pose.pose.position, p.position);
    tf2::fromMsg(m->pose.pose.orientation, p.orientation);
    if (!poses_.empty() && p.stamp <= poses_.back().stamp) {
      ++odom_out_of_order_;  // a stamp at or before the newest one: the stream restarted or was reordered
      return;
    }
    if (!poses_.empty()) {
      const double dt = p.stamp - poses_.back().stamp;
      if (odom_period_ > 0 && dt > 1.5 * odom_period_) odom_gaps_ += std::lround(dt / odom_period_) - 1;
      if (odom_period_ <= 0 || dt < odom_period_) odom_period_ = dt;  // the nominal period: the shortest seen
    }
    poses_.push_back(p);
    while (poses_.size() > 2000) poses_.pop_front();  // 10 s of sim time at 200 Hz, for late contacts
    if (!have_start_time_) {
      start_time_ = p.stamp;
      have_start_time_ = true;
    }
    flushContacts(p.stamp, false);  // the samples before this stamp: a fall there ends the walk here
    advance(p);
    if (phase_ == Phase::kDone) return;
    flushContacts(p.stamp, true);  // the sample of this stamp, in the phase decided at it
    pairer_.addTruth(bodyState(*m), [this](const launch_configs::StatePair& s) { onPair(s); });
  }
  void onEstimate(const nav_msgs::Odometry::ConstPtr& m) {
    if (phase_ == Phase::kDone) return;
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
  // During the walk: between the walk's start and end stamps (the end is open while walking). Exact for
  // every stamp the truth has reached (the phase only advances on truth stamps).
  bool walking(double stamp) const {
    return phase_ != Phase::kWaitStanding && stamp >= walk_start_t_ && (phase_ == Phase::kWalk || stamp <= walk_end_t_);
  }
  // Compares each pending map once the pose pair nearest its stamp is known (a pair at or after the stamp),
  // if its stamp lies within the walk.
  void processMaps() {
    {
      std::lock_guard<std::mutex> lock(map_mu_);
      for (auto& pm : converted_maps_) pending_maps_.push_back(std::move(pm));
      converted_maps_.clear();
    }
    while (pending_maps_.size() > 20) pending_maps_.pop_front(), ++maps_unpaired_;
    while (!pending_maps_.empty() && !pairs_.empty() && pairs_.back().truth.stamp >= pending_maps_.front().stamp) {
      const PendingMap& pm = pending_maps_.front();
      if (!terrain_ || !walking(pm.stamp)) {
        pending_maps_.pop_front();
        continue;
      }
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
  void onGait(const hexapod_msgs::GaitState::ConstPtr& m) {
    if (phase_ == Phase::kDone) return;
    gait_ = m;
  }
  void onPlan(const hexapod_msgs::FootholdPlan::ConstPtr& m) {
    if (phase_ == Phase::kDone) return;
    // a plan counts when it was made during the walk (its stamp; unstamped plans: when it arrives)
    const bool during = m->header.stamp.isZero() ? phase_ == Phase::kWalk : walking(m->header.stamp.toSec());
    if (during) ++plan_status_[m->status];
    if (during && m->status == hexapod_msgs::FootholdPlan::STATUS_OK) {
      double moved = 0;
      for (size_t k = 0; k < m->footholds.size() && k < m->preplanned.size(); ++k)
        moved += std::hypot(m->footholds[k].x - m->preplanned[k].x, m->footholds[k].y - m->preplanned[k].y);
      plan_adjustment_sum_ += moved / std::max<size_t>(1, m->footholds.size());
      ++plan_adjustment_n_;
    }
  }

  // Buffers each contact sample until the truth odometry has reached its stamp.
  void onContacts(const hexapod_msgs::FootContactArray::ConstPtr& m) {
    if (phase_ == Phase::kDone) return;
    // the simulator publishes one array per tick: a gap in the tick counter is messages lost in transport
    if (have_contact_tick_ && m->tick > last_contact_tick_ + 1) contact_msgs_dropped_ += m->tick - last_contact_tick_ - 1;
    if (!have_contact_tick_ || m->tick > last_contact_tick_) last_contact_tick_ = m->tick;
    have_contact_tick_ = true;
    contacts_.push_back(m);
    if (contacts_.size() > contacts_buffer_max_) {
      ROS_WARN_THROTTLE(5.0, "walk_experiment: no /ground_truth/odom reaches the buffered contacts' stamps; taking "
                             "them with the latest pose");
      takeContact(*contacts_.front(), true);
      contacts_.pop_front();
    }
    if (!poses_.empty()) flushContacts(poses_.back().stamp, true);
  }
  // Takes the buffered contact samples up to `stamp` (before it, or up to and including it), in stamp order.
  void flushContacts(double stamp, bool inclusive) {
    while (!contacts_.empty() && (inclusive ? contacts_.front()->header.stamp.toSec() <= stamp
                                            : contacts_.front()->header.stamp.toSec() < stamp)) {
      takeContact(*contacts_.front(), false);
      contacts_.pop_front();
    }
  }
  // The latest truth pose at or before `stamp` (nullptr: none, the sample predates the truth stream).
  const Pose* poseAt(double stamp) const {
    for (auto it = poses_.rbegin(); it != poses_.rend(); ++it)
      if (it->stamp <= stamp) return &*it;
    return nullptr;
  }
  void takeContact(const hexapod_msgs::FootContactArray& m, bool latest_pose) {
    const double stamp = m.header.stamp.toSec();
    if (stamp <= last_contact_stamp_) {
      ++contacts_out_of_order_;  // metrics are integrated in stamp order; a late duplicate is not a sample
      return;
    }
    const Pose* pose = latest_pose ? (poses_.empty() ? nullptr : &poses_.back()) : poseAt(stamp);
    if (!pose) return;  // before the first truth sample: not part of the run
    last_contact_stamp_ = stamp;
    const size_t n = m.contacts.size();
    if (!metrics_) metrics_ = std::make_unique<hexapod_sim::WalkMetrics>(static_cast<int>(n), terrain_.get());
    in_contact_.resize(n);
    slip_.resize(n);
    point_.resize(n);
    for (size_t i = 0; i < n; ++i) {
      in_contact_[i] = m.contacts[i].in_contact;
      slip_[i] = m.contacts[i].slip_speed;
      tf2::fromMsg(m.contacts[i].point, point_[i]);
    }
    metrics_->update(stamp, in_contact_, slip_, point_, pose->position, pose->orientation, walking(stamp));
  }

  void publishCmd(double vx, double vy, double wz, double stamp) {
    geometry_msgs::Twist t;
    t.linear.x = vx;
    t.linear.y = vy;
    t.angular.z = wz;
    cmd_pub_.publish(t);
    last_cmd_stamp_ = stamp;
  }
  // /cmd_vel at most every cmd_period_ of sim time, and at once when it changes.
  void command(double vx, double vy, double wz, double stamp) {
    const bool changed = vx != last_cmd_[0] || vy != last_cmd_[1] || wz != last_cmd_[2];
    if (changed || stamp - last_cmd_stamp_ >= cmd_period_) publishCmd(vx, vy, wz, stamp);
    last_cmd_ = {vx, vy, wz};
  }

  // The run's phase at the truth sample `p`.
  void advance(const Pose& p) {
    const double now = p.stamp;
    const bool fell = metrics_ && metrics_->totals().fell;
    switch (phase_) {
      case Phase::kWaitStanding: {
        // the controller's report counts from its stamp on (an unstamped report: when it arrives)
        const bool standing = gait_ && gait_->mode == hexapod_msgs::GaitState::MODE_STANDING &&
                              (gait_->header.stamp.isZero() || gait_->header.stamp.toSec() <= now);
        if (standing && now - start_time_ >= stand_time_) {
          phase_ = Phase::kWalk;
          walk_start_t_ = now;
          x0_ = p.position.x(), y0_ = p.position.y();
          ROS_INFO("walk_experiment: walking at %.2f m/s from x = %.3f (t = %.3f s)", speed_, x0_, now);
          command(speed_, lateral_, yaw_rate_, now);
        } else if (now - start_time_ > timeout_) {
          end("controller never reported standing");
        } else {
          command(0, 0, 0, now);
        }
        break;
      }
      case Phase::kWalk: {
        const double travelled = std::hypot(p.position.x() - x0_, p.position.y() - y0_);
        const bool reached = duration_ > 0 ? now - walk_start_t_ >= duration_ : travelled >= distance_;
        if (reached || fell || now - walk_start_t_ > timeout_) {
          walk_end_t_ = now;
          x1_ = p.position.x(), y1_ = p.position.y();
          phase_ = Phase::kStop;
          reason_ = reached ? "completed" : fell ? "fell" : "timeout";
          command(0, 0, 0, now);
          // how far this node runs behind the simulator (/clock): the stop reaches the robot this much later
          if (ros::Time::isSimTime()) stop_lag_ = ros::Time::now().toSec() - now;
        } else {
          command(speed_, lateral_, yaw_rate_, now);
        }
        break;
      }
      case Phase::kStop:
        command(0, 0, 0, now);
        if (now - walk_end_t_ >= stop_time_ || fell) end(reason_);
        break;
      case Phase::kDone:
        break;
    }
  }

  // Ends the run: the transport counts in the log, then finish() writes the JSON and shuts down.
  void end(const std::string& reason) {
    ROS_INFO("walk_experiment: walk %.3f..%.3f s (sim); the stop command went out %.3f s of sim time after the walk's "
             "end; truth: %llu contact messages lost, %llu odometry gaps, %llu contact / %llu odometry samples out of "
             "order",
             walk_start_t_, walk_end_t_, stop_lag_, static_cast<unsigned long long>(contact_msgs_dropped_),
             static_cast<unsigned long long>(odom_gaps_), static_cast<unsigned long long>(contacts_out_of_order_),
             static_cast<unsigned long long>(odom_out_of_order_));
    if (contact_msgs_dropped_ > 0 || odom_gaps_ > 0)
      ROS_WARN("walk_experiment: truth samples were lost in transport (%llu contact messages, %llu odometry samples)",
               static_cast<unsigned long long>(contact_msgs_dropped_), static_cast<unsigned long long>(odom_gaps_));
    done_ = true;  // the main thread stops converting maps
    finish(reason);
  }

  // --- main thread --------------------------------------------------------------------------------------

  // Every map_every_-th elevation map, converted here and handed to the truth thread, which compares it
  // with the terrain if its stamp lies within the walk.
  void onMap(const hexapod_msgs::ElevationMap::ConstPtr& m) {
    if (!terrain_ || done_.load()) return;
    if (maps_seen_++ % map_every_ != 0) return;
    PendingMap pm;
    std::string why;
    if (!hexapod_description::fromMessage(*m, pm.grid, &why)) {
      ROS_WARN_THROTTLE(5.0, "walk_experiment: elevation map not compared: %s", why.c_str());
      return;
    }
    pm.stamp = m->header.stamp.toSec();
    std::lock_guard<std::mutex> lock(map_mu_);
    converted_maps_.push_back(std::move(pm));
    while (converted_maps_.size() > 20) converted_maps_.pop_front();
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

  double speed_, lateral_, yaw_rate_, distance_, duration_, timeout_, stand_time_, stop_time_, cmd_period_ = 0.02;
  struct PendingMap {
    double stamp = 0;
    hexapod_description::TerrainGrid grid;
  };

  std::string output_, label_, terrain_path_, sensor_profile_, reason_ = "timeout";
  int map_every_ = 5;
  launch_configs::MapErrorOptions map_options_;
  std::unique_ptr<hexapod_sim::Terrain> terrain_;
  std::unique_ptr<hexapod_sim::WalkMetrics> metrics_;
  ros::CallbackQueue truth_queue_;  // before the subscribers that use it
  ros::Publisher cmd_pub_;
  ros::Subscriber contacts_sub_, odom_sub_, estimate_sub_, map_sub_, gait_sub_, plan_sub_;
  hexapod_msgs::GaitState::ConstPtr gait_;
  Phase phase_ = Phase::kWaitStanding;
  bool have_start_time_ = false;
  double start_time_ = 0, walk_start_t_ = 0, walk_end_t_ = 0, x0_ = 0, y0_ = 0, x1_ = 0, y1_ = 0;
  std::deque<Pose> poses_;                                        // recent truth poses, by stamp
  std::deque<hexapod_msgs::FootContactArray::ConstPtr> contacts_;  // contact samples ahead of the truth pose
  size_t contacts_buffer_max_ = 20000;
  double last_contact_stamp_ = -INFINITY, last_cmd_stamp_ = -INFINITY, odom_period_ = 0, stop_lag_ = 0;
  std::array<double, 3> last_cmd_{{NAN, NAN, NAN}};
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
  std::uint64_t estimates_ = 0, maps_unpaired_ = 0, contact_msgs_dropped_ = 0, last_contact_tick_ = 0;
  std::uint64_t odom_gaps_ = 0, odom_out_of_order_ = 0, contacts_out_of_order_ = 0;
  bool have_contact_tick_ = false;
  // shared with the main thread (maps)
  std::atomic<bool> done_{false};
  std::mutex map_mu_;
  std::deque<PendingMap> converted_maps_;  // guarded by map_mu_
  std::uint64_t maps_seen_ = 0;            // main thread only
  // last: stopped (joined) first when the node is destroyed, before the state its thread uses
  ros::AsyncSpinner truth_spinner_{1, &truth_queue_};
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "walk_experiment");
  ros::NodeHandle nh, pnh("~");
  try {
    WalkExperiment e(nh, pnh);
    ros::spin();  // the elevation maps; the truth streams have their own thread
  } catch (const std::exception& ex) {
    ROS_FATAL("walk_experiment: %s", ex.what());
    return 1;
  }
  return 0;
}
