// rostest: blind strips crossing on three seeds through the ROS stack (bullet_sim lockstep + nodelet).
#include <hexapod_msgs/LoadTerrain.h>

#include <geometry_msgs/Twist.h>
#include <hexapod_description/ros/rostest_main.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/package.h>
#include <ros/ros.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <regex>
#include <sstream>

namespace {
std::mutex mtx;
nav_msgs::Odometry odom;
bool have_odom = false;

void onOdom(const nav_msgs::Odometry::ConstPtr& o) {
  std::lock_guard<std::mutex> l(mtx);
  odom = *o;
  have_odom = true;
}
nav_msgs::Odometry latest() {
  std::lock_guard<std::mutex> l(mtx);
  return odom;
}
bool waitSim(double t, double wall) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(wall);
  while (ros::ok() && ros::Time::now().toSec() < t)
    if (ros::WallTime::now() > end) return false;
    else ros::WallDuration(0.005).sleep();
  return true;
}
}  // namespace

TEST(ControlStrips, CrossesBlindOnThreeSeeds) {
  ros::NodeHandle nh;
  ros::Publisher cmd = nh.advertise<geometry_msgs::Twist>("/cmd_vel", 10);
  ros::ServiceClient load = nh.serviceClient<hexapod_msgs::LoadTerrain>("/bullet_sim/load_terrain");
  ASSERT_TRUE(load.waitForExistence(ros::Duration(60.0)));
  std::ifstream in(ros::package::getPath("hexapod_sim") + "/config/terrains/strips.yaml");
  ASSERT_TRUE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  int crossed = 0;
  for (int seed : {1, 2, 3}) {
    const std::string path = "/tmp/hexapod_control_strips_seed" + std::to_string(seed) + "_" +
                             std::to_string(getpid()) + ".yaml";
    std::ofstream(path) << std::regex_replace(ss.str(), std::regex("seed:\\s*[0-9]+"), "seed: " + std::to_string(seed));
    hexapod_msgs::LoadTerrain srv;
    srv.request.path = path;
    ASSERT_TRUE(load.call(srv)) << "seed " << seed;
    ASSERT_TRUE(srv.response.success) << srv.response.message;
    const double t0 = ros::Time::now().toSec();
    ASSERT_TRUE(waitSim(t0 + 3.0, 60.0));  // stand up after the respawn
    const nav_msgs::Odometry start = latest();
    bool fell = false;
    double x = start.pose.pose.position.x;
    geometry_msgs::Twist v;
    v.linear.x = 0.15;
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(120.0);
    while (ros::ok() && ros::WallTime::now() < end && ros::Time::now().toSec() < t0 + 3.0 + 30.0) {
      cmd.publish(v);
      ros::WallDuration(0.01).sleep();
      const nav_msgs::Odometry o = latest();
      x = o.pose.pose.position.x;
      const auto& q = o.pose.pose.orientation;
      const double up_z = 1.0 - 2.0 * (q.x * q.x + q.y * q.y);  // R(2,2)
      if (o.pose.pose.position.z < 0.12 || up_z < std::cos(0.6)) fell = true;
      if (fell || x >= 3.0) break;
    }
    geometry_msgs::Twist zero;
    const double ts = ros::Time::now().toSec();
    while (ros::ok() && ros::Time::now().toSec() < ts + 1.0) {
      cmd.publish(zero);
      ros::WallDuration(0.01).sleep();
    }
    std::printf("strips seed %d: x = %.3f m, fell = %d\n", seed, x, fell);
    EXPECT_FALSE(fell) << "seed " << seed;
    EXPECT_GE(x, 3.0) << "seed " << seed;
    crossed += !fell && x >= 3.0;
    std::remove(path.c_str());
  }
  EXPECT_EQ(crossed, 3);
}

int main(int argc, char** argv) {
  return hexapod_description::runRostest(argc, argv, "control_strips_rostest", 1, [] {
    return std::make_shared<ros::Subscriber>(ros::NodeHandle().subscribe("/ground_truth/odom", 100, &onOdom));
  });
}
