// hexapod_sim/BulletSimNodelet: the ROS face of hexapod_sim::Simulator. One thread of its own runs the loop
//   [lockstep: wait for the command answering tick k] -> step -> publish tick k+1
// and serves the subscriptions and services from its own callback queue between ticks, so the simulator is
// never touched concurrently and lockstep runs are deterministic.
//
// Loaded into the controller's nodelet manager (launch/sim.launch, arg manager), /low_state and /joint_command
// travel as shared pointers between the two threads: one thread wake-up per direction and no serialisation,
// the way gazebo_ros_control runs controllers inside the simulator's process. Standalone (`nodelet
// standalone`, or the bullet_sim executable) it is an ordinary node.
//
// What the robot measures (/low_state, /joint_states, /imu/data) comes from hexapod_sim::SensorModel with the
// profile of sensors/profile (realistic: noisy, biased IMU without orientation, quantised encoders,
// finite-difference velocity, noisy torque, lagged and delayed actuators with friction). The truth goes to
// /ground_truth/odom and /ground_truth/foot_contacts only; TF odom -> base_link is the state estimator's,
// unless publish_ground_truth_tf asks for the true pose (tests without an estimator).
#include <hexapod_description/ros/nodelet_init.h>
#include <hexapod_msgs/FootContactArray.h>
#include <hexapod_msgs/JointCommand.h>
#include <hexapod_msgs/LowState.h>
#include <hexapod_description/robot_description.h>
#include <hexapod_description/ros/param_reader.h>
#include <hexapod_description/validation.h>
#include <hexapod_msgs/LoadTerrain.h>
#include <hexapod_msgs/ResetRobot.h>
#include <hexapod_sim/depth_camera.h>
#include <hexapod_sim/ros/params.h>
#include <hexapod_sim/sensor_model.h>
#include <hexapod_sim/simulator.h>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_msgs/UInt64.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <thread>

namespace hexapod_sim {


class BulletSimNodelet : public nodelet::Nodelet {
 public:
  ~BulletSimNodelet() override {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

 private:
  void onInit() override {
    // Copies of the nodelet's handles (namespace, remappings) on the simulation thread's own queue.
    nh_ = getNodeHandle();
    pnh_ = getPrivateNodeHandle();
    nh_.setCallbackQueue(&queue_);
    pnh_.setCallbackQueue(&queue_);
    hexapod_description::initNodelet(getName(), [this] { setUp(); }, [] { ros::requestShutdown(); });
    thread_ = std::thread([this] {
      if (run() != 0) ros::requestShutdown();  // a required node: the launch ends with it
    });
  }

  void setUp() {
    params_ = ros_params::load(pnh_);
    if (params_.urdf_path.empty()) {
      std::string xml;
      if (!nh_.getParam("/robot_description", xml))
        throw hexapod_description::ParameterError(hexapod_description::ros_params::fullName(pnh_, "urdf_path"), "\"\"",
                                                  "a URDF path, or the /robot_description parameter set");
      desc_ = hexapod_description::loadRobotDescriptionFromString(xml, params_.robot_yaml);
    } else {
      desc_ = hexapod_description::loadRobotDescription(params_.urdf_path, params_.robot_yaml);
    }
    SimConfig cfg = params_.sim;
    if (params_.spawn_joint_positions.empty()) {
      cfg.spawn_q = hexapod_description::stanceJointPositions(desc_, params_.stance_reach, params_.stance_depth);
    } else {
      hexapod_description::validation::requireSize(
          hexapod_description::ros_params::fullName(pnh_, "spawn/joint_positions"), params_.spawn_joint_positions.size(),
          static_cast<size_t>(desc_.numJoints()));
      cfg.spawn_q = Eigen::Map<const Eigen::VectorXd>(params_.spawn_joint_positions.data(), desc_.numJoints());
    }
    sim_ = std::make_unique<Simulator>(desc_, loadTerrainFile(params_.terrain_path), cfg);
    sensors_ = std::make_unique<SensorModel>(params_.sensors, sim_->jointEffort(), cfg.dt, params_.sensor_seed);
    if (params_.camera_enabled) camera_ = std::make_unique<DepthCamera>(params_.camera);
    for (int i = 0; i < sim_->numJoints(); ++i) joint_index_[sim_->jointNames()[i]] = i;

    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 1000);
    low_state_pub_ = nh_.advertise<hexapod_msgs::LowState>("/low_state", 1000);
    joint_pub_ = nh_.advertise<sensor_msgs::JointState>("/joint_states", 1000);
    contact_pub_ = nh_.advertise<hexapod_msgs::FootContactArray>("/ground_truth/foot_contacts", 20000);
    imu_pub_ = nh_.advertise<sensor_msgs::Imu>("/imu/data", 1000);
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("/ground_truth/odom", 5000);
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("/camera/depth/points", 2);
    marker_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("/terrain_markers", 1, true);
    rejected_pub_ = pnh_.advertise<std_msgs::UInt64>("rejected_commands", 1, true);
    cmd_sub_ = nh_.subscribe("/joint_command", 10, &BulletSimNodelet::onCommand, this, hints);
    reset_srv_ = pnh_.advertiseService("reset_robot", &BulletSimNodelet::onReset, this);
    terrain_srv_ = pnh_.advertiseService("load_terrain", &BulletSimNodelet::onLoadTerrain, this);
    publishMarkers();
    publishRejected();
    odom_every_ = std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(1.0 / (params_.odom_rate * cfg.dt))));
    auto every = [&](double rate) { return std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(1.0 / (rate * cfg.dt)))); };
    clock_every_ = every(params_.clock_rate);
    joint_states_every_ = every(params_.joint_states_rate);
    imu_every_ = std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(1.0 / (params_.imu_rate * cfg.dt))));
    if (params_.publish_ground_truth_tf) tf_ = std::make_unique<tf2_ros::TransformBroadcaster>();
    NODELET_INFO("bullet_sim: %d joints, terrain '%s' (%zu boxes), %s mode, camera %s %dx%d at %.0f Hz, sensors '%s' "
                 "(seed %lu, gyro bias %.4f %.4f %.4f rad/s), ground-truth TF %s",
             sim_->numJoints(), sim_->terrain().name.c_str(), sim_->terrain().boxes.size(),
             params_.lockstep ? "lockstep" : (params_.real_time ? "real-time" : "free-running"),
             params_.camera_enabled ? "on" : "off", params_.camera.width, params_.camera.height, params_.camera_rate,
             params_.sensors.name.c_str(), static_cast<unsigned long>(params_.sensor_seed), sensors_->gyroBias().x(),
             sensors_->gyroBias().y(), sensors_->gyroBias().z(), tf_ ? "on" : "off");
  }

  int run() {
    publishState();
    auto running = [this] { return ros::ok() && !stop_; };
    auto wall0 = std::chrono::steady_clock::now();
    double sim0 = sim_->time();
    while (running()) {
      if (params_.lockstep) {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(params_.lockstep_timeout);
        while (running() && !(have_answer_ && answered_tick_ >= sim_->tick())) {
          const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
          if (left <= 0) {
            ++timeouts_;
            NODELET_WARN_THROTTLE(5.0, "bullet_sim: no command for tick %lu within %.3f s, holding the last one (%lu timeouts)",
                              static_cast<unsigned long>(sim_->tick()), params_.lockstep_timeout,
                              static_cast<unsigned long>(timeouts_));
            break;
          }
          queue_.callAvailable(ros::WallDuration(std::min(left, 0.01)));
        }
      } else {
        queue_.callAvailable(ros::WallDuration(0));
      }
      // Real time (free-running), or at most real_time_factor x real time (lockstep): asynchronous parts of
      // the graph, such as perception, see the sensor rates they would see on the robot.
      if (params_.real_time) {
        const auto target = wall0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double>((sim_->time() - sim0) / params_.real_time_factor));
        const auto now = std::chrono::steady_clock::now();
        if (target > now) {
          std::this_thread::sleep_until(target);
        } else if (now - target > std::chrono::milliseconds(200)) {
          wall0 = now;  // fell behind (busy machine, slow controller): do not sprint to catch up
          sim0 = sim_->time();
        }
      }
      if (!running()) break;
      try {
        sim_->step();
      } catch (const SimError& e) {
        NODELET_FATAL("bullet_sim: %s -- stopping", e.what());
        return 1;
      }
      publishState();
    }
    return 0;
  }

  void onCommand(const hexapod_msgs::JointCommand::ConstPtr& msg) {
    const int n = sim_->numJoints();
    JointCommandData c = sim_->currentCommand();
    std::string why;
    const size_t m = msg->name.empty() ? static_cast<size_t>(n) : msg->name.size();
    auto sized = [&](const std::vector<double>& v, bool optional) { return v.size() == m || (optional && v.empty()); };
    if (msg->tick > sim_->tick()) {
      // A command answers a state already published; one from the future would release lockstep for good.
      why = "tick " + std::to_string(msg->tick) + " is ahead of the simulator's tick " + std::to_string(sim_->tick());
    } else if (!sized(msg->position, false) || !sized(msg->kp, false) || !sized(msg->kd, false) ||
        !sized(msg->velocity, true) || !sized(msg->effort, true)) {
      why = "array sizes do not match (" + std::to_string(m) + " joints; position, kp, kd required)";
    } else {
      for (size_t k = 0; k < m && why.empty(); ++k) {
        int i = static_cast<int>(k);
        if (!msg->name.empty()) {
          auto it = joint_index_.find(msg->name[k]);
          if (it == joint_index_.end()) {
            why = "unknown joint '" + msg->name[k] + "'";
            break;
          }
          i = it->second;
        }
        c.position[i] = msg->position[k];
        c.kp[i] = msg->kp[k];
        c.kd[i] = msg->kd[k];
        c.velocity[i] = msg->velocity.empty() ? 0.0 : msg->velocity[k];
        c.effort[i] = msg->effort.empty() ? 0.0 : msg->effort[k];
      }
    }
    bool ok = why.empty();
    if (ok) ok = sim_->setCommand(c, &why);
    else ++bad_messages_;
    if (!ok) {
      NODELET_WARN_THROTTLE(1.0, "bullet_sim: rejected /joint_command (tick %lu): %s", static_cast<unsigned long>(msg->tick),
                        why.c_str());
      publishRejected();
      return;
    }
    have_answer_ = true;
    answered_tick_ = std::max<uint64_t>(answered_tick_, msg->tick);
  }

  bool onReset(hexapod_msgs::ResetRobot::Request& req, hexapod_msgs::ResetRobot::Response& res) {
    try {
      Eigen::Quaterniond orientation;
      tf2::fromMsg(req.pose.orientation, orientation);
      Eigen::Isometry3d pose = sim_->spawnPose();  // an all-zero orientation asks for the spawn pose
      if (orientation.norm() > 1e-6) {
        Eigen::Vector3d position;
        tf2::fromMsg(req.pose.position, position);
        pose = Eigen::Isometry3d::Identity();
        pose.linear() = orientation.normalized().toRotationMatrix();
        pose.translation() = position;
      }
      Eigen::VectorXd q;
      if (!req.joint_positions.empty())
        q = Eigen::Map<const Eigen::VectorXd>(req.joint_positions.data(), req.joint_positions.size());
      sim_->resetRobot(pose, q);
      sensors_->reset();  // a teleport: new epoch, no finite difference across it
      res.success = true;
      res.message = "robot reset";
    } catch (const std::exception& e) {
      res.success = false;
      res.message = e.what();
    }
    return true;
  }

  bool onLoadTerrain(hexapod_msgs::LoadTerrain::Request& req, hexapod_msgs::LoadTerrain::Response& res) {
    try {
      sim_->loadTerrain(loadTerrainFile(req.path));
      sensors_->reset();
      publishMarkers();
      res.success = true;
      res.message = "loaded terrain '" + sim_->terrain().name + "'";
    } catch (const std::exception& e) {
      res.success = false;
      res.message = e.what();
      NODELET_ERROR("bullet_sim: load_terrain: %s", e.what());
    }
    return true;
  }

  void publishRejected() {
    std_msgs::UInt64 m;
    m.data = sim_->rejectedCommands() + bad_messages_;
    rejected_pub_.publish(m);
  }

  /// Tick k's sensors: /low_state (the controller's input) every tick, measured by the SensorModel;
  /// /joint_states, /imu/data (the same measurements), /ground_truth/foot_contacts, /clock, the
  /// ground-truth odometry (and TF), and the camera at their own rates.
  void publishState() {
    const SimState& s = sim_->state();
    const hexapod_description::SensorData m = sensors_->measure(s);
    const ros::Time stamp(s.time);
    if (s.tick % clock_every_ == 0) {
      rosgraph_msgs::Clock clk;
      clk.clock = stamp;
      clock_pub_.publish(clk);
    }

    // Odometry before /low_state: a controller that waits for both on odometry ticks then finds the
    // odometry already queued when the state wakes it.
    boost::shared_ptr<nav_msgs::Odometry> od_ptr;
    if (s.tick % odom_every_ == 0) {
      od_ptr = boost::make_shared<nav_msgs::Odometry>();
      nav_msgs::Odometry& od = *od_ptr;
      od.header.stamp = stamp;
      od.header.frame_id = params_.odom_frame;
      od.child_frame_id = params_.base_frame;
      od.pose.pose.position = tf2::toMsg(s.base_position);
      od.pose.pose.orientation = tf2::toMsg(s.base_orientation);
      // nav_msgs convention: the twist is expressed in child_frame_id (base_link)
      tf2::toMsg(s.base_orientation.inverse() * s.base_linear_velocity, od.twist.twist.linear);
      tf2::toMsg(s.base_angular_velocity_body, od.twist.twist.angular);
      odom_pub_.publish(od_ptr);
    }

    // Published as shared pointers: nodelets in this manager get them without a copy or serialisation.
    const auto low_ptr = boost::make_shared<hexapod_msgs::LowState>();
    hexapod_msgs::LowState& low = *low_ptr;
    low.header.stamp = stamp;
    low.header.frame_id = params_.odom_frame;
    low.tick = m.tick;
    low.epoch = m.epoch;
    sensor_msgs::JointState& js = low.joints;
    js.header.stamp = stamp;
    js.name = sim_->jointNames();
    js.position.assign(m.q.data(), m.q.data() + m.q.size());
    js.velocity.assign(m.qd.data(), m.qd.data() + m.qd.size());
    js.effort.assign(m.tau.data(), m.tau.data() + m.tau.size());
    low.foot_switch.assign(m.foot_switch.begin(), m.foot_switch.end());

    sensor_msgs::Imu& imu = low.imu;
    imu.header.stamp = stamp;
    imu.header.frame_id = params_.base_frame;
    const SensorProfile& profile = sensors_->profile();
    if (profile.imu.provides_orientation) {
      imu.orientation = tf2::toMsg(s.imu.orientation);
      for (int k = 0; k < 3; ++k) imu.orientation_covariance[4 * k] = 1e-9;
    } else {
      imu.orientation.w = 1.0;  // REP-145: no orientation estimate
      imu.orientation_covariance[0] = -1.0;
    }
    tf2::toMsg(m.gyro, imu.angular_velocity);
    tf2::toMsg(m.accel, imu.linear_acceleration);
    // per-sample white-noise variance (the biases are not in it: the consumer estimates them)
    const double vg = std::max(1e-12, sensors_->gyroSigma() * sensors_->gyroSigma());
    const double va = std::max(1e-12, sensors_->accelSigma() * sensors_->accelSigma());
    for (int k = 0; k < 3; ++k) {
      imu.angular_velocity_covariance[4 * k] = vg;
      imu.linear_acceleration_covariance[4 * k] = va;
    }
    low_state_pub_.publish(low_ptr);

    if (od_ptr && tf_) {
      geometry_msgs::TransformStamped tf;
      tf.header = od_ptr->header;
      tf.child_frame_id = params_.base_frame;
      tf2::toMsg(s.base_position, tf.transform.translation);
      tf.transform.rotation = od_ptr->pose.pose.orientation;
      tf_->sendTransform(tf);
    }

    if (s.tick % joint_states_every_ == 0) joint_pub_.publish(boost::make_shared<sensor_msgs::JointState>(js));
    if (contact_pub_.getNumSubscribers() > 0) {  // ground truth, for metrics and tests
      const auto fc = boost::make_shared<hexapod_msgs::FootContactArray>();
      fc->header = low.header;
      fc->tick = low.tick;
      for (size_t f = 0; f < s.feet.size(); ++f) {
        hexapod_msgs::FootContact c;
        c.foot = sim_->footLinks()[f];
        c.in_contact = s.feet[f].in_contact;
        c.normal_force = s.feet[f].normal_force;
        c.point = tf2::toMsg(s.feet[f].point);
        tf2::toMsg(s.feet[f].normal, c.normal);
        c.slip_speed = s.feet[f].slip_speed;
        fc->contacts.push_back(c);
      }
      contact_pub_.publish(fc);
    }
    if (s.tick % imu_every_ == 0) imu_pub_.publish(boost::make_shared<sensor_msgs::Imu>(imu));

    if (camera_ && s.time + 1e-9 >= next_camera_time_) {
      next_camera_time_ = s.time + 1.0 / params_.camera_rate - 1e-9;
      if (cloud_pub_.getNumSubscribers() > 0) publishCloud(stamp);
    }
  }

  void publishCloud(const ros::Time& stamp) {
    const DepthFrame f = camera_->render(*sim_);
    const auto cloud_ptr = boost::make_shared<sensor_msgs::PointCloud2>();
    sensor_msgs::PointCloud2& cloud = *cloud_ptr;
    cloud.header.stamp = stamp;
    cloud.header.frame_id = params_.camera.optical_frame;
    sensor_msgs::PointCloud2Modifier mod(cloud);
    mod.setPointCloud2FieldsByString(1, "xyz");
    mod.resize(f.points.size());
    cloud.height = 1;
    cloud.width = static_cast<uint32_t>(f.points.size());
    cloud.is_dense = true;
    sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
    for (const auto& p : f.points) {
      *x = p.x();
      *y = p.y();
      *z = p.z();
      ++x, ++y, ++z;
    }
    cloud_pub_.publish(cloud_ptr);
  }

  void publishMarkers() {
    visualization_msgs::MarkerArray arr;
    visualization_msgs::Marker clear;
    clear.action = visualization_msgs::Marker::DELETEALL;
    arr.markers.push_back(clear);
    const Terrain& t = sim_->terrain();
    int id = 0;
    auto base = [&](int type) {
      visualization_msgs::Marker m;
      m.header.frame_id = params_.odom_frame;
      m.ns = "terrain";
      m.id = id++;
      m.type = type;
      m.action = visualization_msgs::Marker::ADD;
      m.pose.orientation.w = 1.0;
      m.color.r = 0.6f;
      m.color.g = 0.55f;
      m.color.b = 0.45f;
      m.color.a = 1.0f;
      return m;
    };
    if (t.ground_plane) {
      auto m = base(visualization_msgs::Marker::CUBE);
      m.pose.position.z = t.ground_z - 0.005;
      m.scale.x = m.scale.y = 20.0;
      m.scale.z = 0.01;
      m.color.r = m.color.g = m.color.b = 0.4f;
      arr.markers.push_back(m);
    }
    for (const auto& b : t.boxes) {
      auto m = base(visualization_msgs::Marker::CUBE);
      m.pose.position = tf2::toMsg(b.position);
      m.pose.orientation = tf2::toMsg(Eigen::Quaterniond(b.pose().linear()));
      tf2::toMsg(b.size, m.scale);
      arr.markers.push_back(m);
    }
    for (const auto& hm : t.heightmaps) {
      auto m = base(visualization_msgs::Marker::TRIANGLE_LIST);
      m.scale.x = m.scale.y = m.scale.z = 1.0;
      for (int i = 0; i + 1 < hm.heights.rows(); ++i)
        for (int j = 0; j + 1 < hm.heights.cols(); ++j) {
          auto v = [&](int a, int b) {
            return tf2::toMsg(Eigen::Vector3d(hm.origin.x() + a * hm.resolution, hm.origin.y() + b * hm.resolution, hm.heights(a, b)));
          };
          for (auto p : {v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j), v(i + 1, j + 1), v(i, j + 1)}) m.points.push_back(p);
        }
      arr.markers.push_back(m);
    }
    marker_pub_.publish(arr);
  }

  ros::CallbackQueue queue_;
  ros::NodeHandle nh_, pnh_;
  ros_params::NodeParams params_;
  hexapod_description::RobotDescription desc_;
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<SensorModel> sensors_;
  std::unique_ptr<DepthCamera> camera_;
  std::map<std::string, int> joint_index_;
  ros::Publisher clock_pub_, low_state_pub_, joint_pub_, contact_pub_, imu_pub_, odom_pub_, cloud_pub_, marker_pub_, rejected_pub_;
  ros::Subscriber cmd_sub_;
  ros::ServiceServer reset_srv_, terrain_srv_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  uint64_t clock_every_ = 1, joint_states_every_ = 1, odom_every_ = 1, imu_every_ = 1;
  double next_camera_time_ = 0.0;
  bool have_answer_ = false;
  uint64_t answered_tick_ = 0;
  uint64_t timeouts_ = 0;
  uint64_t bad_messages_ = 0;
};

}  // namespace hexapod_sim

PLUGINLIB_EXPORT_CLASS(hexapod_sim::BulletSimNodelet, nodelet::Nodelet)
