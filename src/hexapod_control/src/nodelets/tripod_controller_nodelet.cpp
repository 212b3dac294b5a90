// hexapod_control/TripodControllerNodelet: the ROS face of hexapod_control::Controller.
//
// Lockstep with the simulator: a control tick runs when /low_state (joints, IMU and foot contacts of one tick
// in one message) has arrived, plus /ground_truth/odom of the same stamp on the ticks it is published (every
// node/odom_period_ticks). The answer is one /joint_command whose `tick` is /low_state.tick. Between odometry
// messages the body position is extrapolated with the odometry's velocity; attitude and rate come from the IMU.
// With node/input = sensor_topics the tick's state is assembled from /joint_states, /imu/data and
// /foot_contacts of one stamp instead (a driver that publishes only the standard topics).
#include <hexapod_description/ros/nodelet_init.h>
#include "hexapod_control/controller.h"
#include "hexapod_control/ros/params.h"

#include <hexapod_msgs/GaitState.h>
#include <hexapod_msgs/FootContactArray.h>
#include <hexapod_msgs/JointCommand.h>
#include <hexapod_msgs/LowState.h>
#include <hexapod_description/grid.h>
#include <hexapod_description/robot_description.h>
#include <hexapod_description/ros/grid_conversions.h>
#include <hexapod_msgs/ElevationMap.h>
#include <hexapod_msgs/FootholdPlan.h>
#include <hexapod_msgs/FootholdRequest.h>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/callback_queue.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <tf2_eigen/tf2_eigen.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <memory>
#include <atomic>
#include <mutex>
#include <thread>
#include <unordered_map>

namespace hexapod_control {

namespace {
template <typename Msg>
Eigen::Vector3d toEigen(const Msg& m) {  // geometry_msgs Point or Vector3
  Eigen::Vector3d v;
  tf2::fromMsg(m, v);
  return v;
}
Eigen::Quaterniond toEigen(const geometry_msgs::Quaternion& m) {
  Eigen::Quaterniond q;
  tf2::fromMsg(m, q);
  return q;
}
geometry_msgs::Vector3 toVector3(const Eigen::Vector3d& v) {
  geometry_msgs::Vector3 m;
  return tf2::toMsg(v, m);
}
}  // namespace

class TripodControllerNodelet : public nodelet::Nodelet {
 public:
  ~TripodControllerNodelet() override {
    stop_ = true;
    if (tick_thread_.joinable()) tick_thread_.join();
  }

  void onInit() override { hexapod_description::initNodelet(getName(), [this] { init(); }); }

 private:
  void init() {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::string robot_yaml, urdf_path;
    pnh.param<std::string>("robot_yaml", robot_yaml, "");
    pnh.param<std::string>("urdf_path", urdf_path, "");
    if (robot_yaml.empty()) robot_yaml = ros::package::getPath("hexapod_description") + "/config/robot.yaml";
    std::string xml;
    if (urdf_path.empty() && nh.getParam("/robot_description", xml)) {
      robot_ = hexapod_description::loadRobotDescriptionFromString(xml, robot_yaml);
    } else {
      if (urdf_path.empty()) urdf_path = ros::package::getPath("hexapod_description") + "/urdf/hexapod.urdf";
      robot_ = hexapod_description::loadRobotDescription(urdf_path, robot_yaml);
    }
    params_ = ros_layer::loadNodeParams(pnh, robot_.numLegs());  // throws naming the parameter
    controller_ = std::make_unique<Controller>(robot_, params_.controller);
    controller_->setFootholdRequestCallback([this](const FootholdRequestData& r) { publishRequest(r); });
    if (params_.use_elevation_map)
      controller_->setHeightFunction([this](double x, double y) { return mapHeight(x, y); });
    joint_names_ = robot_.jointNames();
    for (int i = 0; i < robot_.numLegs(); ++i) foot_index_[robot_.legs[i].foot_link] = i;

    cmd_pub_ = nh.advertise<hexapod_msgs::JointCommand>("/joint_command", 1000);  // slow listeners must not lose ticks
    gait_pub_ = nh.advertise<hexapod_msgs::GaitState>("/gait_state", 10);
    request_pub_ = nh.advertise<hexapod_msgs::FootholdRequest>("/foothold_request", 10);
    marker_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 2);
    const auto hints = ros::TransportHints().tcpNoDelay();
    // The tick's inputs go to a queue of their own, served by a thread of their own: a message wakes that
    // thread directly instead of passing through the nodelet manager's dispatcher and worker pool.
    ros::NodeHandle tick_nh(nh);
    tick_nh.setCallbackQueue(&tick_queue_);
    if (params_.input == "low_state") {
      low_state_sub_ = tick_nh.subscribe("/low_state", 10, &TripodControllerNodelet::onLowState, this, hints);
    } else {
      js_sub_ = subscribeSensor("/joint_states", js_, tick_nh, hints);
      imu_sub_ = subscribeSensor("/imu/data", imu_, tick_nh, hints);
      fc_sub_ = subscribeSensor("/foot_contacts", fc_, tick_nh, hints);
    }
    odom_sub_ = tick_nh.subscribe("/ground_truth/odom", 10, &TripodControllerNodelet::onOdom, this, hints);
    tick_thread_ = std::thread([this] {
      while (!stop_ && ros::ok()) tick_queue_.callAvailable(ros::WallDuration(0.05));
    });
    cmd_vel_sub_ = nh.subscribe("/cmd_vel", 10, &TripodControllerNodelet::onCmdVel, this);
    plan_sub_ = nh.subscribe("/foothold_plan", 10, &TripodControllerNodelet::onPlan, this);
    if (params_.use_elevation_map)
      map_sub_ = nh.subscribe("/elevation_map", 1, &TripodControllerNodelet::onMap, this);
    watchdog_ = nh.createWallTimer(ros::WallDuration(0.005), &TripodControllerNodelet::onWatchdog, this);
    NODELET_INFO("TripodControllerNodelet: %d legs, T_sw %.2f s, h_z %.2f m, CBC solver %s, plan deadline %.2f s, "
                 "input %s", robot_.numLegs(), params_.controller.gait.swing_duration,
                 params_.controller.swing.step_height, params_.controller.cbc.solver.c_str(), params_.plan_deadline,
                 params_.input.c_str());
  }

  // ---- inputs --------------------------------------------------------------------------------------
  void onLowState(const hexapod_msgs::LowState::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    takeLowState(m);
  }
  // node/input = sensor_topics: the three standard topics of one stamp make the tick's LowState.
  template <typename M>
  ros::Subscriber subscribeSensor(const std::string& topic, boost::shared_ptr<const M>& slot, ros::NodeHandle& nh,
                                  const ros::TransportHints& hints) {
    return nh.subscribe<M>(
        topic, 10,
        [this, &slot](const boost::shared_ptr<const M>& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          slot = m;
          assembleLowState();
        },
        ros::VoidConstPtr(), hints);
  }
  void assembleLowState() {
    if (!js_ || !imu_ || !fc_) return;
    const ros::Time stamp = fc_->header.stamp;  // the tick counter comes with the contacts
    if (js_->header.stamp != stamp || imu_->header.stamp != stamp || (low_ && low_->tick == fc_->tick)) return;
    const auto low = boost::make_shared<hexapod_msgs::LowState>();
    low->header = fc_->header;
    low->tick = fc_->tick;
    low->joints = *js_;
    low->imu = *imu_;
    low->contacts = fc_->contacts;
    takeLowState(low);
  }
  void takeLowState(const hexapod_msgs::LowState::ConstPtr& m) {  // under mutex_
    if (index_.empty()) {
      index_.assign(joint_names_.size(), -1);
      for (size_t k = 0; k < joint_names_.size(); ++k)
        for (size_t j = 0; j < m->joints.name.size(); ++j)
          if (m->joints.name[j] == joint_names_[k]) index_[k] = static_cast<int>(j);
    }
    low_ = m;
    last_low_wall_ = ros::WallTime::now();
    tryTick();
  }
  void onOdom(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    odom_ = m;
    tryTick();
  }
  void onCmdVel(const geometry_msgs::Twist::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    VelocityCommand c;
    c.vx = m->linear.x;
    c.vy = m->linear.y;
    c.yaw_rate = m->angular.z;
    if (!std::isfinite(c.vx) || !std::isfinite(c.vy) || !std::isfinite(c.yaw_rate)) {
      NODELET_WARN_THROTTLE(1.0, "TripodControllerNodelet: rejected non-finite /cmd_vel (%f, %f, %f); keeping zero",
                            c.vx, c.vy, c.yaw_rate);
      cmd_ = VelocityCommand();
      return;
    }
    const auto& cc = params_.controller;
    if (std::abs(c.vx) > cc.max_vx || std::abs(c.vy) > cc.max_vy || std::abs(c.yaw_rate) > cc.max_yaw_rate)
      NODELET_WARN_THROTTLE(1.0, "TripodControllerNodelet: /cmd_vel (%.3f, %.3f, %.3f) clamped to the limits "
                            "(%.2f, %.2f, %.2f)", c.vx, c.vy, c.yaw_rate, cc.max_vx, cc.max_vy, cc.max_yaw_rate);
    c.vx = std::clamp(c.vx, -cc.max_vx, cc.max_vx);
    c.vy = std::clamp(c.vy, -cc.max_vy, cc.max_vy);
    c.yaw_rate = std::clamp(c.yaw_rate, -cc.max_yaw_rate, cc.max_yaw_rate);
    cmd_ = c;
  }
  void onPlan(const hexapod_msgs::FootholdPlan::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (m->status != hexapod_msgs::FootholdPlan::STATUS_OK &&
        m->status != hexapod_msgs::FootholdPlan::STATUS_MAX_ITERATIONS) {
      ++plans_ignored_;
      return;  // the planner fell back to the preplanned footholds: keep Eq. 3 live
    }
    const double age = now_ - request_stamp_;
    if (m->step_id != request_step_ || age > params_.plan_deadline) {
      ++plans_late_;
      NODELET_WARN_THROTTLE(2.0, "TripodControllerNodelet: plan for step %u ignored (current step %u, %.3f s after "
                            "lift-off, deadline %.3f s); %u late so far", m->step_id, request_step_, age,
                            params_.plan_deadline, plans_late_);
      return;
    }
    std::vector<int> legs(m->legs.begin(), m->legs.end());
    std::vector<Eigen::Vector3d> f;
    for (const auto& p : m->footholds) f.push_back(toEigen(p));
    if (!controller_->applyPlan(m->step_id, legs, f)) ++plans_late_;
  }
  void onMap(const hexapod_msgs::ElevationMap::ConstPtr& m) {
    hexapod_description::TerrainGrid grid;
    std::string why;
    if (!hexapod_description::fromMessage(*m, grid, &why)) {
      NODELET_WARN_THROTTLE(2.0, "TripodControllerNodelet: rejected /elevation_map: %s", why.c_str());
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    map_ = std::move(grid);
    map_stamp_ = m->header.stamp.toSec();
    have_map_ = true;
  }
  /// Eq. 3 heights: the planner's lookup (bilinear, NaN unknown) on the latest map; NaN when it is too old.
  double mapHeight(double x, double y) const {  // called under mutex_ (from update())
    if (!have_map_ || now_ - map_stamp_ > params_.elevation_map_timeout) return std::numeric_limits<double>::quiet_NaN();
    return map_.heightAt(Eigen::Vector2d(x, y));
  }

  // ---- the lockstep tick ---------------------------------------------------------------------------
  /// Runs the tick of the newest /low_state once the odometry of its stamp is in (on odometry ticks). A missing
  /// odometry message must not stall the lockstep: after node/sync_wait (wall) the tick runs without it, and the
  /// stale check decides (damping stance when the estimate is too old).
  void tryTick(bool force = false) {
    if (!low_) return;
    const ros::Time stamp = low_->header.stamp;
    const uint64_t tick = low_->tick;
    if (have_tick_ && tick <= last_tick_) return;
    const bool missing = params_.odom_period_ticks > 0 &&
                         tick % static_cast<uint64_t>(params_.odom_period_ticks) == 0 &&
                         (!odom_ || odom_->header.stamp != stamp);
    if (missing && !force) {
      if (!pending_) {
        pending_ = true;
        pending_since_ = ros::WallTime::now();
      }
      return;
    }
    pending_ = false;
    have_tick_ = true;
    last_tick_ = tick;
    now_ = stamp.toSec();
    runTick(stamp, tick);
  }

  void runTick(const ros::Time& stamp, uint64_t tick) {
    const int nj = static_cast<int>(joint_names_.size());
    const sensor_msgs::JointState& js = low_->joints;
    RobotState s;
    s.q.setZero(nj);
    s.qd.setZero(nj);
    for (int k = 0; k < nj; ++k) {
      const int j = index_[k];
      if (j < 0 || j >= static_cast<int>(js.position.size())) {
        NODELET_ERROR_THROTTLE(2.0, "TripodControllerNodelet: /low_state lacks joint %s", joint_names_[k].c_str());
        return;
      }
      s.q[k] = js.position[j];
      s.qd[k] = j < static_cast<int>(js.velocity.size()) ? js.velocity[j] : 0.0;
    }
    s.contacts.resize(robot_.numLegs());
    for (const auto& c : low_->contacts) {
      const auto it = foot_index_.find(c.foot);
      if (it == foot_index_.end()) continue;
      auto& d = s.contacts[it->second];
      d.in_contact = c.in_contact;
      d.normal_force = c.normal_force;
      d.point = toEigen(c.point);
      d.normal = toEigen(c.normal);
      d.slip_speed = c.slip_speed;
    }
    const bool stale = !odom_ || now_ - odom_->header.stamp.toSec() > params_.stale_timeout;
    // Published as a shared pointer: a simulator in this nodelet manager takes it without copy or serialisation.
    const auto cmd_ptr = boost::make_shared<hexapod_msgs::JointCommand>();
    hexapod_msgs::JointCommand& cmd = *cmd_ptr;
    cmd.header.stamp = stamp;
    cmd.tick = tick;
    cmd.name = joint_names_;
    if (!odom_ && !initialised_) {
      // Nothing to estimate the body with yet: hold the joints where they are.
      const auto& j = params_.controller.joints;
      cmd.position.assign(s.q.data(), s.q.data() + nj);
      cmd.velocity.assign(nj, 0.0);
      cmd.effort.assign(nj, 0.0);
      cmd.kp.assign(nj, j.stand_up_kp);
      cmd.kd.assign(nj, j.stand_up_kd);
      cmd_pub_.publish(cmd_ptr);
      return;
    }
    if (stale && initialised_)
      NODELET_ERROR_THROTTLE(1.0, "TripodControllerNodelet: odometry older than %.3f s (sim time): damping stance",
                             params_.stale_timeout);
    controller_->setDamping(stale || low_stale_);
    if (odom_) {
      const Eigen::Quaterniond q_odom = toEigen(odom_->pose.pose.orientation).normalized();
      const Eigen::Vector3d v_world = q_odom * toEigen(odom_->twist.twist.linear);
      s.position = toEigen(odom_->pose.pose.position) + v_world * (now_ - odom_->header.stamp.toSec());
      s.linear_velocity = v_world;
      s.orientation = q_odom;
      s.angular_velocity = q_odom * toEigen(odom_->twist.twist.angular);
    }
    // the IMU of this very tick: attitude and body rate (base_link) rotated into the world
    const sensor_msgs::Imu& imu = low_->imu;
    s.orientation = toEigen(imu.orientation).normalized();
    s.angular_velocity = s.orientation * toEigen(imu.angular_velocity);
    initialised_ = true;
    const JointCommandData out = controller_->update(s, cmd_, now_);
    cmd.position.assign(out.position.data(), out.position.data() + nj);
    cmd.velocity.assign(out.velocity.data(), out.velocity.data() + nj);
    cmd.effort.assign(out.effort.data(), out.effort.data() + nj);
    cmd.kp.assign(out.kp.data(), out.kp.data() + nj);
    cmd.kd.assign(out.kd.data(), out.kd.data() + nj);
    cmd_pub_.publish(cmd_ptr);
    if (params_.gait_state_rate > 0 && now_ + 1e-9 >= next_gait_state_) {
      next_gait_state_ = now_ + 1.0 / params_.gait_state_rate;
      publishGaitState(stamp);
    }
    if (params_.marker_rate > 0 && now_ + 1e-9 >= next_marker_ && marker_pub_.getNumSubscribers() > 0) {
      next_marker_ = now_ + 1.0 / params_.marker_rate;
      publishMarkers(stamp);
    }
  }

  void onWatchdog(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!low_) return;
    if (pending_ && (ros::WallTime::now() - pending_since_).toSec() > params_.sync_wait) {
      ++forced_ticks_;
      NODELET_WARN_THROTTLE(2.0, "TripodControllerNodelet: odometry of tick %lu missing after %.3f s: running it "
                            "without (%lu so far)", static_cast<unsigned long>(low_->tick), params_.sync_wait,
                            static_cast<unsigned long>(forced_ticks_));
      tryTick(true);
    }
    const bool stale = (ros::WallTime::now() - last_low_wall_).toSec() > params_.low_state_timeout;
    if (stale && !low_stale_) {
      NODELET_ERROR("TripodControllerNodelet: no /low_state for %.2f s (wall): damping stance",
                    params_.low_state_timeout);
      // One damping command so an actuator that runs on keeps only damping.
      const int nj = static_cast<int>(joint_names_.size());
      const sensor_msgs::JointState& js = low_->joints;
      const auto cmd_ptr = boost::make_shared<hexapod_msgs::JointCommand>();
      hexapod_msgs::JointCommand& cmd = *cmd_ptr;
      cmd.header.stamp = low_->header.stamp;
      cmd.tick = last_tick_;
      cmd.name = joint_names_;
      cmd.position.assign(nj, 0.0);
      for (int k = 0; k < nj && index_[k] >= 0 && index_[k] < static_cast<int>(js.position.size()); ++k)
        cmd.position[k] = js.position[index_[k]];
      cmd.velocity.assign(nj, 0.0);
      cmd.effort.assign(nj, 0.0);
      cmd.kp.assign(nj, 0.0);
      cmd.kd.assign(nj, params_.controller.joints.damping_kd);
      cmd_pub_.publish(cmd_ptr);
    }
    if (!stale && low_stale_) NODELET_WARN("TripodControllerNodelet: /low_state back: standing up again");
    low_stale_ = stale;
  }

  // ---- outputs -------------------------------------------------------------------------------------
  void publishRequest(const FootholdRequestData& r) {  // from update(), under mutex_
    hexapod_msgs::FootholdRequest m;
    m.header.stamp = ros::Time(r.stamp);
    m.header.frame_id = "odom";
    m.step_id = r.step_id;
    m.swing_group = r.swing_group >= 0 ? static_cast<uint8_t>(r.swing_group) : 255;
    for (size_t k = 0; k < r.legs.size(); ++k) {
      m.legs.push_back(static_cast<uint8_t>(r.legs[k]));
      m.preplanned.push_back(tf2::toMsg(r.preplanned[k]));
    }
    m.max_adjustment = params_.max_adjustment;
    m.deadline = params_.plan_deadline;
    request_step_ = r.step_id;
    request_stamp_ = r.stamp;
    request_pub_.publish(m);
  }

  void publishGaitState(const ros::Time& stamp) {
    hexapod_msgs::GaitState g;
    g.header.stamp = stamp;
    g.header.frame_id = "odom";
    g.mode = static_cast<uint8_t>(controller_->mode());
    g.step_id = controller_->currentStep();
    const int group = controller_->swingGroup();
    bool any_swing = false;
    double phase = 0.0;
    for (int i = 0; i < robot_.numLegs(); ++i) {
      const auto& l = controller_->legs()[i];
      g.contact.push_back(l.contact);
      g.swing.push_back(l.scheduled_swing);
      if (l.scheduled_swing) {
        any_swing = true;
        phase = std::max(phase, l.swing_phase);
      }
      g.foot_position.push_back(tf2::toMsg(l.foot));
      g.foot_target.push_back(tf2::toMsg(l.target));
      g.force.push_back(toVector3(l.force));
    }
    g.swing_group = static_cast<uint8_t>(any_swing && group >= 0 ? group : int{hexapod_msgs::GaitState::SWING_NONE});
    g.phase = phase;
    const BodyState& b = controller_->bodyTarget();
    g.body_target.position = tf2::toMsg(b.position);
    g.body_target.orientation = tf2::toMsg(Eigen::Quaterniond(b.rotation));
    g.body_velocity_target.linear = toVector3(b.velocity);
    g.body_velocity_target.angular = toVector3(b.angular_velocity);
    g.qp_failures = controller_->qpFailures();
    g.planned_steps = controller_->plannedSteps();
    g.blind_steps = controller_->blindSteps();
    gait_pub_.publish(g);
  }

  void publishMarkers(const ros::Time& stamp) {
    visualization_msgs::MarkerArray arr;
    auto base = [&](int id, int type, const char* ns) {
      visualization_msgs::Marker m;
      m.header.stamp = stamp;
      m.header.frame_id = "odom";
      m.ns = ns;
      m.id = id;
      m.type = type;
      m.action = visualization_msgs::Marker::ADD;
      m.pose.orientation.w = 1.0;
      m.lifetime = ros::Duration(0.5);
      return m;
    };
    const auto& legs = controller_->legs();
    auto poly = base(0, visualization_msgs::Marker::LINE_STRIP, "support_polygon");
    poly.scale.x = 0.008;
    poly.color.g = 0.8;
    poly.color.a = 1.0;
    std::vector<int> stance;
    for (int i = 0; i < robot_.numLegs(); ++i)
      if (legs[i].mode == Controller::LegMode::kStance) stance.push_back(i);
    // order the stance feet by angle around their centroid
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int i : stance) c += legs[i].foot;
    if (!stance.empty()) c /= static_cast<double>(stance.size());
    std::sort(stance.begin(), stance.end(), [&](int a, int b) {
      return std::atan2(legs[a].foot.y() - c.y(), legs[a].foot.x() - c.x()) <
             std::atan2(legs[b].foot.y() - c.y(), legs[b].foot.x() - c.x());
    });
    for (int i : stance) poly.points.push_back(tf2::toMsg(legs[i].foot));
    if (!stance.empty()) poly.points.push_back(tf2::toMsg(legs[stance.front()].foot));
    // rviz flags degenerate markers (line strips under two points, empty lists, zero-length arrows) as
    // errors: delete those instead of sending them.
    if (poly.points.size() < 2) poly.action = visualization_msgs::Marker::DELETE;
    arr.markers.push_back(poly);
    auto targets = base(1, visualization_msgs::Marker::SPHERE_LIST, "targets");
    targets.scale.x = targets.scale.y = targets.scale.z = 0.03;
    targets.color.r = 1.0;
    targets.color.b = 1.0;
    targets.color.a = 1.0;
    for (const auto& l : legs)
      if (l.mode != Controller::LegMode::kStance) targets.points.push_back(tf2::toMsg(l.target));
    if (targets.points.empty()) targets.action = visualization_msgs::Marker::DELETE;
    arr.markers.push_back(targets);
    for (int i = 0; i < robot_.numLegs(); ++i) {
      const auto& l = legs[i];
      auto traj = base(10 + i, visualization_msgs::Marker::LINE_STRIP, "swing_trajectories");
      traj.scale.x = 0.005;
      traj.color.r = 1.0;
      traj.color.g = 0.5;
      traj.color.a = 1.0;
      if (l.mode == Controller::LegMode::kStance) traj.action = visualization_msgs::Marker::DELETE;
      for (int k = 0; k <= 20; ++k) {
        Eigen::Vector3d p, v;
        l.trajectory.evaluate(l.trajectory.duration() * k / 20.0, p, v);
        traj.points.push_back(tf2::toMsg(p));
      }
      arr.markers.push_back(traj);
      auto grf = base(20 + i, visualization_msgs::Marker::ARROW, "grf");
      grf.scale.x = 0.01;
      grf.scale.y = 0.02;
      grf.color.b = 1.0;
      grf.color.a = 1.0;
      if (l.force.norm() < 1.0) grf.action = visualization_msgs::Marker::DELETE;  // under 1 N: nothing to draw
      grf.points.push_back(tf2::toMsg(l.foot));
      grf.points.push_back(tf2::toMsg(Eigen::Vector3d(l.foot + l.force / 400.0)));  // 400 N per metre
      arr.markers.push_back(grf);
    }
    marker_pub_.publish(arr);
  }

  std::mutex mutex_;
  ros::CallbackQueue tick_queue_;
  std::thread tick_thread_;
  std::atomic<bool> stop_{false};
  hexapod_description::RobotDescription robot_;
  ros_layer::NodeParams params_;
  std::unique_ptr<Controller> controller_;
  std::vector<std::string> joint_names_;
  std::vector<int> index_;
  std::unordered_map<std::string, int> foot_index_;
  ros::Publisher cmd_pub_, gait_pub_, request_pub_, marker_pub_;
  ros::Subscriber low_state_sub_, js_sub_, imu_sub_, fc_sub_, odom_sub_, cmd_vel_sub_, plan_sub_, map_sub_;
  ros::WallTimer watchdog_;
  hexapod_msgs::LowState::ConstPtr low_;
  sensor_msgs::JointState::ConstPtr js_;  // node/input = sensor_topics
  sensor_msgs::Imu::ConstPtr imu_;
  hexapod_msgs::FootContactArray::ConstPtr fc_;
  nav_msgs::Odometry::ConstPtr odom_;
  hexapod_description::TerrainGrid map_;  // the latest /elevation_map
  double map_stamp_ = 0.0;
  bool have_map_ = false;
  VelocityCommand cmd_;
  ros::WallTime last_low_wall_;
  bool low_stale_ = false, have_tick_ = false, initialised_ = false, pending_ = false;
  ros::WallTime pending_since_;
  uint64_t forced_ticks_ = 0;
  uint64_t last_tick_ = 0;
  double now_ = 0.0, next_gait_state_ = 0.0, next_marker_ = 0.0, request_stamp_ = -1e9;
  unsigned request_step_ = 0, plans_late_ = 0, plans_ignored_ = 0;
};

}  // namespace hexapod_control

PLUGINLIB_EXPORT_CLASS(hexapod_control::TripodControllerNodelet, nodelet::Nodelet)
