// The walk_experiment node against a scripted robot with known errors: this test plays the simulator and
// the estimator (a body that moves with /cmd_vel, its truth on /ground_truth/odom, an estimate with a
// fixed 2 cm / 1 cm / 0.5 degree error on /odometry, truth contacts with three ticks missing, flat maps 2 cm
// too high on /elevation_map) and checks the run's JSON: drift, yaw drift, map RMSE, dropped contacts.
#include <hexapod_description/ros/rostest_main.h>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include <geometry_msgs/Twist.h>
#include <hexapod_msgs/ElevationMap.h>
#include <hexapod_msgs/FootContactArray.h>
#include <hexapod_msgs/GaitState.h>
#include <nav_msgs/Odometry.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <mutex>
#include <string>

namespace {

nav_msgs::Odometry odometry(const ros::Time& stamp, double x, double y, double z, double yaw, double vx) {
  nav_msgs::Odometry m;
  m.header.stamp = stamp;
  m.header.frame_id = "odom";
  m.child_frame_id = "base_link";
  m.pose.pose.position.x = x;
  m.pose.pose.position.y = y;
  m.pose.pose.position.z = z;
  m.pose.pose.orientation.z = std::sin(yaw / 2);
  m.pose.pose.orientation.w = std::cos(yaw / 2);
  m.twist.twist.linear.x = vx * std::cos(yaw);  // the body moves along the truth's x: in base_link of the estimate
  m.twist.twist.linear.y = -vx * std::sin(yaw);
  return m;
}

}  // namespace

TEST(WalkExperiment, RecordsTheEstimatorAndMapErrors) {
  ros::NodeHandle nh, pnh("~");
  std::string output;
  ASSERT_TRUE(pnh.getParam("output", output));
  std::remove(output.c_str());

  std::mutex mu;
  double cmd_vx = 0;
  auto cmd_sub = nh.subscribe<geometry_msgs::Twist>("cmd_vel", 10, [&](const geometry_msgs::Twist::ConstPtr& t) {
    std::lock_guard<std::mutex> l(mu);
    cmd_vx = t->linear.x;
  });
  auto truth_pub = nh.advertise<nav_msgs::Odometry>("ground_truth/odom", 100);
  auto est_pub = nh.advertise<nav_msgs::Odometry>("odometry", 100);
  auto contacts_pub = nh.advertise<hexapod_msgs::FootContactArray>("ground_truth/foot_contacts", 100);
  auto gait_pub = nh.advertise<hexapod_msgs::GaitState>("gait_state", 10);
  auto map_pub = nh.advertise<hexapod_msgs::ElevationMap>("elevation_map", 10);

  // the estimate's error: +2 cm in x, +1 cm in y, +0.5 degree of yaw; height and velocity exact
  const double ex = 0.02, ey = 0.01, eyaw = 0.5 * M_PI / 180.0, z = 0.25;
  double x = 0;
  uint64_t tick = 0, gap_at = 0;
  ros::WallRate rate(1000.0);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (ros::ok() && ros::WallTime::now() < deadline) {
    if (std::ifstream(output).good()) {  // the node writes the file when the run ends (and then shuts down)
      ros::WallDuration(0.2).sleep();
      break;
    }
    const ros::Time now = ros::Time::now();
    double vx;
    {
      std::lock_guard<std::mutex> l(mu);
      vx = cmd_vx;
    }
    x += vx * 1e-3;
    ++tick;
    // three ticks "lost in transport", half a second after the node has connected
    if (gap_at == 0 && contacts_pub.getNumSubscribers() > 0) gap_at = tick + 500;
    if (gap_at == 0 || tick < gap_at || tick > gap_at + 2) {
      hexapod_msgs::FootContactArray c;
      c.header.stamp = now;
      c.header.frame_id = "odom";
      c.tick = tick;
      for (int i = 0; i < 6; ++i) {
        hexapod_msgs::FootContact f;
        f.foot = "leg" + std::to_string(i);
        f.in_contact = true;
        f.point.x = x + (i < 2 ? 0.3 : i < 4 ? 0.0 : -0.3);
        f.point.y = i % 2 ? 0.3 : -0.3;
        f.normal.z = 1;
        c.contacts.push_back(f);
      }
      contacts_pub.publish(c);
    }
    if (tick % 5 == 0) {
      truth_pub.publish(odometry(now, x, 0, z, 0, vx));
      est_pub.publish(odometry(now, x + ex, ey, z, eyaw, vx));
      hexapod_msgs::GaitState g;
      g.header.stamp = now;
      g.mode = hexapod_msgs::GaitState::MODE_STANDING;
      gait_pub.publish(g);
    }
    if (tick % 50 == 0) {  // a flat map 2 cm above the (flat, z = 0) terrain, on the estimate
      hexapod_msgs::ElevationMap m;
      m.header.stamp = now;
      m.header.frame_id = "odom";
      m.resolution = 0.02;
      m.rows = 100;
      m.cols = 50;
      m.origin.x = x + ex - 0.7;
      m.origin.y = ey - 0.5;
      m.robot.x = x + ex;
      m.robot.y = ey;
      m.robot.z = z;
      m.elevation.assign(m.rows * m.cols, 0.02f);
      m.edge.assign(m.rows * m.cols, 0.0f);
      map_pub.publish(m);
    }
    rate.sleep();
  }

  std::ifstream in(output);
  ASSERT_TRUE(in.good()) << "walk_experiment wrote no " << output;
  const nlohmann::json r = nlohmann::json::parse(in);
  std::remove(output.c_str());
  std::printf("%s\n", r.dump(2).c_str());
  EXPECT_EQ(r["result"], "completed");
  EXPECT_EQ(r["sensor_profile"], "ideal");
  EXPECT_GT(r["distance"].get<double>(), 0.29);
  EXPECT_NEAR(r["estimator_pos_drift_m"].get<double>(), std::hypot(ex, ey), 1e-6);
  EXPECT_NEAR(r["estimator_pos_drift_pct"].get<double>(), 100 * std::hypot(ex, ey) / r["distance"].get<double>(), 1e-6);
  EXPECT_NEAR(r["estimator_yaw_drift_deg"].get<double>(), 0.5, 1e-6);
  EXPECT_NEAR(r["estimator_rp_rms_deg"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(r["estimator_vel_rms"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(r["estimator_z_err_m"].get<double>(), 0.0, 1e-6);
  EXPECT_GT(r["estimator_samples"].get<int>(), 100);  // about 2 s of walking at 200 Hz
  EXPECT_EQ(r["estimator_unpaired"].get<int>(), 0);
  EXPECT_NEAR(r["map_rmse_m"].get<double>(), 0.02, 1e-6);
  EXPECT_GT(r["maps_compared"].get<int>(), 3);
  EXPECT_EQ(r["contact_msgs_dropped"].get<int>(), 3);
}

int main(int argc, char** argv) { return hexapod_description::runRostest(argc, argv, "walk_experiment_rostest", 2); }
