// rostest of bullet_sim in free-running real-time mode: every topic at its rate in sim time, the
// robot holding a standing command stays put, bad commands are rejected and counted, services work.
// bullet_sim.test runs it with the realistic sensor profile (measured /low_state, no TF from the truth),
// bullet_sim_ideal.test with the ideal profile and publish_ground_truth_tf.
#include "rostest_util.h"

#include <hexapod_msgs/FootContactArray.h>
#include <hexapod_msgs/JointCommand.h>
#include <hexapod_msgs/LowState.h>
#include <hexapod_msgs/LoadTerrain.h>
#include <hexapod_msgs/ResetRobot.h>

#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/UInt64.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <mutex>

namespace {

hexapod_description::RobotDescription desc;

struct Recorder {
  std::mutex mu;
  std::map<std::string, std::vector<double>> stamps;
  std::vector<std::pair<double, Eigen::Vector3d>> poses;
  std::atomic<double> clock{0.0};
  std::atomic<uint64_t> rejected{0};
  std::atomic<int> markers{0};
  std::atomic<int> last_cloud_points{0};
  std::atomic<int> malformed_low_states{0};
  std::atomic<int> unquantised_low_states{0};  ///< realistic profile: an angle off the 14-bit grid
  std::atomic<int> imu_with_orientation{0};    ///< messages whose orientation_covariance[0] != -1
  std::atomic<int> imu_without_orientation{0};  ///< messages whose orientation_covariance[0] == -1
  std::atomic<int> low_states{0};
  std::atomic<uint32_t> epoch{0};
  void add(const std::string& topic, const ros::Time& t) {
    std::lock_guard<std::mutex> l(mu);
    stamps[topic].push_back(t.toSec());
  }
  int count(const std::string& topic, double t0, double t1) {
    std::lock_guard<std::mutex> l(mu);
    int n = 0;
    for (double t : stamps[topic]) n += (t >= t0 && t < t1);
    return n;
  }
};
Recorder rec;

bool waitClock(double t, double wall_timeout) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(wall_timeout);
  while (ros::ok() && rec.clock < t) {
    if (ros::WallTime::now() > end) return false;
    ros::WallDuration(0.005).sleep();
  }
  return true;
}

}  // namespace

TEST(BulletSim, PublishesEveryTopicAtItsRate) {
  ASSERT_TRUE(waitClock(1.0, 60.0)) << "no /clock";
  const double t0 = rec.clock + 0.2, t1 = t0 + 3.0;
  ASSERT_TRUE(waitClock(t1 + 0.3, 60.0));
  const double T = t1 - t0;
  // the configured rates (config/sim.yaml); /low_state and /ground_truth/foot_contacts come every tick
  ros::NodeHandle sim("/bullet_sim");
  double clock_rate = 0, js_rate = 0, imu_rate = 0, odom_rate = 0, camera_rate = 0;
  ASSERT_TRUE(sim.getParam("rates/clock", clock_rate) && sim.getParam("rates/joint_states", js_rate) &&
              sim.getParam("rates/imu", imu_rate) && sim.getParam("rates/odom", odom_rate) &&
              sim.getParam("rates/camera", camera_rate));
  EXPECT_NEAR(rec.count("low_state", t0, t1) / T, 1000.0, 20.0);
  EXPECT_EQ(rec.malformed_low_states.load(), 0);
  EXPECT_NEAR(rec.count("foot_contacts", t0, t1) / T, 1000.0, 20.0);
  EXPECT_NEAR(rec.count("joint_states", t0, t1) / T, js_rate, 0.02 * js_rate);
  EXPECT_NEAR(rec.count("clock", t0, t1) / T, clock_rate, 0.03 * clock_rate);
  EXPECT_NEAR(rec.count("imu", t0, t1) / T, imu_rate, 0.02 * imu_rate);
  EXPECT_NEAR(rec.count("odom", t0, t1) / T, odom_rate, 0.025 * odom_rate);
  EXPECT_NEAR(rec.count("cloud", t0, t1) / T, camera_rate, 0.05 * camera_rate);
  EXPECT_GT(rec.last_cloud_points.load(), 1000);
  EXPECT_GT(rec.markers.load(), 0);  // latched terrain markers
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  std::string err;
  bool truth_tf = false;
  sim.param("publish_ground_truth_tf", truth_tf, false);
  if (truth_tf) {
    EXPECT_TRUE(buffer.canTransform("odom", "base_link", ros::Time(0), ros::Duration(5.0), &err)) << err;
  } else {  // odom -> base_link is the state estimator's: the simulator keeps the truth off TF
    EXPECT_FALSE(buffer.canTransform("odom", "base_link", ros::Time(0), ros::Duration(2.0), &err));
  }
}

TEST(BulletSim, LowStateCarriesWhatTheProfileMeasures) {
  ASSERT_TRUE(waitClock(0.5, 60.0));
  std::string profile;
  ASSERT_TRUE(ros::NodeHandle("/bullet_sim").getParam("sensors/profile", profile));
  ASSERT_GT(rec.low_states.load(), 100);
  if (profile == "realistic") {
    EXPECT_EQ(rec.unquantised_low_states.load(), 0);  // 14-bit encoder angles
    EXPECT_EQ(rec.imu_with_orientation.load(), 0);    // REP-145: no orientation
  } else {
    EXPECT_EQ(rec.imu_without_orientation.load(), 0);
  }
}

TEST(BulletSim, StandingCommandHoldsThePoseFor10s) {
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<hexapod_msgs::JointCommand>("/joint_command", 10);
  const auto cmd = hexapod_sim_test::standingCommand(desc);
  ros::WallTimer timer = nh.createWallTimer(ros::WallDuration(0.02), [&](const ros::WallTimerEvent&) { pub.publish(cmd); });
  const double start = rec.clock;
  ASSERT_TRUE(waitClock(start + 2.0, 60.0));  // settle on the standing command
  const double t0 = rec.clock;
  ASSERT_TRUE(waitClock(t0 + 10.0, 120.0));
  std::lock_guard<std::mutex> l(rec.mu);
  Eigen::Vector3d ref = Eigen::Vector3d::Constant(std::nan(""));
  double max_dev = 0;
  int n = 0;
  for (const auto& [t, p] : rec.poses) {
    if (t < t0) continue;
    if (std::isnan(ref.x())) ref = p;
    max_dev = std::max(max_dev, (p - ref).norm());
    ++n;
  }
  EXPECT_GT(n, 1900);  // 10 s at 200 Hz
  EXPECT_LT(max_dev, 0.01);
  EXPECT_NEAR(ref.z(), 0.25, 0.015);  // the nominal body height
}

TEST(BulletSim, BadCommandsAreRejectedAndCounted) {
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<hexapod_msgs::JointCommand>("/joint_command", 10);
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(5.0);
  while (pub.getNumSubscribers() == 0 && ros::WallTime::now() < end) ros::WallDuration(0.01).sleep();
  const uint64_t before = rec.rejected;
  auto nan = hexapod_sim_test::standingCommand(desc);
  nan.position[3] = std::nan("");
  auto big = hexapod_sim_test::standingCommand(desc);
  big.kp[7] = 1e9;
  auto unknown = hexapod_sim_test::standingCommand(desc);
  unknown.name[0] = "no_such_joint";
  auto short_cmd = hexapod_sim_test::standingCommand(desc);
  short_cmd.kd.pop_back();
  for (const auto& c : {nan, big, unknown, short_cmd}) {
    pub.publish(c);
    ros::WallDuration(0.05).sleep();
  }
  const ros::WallTime end2 = ros::WallTime::now() + ros::WallDuration(5.0);
  while (rec.rejected < before + 4 && ros::WallTime::now() < end2) ros::WallDuration(0.01).sleep();
  EXPECT_EQ(rec.rejected.load(), before + 4);
  // still standing, still finite
  const double t = rec.clock;
  ASSERT_TRUE(waitClock(t + 0.5, 30.0));
  std::lock_guard<std::mutex> l(rec.mu);
  EXPECT_NEAR(rec.poses.back().second.z(), 0.25, 0.015);
}

TEST(BulletSim, ServicesResetAndReportBadTerrain) {
  ros::NodeHandle nh;
  ASSERT_TRUE(ros::service::waitForService("/bullet_sim/load_terrain", 10000));
  hexapod_msgs::LoadTerrain lt;
  lt.request.path = "/nonexistent/terrain.yaml";
  ASSERT_TRUE(ros::service::call("/bullet_sim/load_terrain", lt));
  EXPECT_FALSE(lt.response.success);
  EXPECT_NE(lt.response.message.find("/nonexistent/terrain.yaml"), std::string::npos);
  hexapod_msgs::ResetRobot rr;
  rr.request.pose.position.x = 1.0;
  rr.request.pose.position.z = 0.3;
  rr.request.pose.orientation.w = 1.0;
  const uint32_t epoch0 = rec.epoch;
  ASSERT_TRUE(ros::service::call("/bullet_sim/reset_robot", rr));
  EXPECT_TRUE(rr.response.success) << rr.response.message;
  const double t = rec.clock;
  ASSERT_TRUE(waitClock(t + 1.0, 30.0));
  EXPECT_EQ(rec.epoch.load(), epoch0 + 1);  // a teleport starts a new epoch of /low_state
  {
    std::lock_guard<std::mutex> l(rec.mu);  // released before waiting on callbacks below
    EXPECT_NEAR(rec.poses.back().second.x(), 1.0, 0.02);
  }
  rr.request.joint_positions = {1.0, 2.0};  // wrong size
  ASSERT_TRUE(ros::service::call("/bullet_sim/reset_robot", rr));
  EXPECT_FALSE(rr.response.success);
  // a good terrain replaces the world and the latched markers (DELETEALL + ground + 7 strips)
  std::string dir;
  ASSERT_TRUE(ros::param::get("~terrain_dir", dir));
  lt.request.path = dir + "/strips.yaml";
  ASSERT_TRUE(ros::service::call("/bullet_sim/load_terrain", lt));
  EXPECT_TRUE(lt.response.success) << lt.response.message;
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(5.0);
  while (rec.markers != 9 && ros::WallTime::now() < end) ros::WallDuration(0.01).sleep();
  EXPECT_EQ(rec.markers.load(), 9);
  ASSERT_TRUE(waitClock(rec.clock + 0.2, 30.0));
  EXPECT_EQ(rec.epoch.load(), epoch0 + 2);  // so does a new terrain
}

int main(int argc, char** argv) {
  desc = hexapod_sim_test::initRostest(&argc, argv, "bullet_sim_rostest");
  ros::NodeHandle nh;
  const auto hints = ros::TransportHints().tcpNoDelay();
  std::vector<ros::Subscriber> subs;
  subs.push_back(nh.subscribe<rosgraph_msgs::Clock>("/clock", 5000, [](const rosgraph_msgs::Clock::ConstPtr& m) {
    rec.add("clock", m->clock);
    rec.clock = m->clock.toSec();
  }, ros::VoidConstPtr(), hints));
  subs.push_back(nh.subscribe<hexapod_msgs::LowState>("/low_state", 5000, [](const hexapod_msgs::LowState::ConstPtr& m) {
    rec.add("low_state", m->header.stamp);
    // one tick, whole: stamp = tick * dt, every joint, the IMU in base_link
    const bool ok = std::abs(m->header.stamp.toSec() - 1e-3 * static_cast<double>(m->tick)) < 1e-9 &&
                    static_cast<int>(m->joints.name.size()) == desc.numJoints() &&
                    m->joints.position.size() == m->joints.name.size() &&
                    m->joints.velocity.size() == m->joints.name.size() &&
                    m->joints.effort.size() == m->joints.name.size() && m->imu.header.frame_id == "base_link" &&
                    m->joints.header.stamp == m->header.stamp && m->imu.header.stamp == m->header.stamp;
    if (!ok) ++rec.malformed_low_states;
    ++rec.low_states;
    rec.epoch = m->epoch;
    if (m->imu.orientation_covariance[0] != -1.0) ++rec.imu_with_orientation;
    else ++rec.imu_without_orientation;
    const double step = 2 * M_PI / 16384.0;
    for (double q : m->joints.position)
      if (std::abs(q / step - std::round(q / step)) > 1e-6) {
        ++rec.unquantised_low_states;
        break;
      }
  }, ros::VoidConstPtr(), hints));
  subs.push_back(nh.subscribe<sensor_msgs::JointState>("/joint_states", 5000, [](const sensor_msgs::JointState::ConstPtr& m) {
    rec.add("joint_states", m->header.stamp);
  }, ros::VoidConstPtr(), hints));
  subs.push_back(nh.subscribe<hexapod_msgs::FootContactArray>(
      "/ground_truth/foot_contacts", 5000, [](const hexapod_msgs::FootContactArray::ConstPtr& m) { rec.add("foot_contacts", m->header.stamp); },
      ros::VoidConstPtr(), hints));
  subs.push_back(nh.subscribe<sensor_msgs::Imu>("/imu/data", 5000, [](const sensor_msgs::Imu::ConstPtr& m) {
    rec.add("imu", m->header.stamp);
  }, ros::VoidConstPtr(), hints));
  subs.push_back(nh.subscribe<nav_msgs::Odometry>("/ground_truth/odom", 5000, [](const nav_msgs::Odometry::ConstPtr& m) {
    rec.add("odom", m->header.stamp);
    std::lock_guard<std::mutex> l(rec.mu);
    const auto& p = m->pose.pose.position;
    rec.poses.emplace_back(m->header.stamp.toSec(), Eigen::Vector3d(p.x, p.y, p.z));
  }, ros::VoidConstPtr(), hints));
  subs.push_back(nh.subscribe<sensor_msgs::PointCloud2>("/camera/depth/points", 100, [](const sensor_msgs::PointCloud2::ConstPtr& m) {
    rec.add("cloud", m->header.stamp);
    rec.last_cloud_points = static_cast<int>(m->width * m->height);
  }, ros::VoidConstPtr(), hints));
  subs.push_back(nh.subscribe<visualization_msgs::MarkerArray>("/terrain_markers", 1, [](const visualization_msgs::MarkerArray::ConstPtr& m) {
    rec.markers = static_cast<int>(m->markers.size());
  }, ros::VoidConstPtr(), hints));
  subs.push_back(nh.subscribe<std_msgs::UInt64>("/bullet_sim/rejected_commands", 10, [](const std_msgs::UInt64::ConstPtr& m) {
    rec.rejected = m->data;
  }, ros::VoidConstPtr(), hints));
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  return rc;
}
