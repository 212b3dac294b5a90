// hexapod_control/TripodControllerNodelet: the ROS face of hexapod_control::Controller. It only wires messages:
// one /low_state (encoders, joint torques and IMU of one tick) in, one /joint_command (same tick) out. The
// controller core estimates the state (EKF, IMU + leg kinematics) and publishes nothing itself; this layer
// publishes its estimate as TF odom -> base_link and /odometry (REP-105), and reports on /diagnostics.
// With node/input = sensor_topics the tick's state is assembled from /joint_states and /imu/data of one stamp
// instead (a driver that publishes only the standard topics).
#include <hexapod_description/ros/nodelet_init.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TransformStamped.h>
#include <tf2_ros/transform_broadcaster.h>
#include "hexapod_control/controller.h"
#include "hexapod_control/ros/params.h"

#include <hexapod_msgs/GaitState.h>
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
    joint_names_ = robot_.jointNames();

    cmd_pub_ = nh.advertise<hexapod_msgs::JointCommand>("/joint_command", 1000);  // slow listeners must not lose ticks
    gait_pub_ = nh.advertise<hexapod_msgs::GaitState>("/gait_state", 10);
    request_pub_ = nh.advertise<hexapod_msgs::FootholdRequest>("/foothold_request", 10);
    marker_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 2);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("/odometry", 50);
    diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
    diagnostics_->setHardwareID("none");
    diagnostics_->add("state estimator", this, &TripodControllerNodelet::diagnoseEstimator);
    diagnostics_->add("controller", this, &TripodControllerNodelet::diagnoseController);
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
    }
    tick_thread_ = std::thread([this] {
      while (!stop_ && ros::ok()) tick_queue_.callAvailable(ros::WallDuration(0.05));
    });
    cmd_vel_sub_ = nh.subscribe("/cmd_vel", 10, &TripodControllerNodelet::onCmdVel, this);
    plan_sub_ = nh.subscribe("/foothold_plan", 10, &TripodControllerNodelet::onPlan, this);
    if (params_.use_elevation_map)
      map_sub_ = nh.subscribe("/elevation_map", 1, &TripodControllerNodelet::onMap, this);
    diag_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
      std::lock_guard<std::mutex> lock(mutex_);
      diagnostics_->force_update();
    });
    NODELET_INFO("TripodControllerNodelet: %d legs, T_sw %.2f s, h_z %.2f m, CBC solver %s, plan deadline %.2f s, "
                 "input %s, odometry at %.0f Hz", robot_.numLegs(), params_.controller.gait.swing_duration,
                 params_.controller.swing.step_height, params_.controller.cbc.solver.c_str(),
                 params_.controller.plan_deadline, params_.input.c_str(), params_.odometry_rate);
  }

  // ---- inputs --------------------------------------------------------------------------------------
  void onLowState(const hexapod_msgs::LowState::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    takeLowState(m);
  }
  // node/input = sensor_topics: the two standard topics of one stamp make the tick's LowState.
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
    if (!js_ || !imu_) return;
    const ros::Time stamp = js_->header.stamp;
    if (imu_->header.stamp != stamp || (low_ && low_->header.stamp >= stamp)) return;
    const auto low = boost::make_shared<hexapod_msgs::LowState>();
    low->header = js_->header;
    // The standard topics carry no tick counter: a lockstep simulator's tick k is stamped k * tick_period.
    low->tick = static_cast<uint64_t>(std::llround(stamp.toSec() / params_.tick_period));
    low->joints = *js_;
    low->imu = *imu_;
    takeLowState(low);
  }
  void takeLowState(const hexapod_msgs::LowState::ConstPtr& m) {  // under mutex_
    if (index_.empty()) {
      index_.assign(joint_names_.size(), -1);
      for (size_t k = 0; k < joint_names_.size(); ++k)
        for (size_t j = 0; j < m->joints.name.size(); ++j)
          if (m->joints.name[j] == joint_names_[k]) index_[k] = static_cast<int>(j);
    }
    if (have_tick_ && m->tick <= last_tick_ && m->epoch == low_->epoch) return;  // old or repeated
    low_ = m;
    have_tick_ = true;
    last_tick_ = m->tick;
    runTick();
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
    cmd_ = c;  // the controller clamps it (and counts)
    cmd_wall_ = ros::WallTime::now();
    if (cmd_stale_) NODELET_INFO("TripodControllerNodelet: /cmd_vel back");
    cmd_stale_ = false;
  }
  void onPlan(const hexapod_msgs::FootholdPlan::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (m->status != hexapod_msgs::FootholdPlan::STATUS_OK &&
        m->status != hexapod_msgs::FootholdPlan::STATUS_MAX_ITERATIONS) {
      ++plans_ignored_;
      return;  // the planner fell back to the preplanned footholds: keep Eq. 3 live
    }
    std::vector<int> legs(m->legs.begin(), m->legs.end());
    std::vector<Eigen::Vector3d> f;
    for (const auto& p : m->footholds) f.push_back(toEigen(p));
    const auto verdict = controller_->applyPlan(m->step_id, legs, f);
    if (verdict == Controller::PlanVerdict::kLate || verdict == Controller::PlanVerdict::kWrongStep)
      NODELET_WARN_THROTTLE(2.0, "TripodControllerNodelet: plan for step %u ignored (current step %u, %s; deadline "
                            "%.3f s); %u late, %u for another step so far", m->step_id, controller_->currentStep(),
                            verdict == Controller::PlanVerdict::kLate ? "past its deadline" : "not the current step",
                            params_.controller.plan_deadline, controller_->plansLate(), controller_->plansWrongStep());
  }
  /// A map must be in the odom frame, not stamped ahead of the newest tick, and well formed; otherwise it is
  /// rejected (counted, throttled warning naming the field) and the previous one stays.
  void onMap(const hexapod_msgs::ElevationMap::ConstPtr& m) {
    auto grid = std::make_shared<hexapod_description::TerrainGrid>();
    std::string why;
    if (m->header.frame_id != params_.odom_frame) {
      why = "header.frame_id '" + m->header.frame_id + "' is not '" + params_.odom_frame + "'";
    } else if (!hexapod_description::fromMessage(*m, *grid, &why)) {
      // why says which field
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (why.empty() && have_tick_ && m->header.stamp.toSec() > now_ + kMaxMapLead) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "header.stamp %.3f s is %.3f s ahead of the newest tick", m->header.stamp.toSec(),
                    m->header.stamp.toSec() - now_);
      why = buf;
    }
    if (!why.empty()) {
      ++maps_rejected_;
      NODELET_WARN_THROTTLE(2.0, "TripodControllerNodelet: rejected /elevation_map (%lu so far): %s",
                            static_cast<unsigned long>(maps_rejected_), why.c_str());
      return;
    }
    controller_->setElevationMap(std::move(grid), m->header.stamp.toSec());
  }
  static constexpr double kMaxMapLead = 0.1;  ///< [s] a map may lead the controller's clock by this (/clock lag)

  // ---- the tick ------------------------------------------------------------------------------------
  /// LowState -> SensorData. A joint the message lacks, or a non-finite reading, is passed on as NaN: the core
  /// keeps that joint's last value and the estimator gates it. A non-finite IMU sample is dropped and counted.
  SensorData toSensorData(const hexapod_msgs::LowState& low) {
    const int nj = static_cast<int>(joint_names_.size());
    const sensor_msgs::JointState& js = low.joints;
    SensorData s;
    s.tick = low.tick;
    s.stamp = low.header.stamp.toSec();
    s.epoch = low.epoch;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.q.setConstant(nj, nan);
    s.qd.setConstant(nj, nan);
    s.tau.setConstant(nj, nan);
    for (int k = 0; k < nj; ++k) {
      const int j = index_[k];
      if (j < 0) continue;
      const size_t u = static_cast<size_t>(j);
      if (u < js.position.size()) s.q[k] = js.position[u];
      if (u < js.velocity.size()) s.qd[k] = js.velocity[u];
      if (u < js.effort.size()) s.tau[k] = js.effort[u];
    }
    if (low.foot_switch.size() == static_cast<size_t>(robot_.numLegs()))
      s.foot_switch.assign(low.foot_switch.begin(), low.foot_switch.end());
    s.gyro = toEigen(low.imu.angular_velocity);
    s.accel = toEigen(low.imu.linear_acceleration);
    const bool finite = s.gyro.allFinite() && s.accel.allFinite();
    // A sample not newer than the last one used is stale (a driver repeating its last IMU sample): missing.
    const bool fresh = low.imu.header.stamp > last_imu_stamp_;
    s.imu_valid = finite && fresh;
    if (s.imu_valid) last_imu_stamp_ = low.imu.header.stamp;
    if (!finite) {
      ++imu_rejected_;
      NODELET_WARN_THROTTLE(2.0, "TripodControllerNodelet: non-finite IMU sample dropped (%lu so far)",
                            static_cast<unsigned long>(imu_rejected_));
    }
    if (!s.q.allFinite())
      NODELET_WARN_THROTTLE(2.0, "TripodControllerNodelet: /low_state tick %lu lacks joints or has non-finite "
                            "angles; the last values are kept", static_cast<unsigned long>(low.tick));
    return s;
  }

  void runTick() {  // under mutex_
    const int nj = static_cast<int>(joint_names_.size());
    const ros::Time stamp = low_->header.stamp;
    const SensorData s = toSensorData(*low_);
    now_ = s.stamp;
    const JointCommandData out = controller_->update(s, deadman());
    // Published as a shared pointer: a simulator in this nodelet manager takes it without copy or serialisation.
    const auto cmd_ptr = boost::make_shared<hexapod_msgs::JointCommand>();
    hexapod_msgs::JointCommand& cmd = *cmd_ptr;
    cmd.header.stamp = stamp;
    cmd.tick = low_->tick;
    cmd.name = joint_names_;
    cmd.position.assign(out.position.data(), out.position.data() + nj);
    cmd.velocity.assign(out.velocity.data(), out.velocity.data() + nj);
    cmd.effort.assign(out.effort.data(), out.effort.data() + nj);
    cmd.kp.assign(out.kp.data(), out.kp.data() + nj);
    cmd.kd.assign(out.kd.data(), out.kd.data() + nj);
    cmd_pub_.publish(cmd_ptr);
    if (controller_->estimator().ready() && params_.odometry_rate > 0 && now_ + 1e-9 >= next_odometry_) {
      next_odometry_ = now_ + 1.0 / params_.odometry_rate;
      publishOdometry(stamp);
    }
    if (params_.gait_state_rate > 0 && now_ + 1e-9 >= next_gait_state_) {
      next_gait_state_ = now_ + 1.0 / params_.gait_state_rate;
      publishGaitState(stamp);
    }
    if (params_.marker_rate > 0 && now_ + 1e-9 >= next_marker_ && marker_pub_.getNumSubscribers() > 0) {
      next_marker_ = now_ + 1.0 / params_.marker_rate;
      publishMarkers(stamp);
    }
  }

  /// The velocity command, or zero once no /cmd_vel has come for node/cmd_vel_timeout of wall time (a dead
  /// teleop or planner must not leave the robot walking). Wall time: the publisher's silence is a wall-clock
  /// event, whatever the simulation's speed.
  VelocityCommand deadman() {  // under mutex_
    if (params_.cmd_vel_timeout <= 0 || cmd_.isZero() || cmd_wall_.isZero()) return cmd_;
    if ((ros::WallTime::now() - cmd_wall_).toSec() <= params_.cmd_vel_timeout) return cmd_;
    if (!cmd_stale_) {
      ++deadman_stops_;
      NODELET_WARN("TripodControllerNodelet: no /cmd_vel for %.2f s (wall, node/cmd_vel_timeout): stopping",
                   params_.cmd_vel_timeout);
    }
    cmd_stale_ = true;
    return VelocityCommand();
  }

  /// The estimate as TF odom -> base_link and nav_msgs/Odometry (pose covariance in odom axes, twist and its
  /// covariance in base_link, as REP-105 / nav_msgs define them).
  void publishOdometry(const ros::Time& stamp) {
    const StateEstimator& est = controller_->estimator();
    const BodyState& e = est.estimate();
    const Eigen::Quaterniond q(e.rotation);
    geometry_msgs::TransformStamped tf;
    tf.header.stamp = stamp;
    tf.header.frame_id = params_.odom_frame;
    tf.child_frame_id = params_.base_frame;
    tf.transform.translation = toVector3(e.position);
    tf.transform.rotation = tf2::toMsg(q);
    tf_broadcaster_.sendTransform(tf);
    nav_msgs::Odometry o;
    o.header = tf.header;
    o.child_frame_id = params_.base_frame;
    o.pose.pose.position = tf2::toMsg(e.position);
    o.pose.pose.orientation = tf.transform.rotation;
    const Eigen::Matrix3d Rt = e.rotation.transpose();
    o.twist.twist.linear = toVector3(Rt * e.velocity);
    o.twist.twist.angular = toVector3(Rt * e.angular_velocity);
    const Eigen::Matrix<double, 9, 9> P = est.poseVelocityCovariance();
    Eigen::Matrix<double, 6, 6> pose = P.topLeftCorner<6, 6>();
    Eigen::Matrix<double, 6, 6> twist = Eigen::Matrix<double, 6, 6>::Zero();
    twist.topLeftCorner<3, 3>() = Rt * P.bottomRightCorner<3, 3>() * Rt.transpose();
    const double gyro_var = std::pow(params_.controller.estimator.gyro_noise_density, 2) * params_.odometry_rate;
    twist.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * gyro_var;  // rate: white gyro noise at this rate
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) {
        o.pose.covariance[6 * r + c] = pose(r, c);
        o.twist.covariance[6 * r + c] = twist(r, c);
      }
    odom_pub_.publish(o);
  }

  void diagnoseEstimator(diagnostic_updater::DiagnosticStatusWrapper& d) {  // under mutex_ (force_update)
    const StateEstimator& est = controller_->estimator();
    using S = StateEstimator::Status;
    const auto& c = est.counters();
    switch (est.status()) {
      case S::kInitialising: d.summary(diagnostic_msgs::DiagnosticStatus::WARN, "initialising (robot must stand still)"); break;
      case S::kReady: d.summary(diagnostic_msgs::DiagnosticStatus::OK, "ready"); break;
      case S::kNoImu: d.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no IMU: propagating on leg kinematics only"); break;
    }
    const Eigen::Matrix<double, 9, 9> P = est.poseVelocityCovariance();
    d.add("position sigma xy [m]", std::sqrt(P(0, 0) + P(1, 1)));
    d.add("yaw sigma [deg]", std::sqrt(P(5, 5)) * 180.0 / M_PI);
    d.add("imu age [s]", est.imuAge());
    d.add("imu samples rejected (non-finite)", imu_rejected_);
    d.add("imu ticks missing", c.imu_missing);
    d.add("encoder readings rejected", c.encoder_rejected);
    d.add("stance-foot updates rejected (slip gate)", c.slips_rejected);
    const Eigen::Vector3d bg = est.gyroBias() * 180.0 / M_PI;
    d.addf("gyro bias [deg/s]", "%.4f %.4f %.4f", bg.x(), bg.y(), bg.z());
  }

  void diagnoseController(diagnostic_updater::DiagnosticStatusWrapper& d) {
    const char* modes[] = {"idle", "standing up", "standing", "walking", "damping"};
    const int mode = static_cast<int>(controller_->mode());
    d.summary(controller_->mode() == Controller::Mode::kDamping ? diagnostic_msgs::DiagnosticStatus::ERROR
                                                                 : diagnostic_msgs::DiagnosticStatus::OK,
              modes[mode]);
    d.add("step", controller_->currentStep());
    d.add("planned steps", controller_->plannedSteps());
    d.add("blind steps", controller_->blindSteps());
    d.add("plans late", controller_->plansLate());
    d.add("plans for another step", controller_->plansWrongStep());
    d.add("plans ignored (planner fell back)", plans_ignored_);
    d.add("velocity commands clamped", controller_->commandsClamped());
    d.add("cmd_vel deadman stops", deadman_stops_);
    d.add("elevation maps rejected", maps_rejected_);
    d.add("CBC QP failures", controller_->qpFailures());
    d.add("planned footholds moved off unknown cells / risers", controller_->footholdsMoved());
    d.add("planned footholds without a safe point nearby", controller_->footholdsUnsafe());
    d.add("touchdown safe holds", controller_->gait().holds());
    d.add("retreats to the lift-off point (no ground found)", controller_->retreats());
    d.add("holding (a leg found no ground)", controller_->gait().holding() ? "yes" : "no");
    d.add("body posture", controller_->posture().tilted ? "follows stairs/slope" : "level");
    d.add("restarts", controller_->restarts());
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
    m.deadline = params_.controller.plan_deadline;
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
  ros::Publisher cmd_pub_, gait_pub_, request_pub_, marker_pub_, odom_pub_;
  ros::Subscriber low_state_sub_, js_sub_, imu_sub_, cmd_vel_sub_, plan_sub_, map_sub_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer diag_timer_;
  hexapod_msgs::LowState::ConstPtr low_;
  sensor_msgs::JointState::ConstPtr js_;  // node/input = sensor_topics
  sensor_msgs::Imu::ConstPtr imu_;
  VelocityCommand cmd_;
  ros::WallTime cmd_wall_;  // when the last /cmd_vel came
  bool cmd_stale_ = false;
  uint64_t deadman_stops_ = 0, maps_rejected_ = 0;
  bool have_tick_ = false;
  uint64_t last_tick_ = 0, imu_rejected_ = 0;
  ros::Time last_imu_stamp_;
  double now_ = 0.0, next_gait_state_ = 0.0, next_marker_ = 0.0, next_odometry_ = 0.0;
  unsigned plans_ignored_ = 0;
};

}  // namespace hexapod_control

PLUGINLIB_EXPORT_CLASS(hexapod_control::TripodControllerNodelet, nodelet::Nodelet)
