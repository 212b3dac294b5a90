// rostest: blind strips crossing on three seeds through the ROS stack (bullet_sim lockstep + nodelet), the
// simulator on its realistic sensor profile and the controller on its own estimate; /odometry (the estimate)
// must stay within 2 % of the distance walked of /ground_truth/odom on each run (the 1 % goal is a median over
// ten seeds, measured by the experiment and the bench).
#include <hexapod_msgs/LoadTerrain.h>

#include <geometry_msgs/Twist.h>
#include <hexapod_description/ros/rostest_main.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/package.h>
#include <ros/ros.h>

#include <Eigen/Core>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <vector>
#include <regex>
#include <sstream>

namespace {
std::mutex mtx;
nav_msgs::Odometry odom;
std::map<double, nav_msgs::Odometry> truth_by_stamp;  // the last second of truth, for pairing with estimates
nav_msgs::Odometry estimate;
bool have_estimate = false;

void onOdom(const nav_msgs::Odometry::ConstPtr& o) {
  std::lock_guard<std::mutex> l(mtx);
  odom = *o;
  const double t = o->header.stamp.toSec();
  truth_by_stamp[t] = *o;
  while (!truth_by_stamp.empty() && truth_by_stamp.begin()->first < t - 1.0) truth_by_stamp.erase(truth_by_stamp.begin());
}
void onEstimate(const nav_msgs::Odometry::ConstPtr& o) {
  std::lock_guard<std::mutex> l(mtx);
  estimate = *o;
  have_estimate = true;
}
nav_msgs::Odometry latest() {
  std::lock_guard<std::mutex> l(mtx);
  return odom;
}
/// Horizontal estimate - truth at the latest estimate's stamp (the truth within 3 ms of it); false if none.
bool estimateError(Eigen::Vector2d& err) {
  std::lock_guard<std::mutex> l(mtx);
  if (!have_estimate || truth_by_stamp.empty()) return false;
  const double t = estimate.header.stamp.toSec();
  auto it = truth_by_stamp.lower_bound(t);
  if (it == truth_by_stamp.end() || (it != truth_by_stamp.begin() && t - std::prev(it)->first < it->first - t)) --it;
  if (std::abs(it->first - t) > 0.003) return false;
  err = Eigen::Vector2d(estimate.pose.pose.position.x - it->second.pose.pose.position.x,
                        estimate.pose.pose.position.y - it->second.pose.pose.position.y);
  return true;
}
/// estimateError(), retried for up to 1 s of wall time.
bool waitEstimateError(Eigen::Vector2d& err) {
  for (int k = 0; k < 100; ++k) {
    if (estimateError(err)) return true;
    ros::WallDuration(0.01).sleep();
  }
  return false;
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
    Eigen::Vector2d err_start, err_end;
    ASSERT_TRUE(waitEstimateError(err_start)) << "no /odometry paired with /ground_truth/odom (seed " << seed << ")";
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
    const double walked = x - start.pose.pose.position.x;
    ASSERT_TRUE(waitEstimateError(err_end)) << "no /odometry paired with /ground_truth/odom (seed " << seed << ")";
    const double drift = (err_end - err_start).norm();  // the error the walk added
    std::printf("strips seed %d: x = %.3f m, fell = %d, estimator drift %.4f m over %.3f m\n", seed, x, fell, drift,
                walked);
    // The estimator's goal is 1 % of the distance as a median over ten seeds (experiment.py and
    // BENCH estimation.drift.strips measure it: 0.78 % blind). One blind run with 15-30 slips on strip edges
    // drifts by 0.1-1.4 % (the worst of the ten): each of these runs must stay within 2 %.
    EXPECT_LE(drift, 0.02 * walked) << "seed " << seed;
    EXPECT_FALSE(fell) << "seed " << seed;
    EXPECT_GE(x, 3.0) << "seed " << seed;
    crossed += !fell && x >= 3.0;
    std::remove(path.c_str());
  }
  EXPECT_EQ(crossed, 3);
}

int main(int argc, char** argv) {
  return hexapod_description::runRostest(argc, argv, "control_strips_rostest", 1, [] {
    ros::NodeHandle nh;
    auto subs = std::make_shared<std::vector<ros::Subscriber>>();
    subs->push_back(nh.subscribe("/ground_truth/odom", 1000, &onOdom));
    subs->push_back(nh.subscribe("/odometry", 1000, &onEstimate));
    return subs;
  });
}
