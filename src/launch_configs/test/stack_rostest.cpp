// Full-stack rostest: simulator + controller (+ perception + planner unless ~blind) come up, the robot
// stands, walks forward on command, and — with the planner on — every lift-off gets a plan, the
// perception publishes maps, and the robot does not fall. Judged on the simulator's ground truth. The robot
// walks on its estimate: /odometry and TF odom -> base_link come from the controller's estimator, and at
// the end of the walk both agree with each other and stay within the drift bound of the truth.
#include <hexapod_description/ros/rostest_main.h>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include <geometry_msgs/Twist.h>
#include <hexapod_msgs/GaitState.h>
#include <hexapod_msgs/ElevationMap.h>
#include <hexapod_msgs/FootholdPlan.h>
#include <hexapod_msgs/FootholdRequest.h>
#include <nav_msgs/Odometry.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <map>
#include <mutex>

namespace {

struct Recorder {
  std::mutex mu;
  nav_msgs::Odometry::ConstPtr odom;
  std::map<uint64_t, nav_msgs::Odometry::ConstPtr> estimates;  // by stamp [ns], the last few seconds
  hexapod_msgs::GaitState::ConstPtr gait;
  int maps = 0, requests = 0, plans = 0, plans_ok = 0;
  double min_height = 1e9, max_tilt = 0;
  void onOdom(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu);
    odom = m;
    const auto& q = m->pose.pose.orientation;
    // tilt of the body z axis from vertical
    const double zz = 1 - 2 * (q.x * q.x + q.y * q.y);
    max_tilt = std::max(max_tilt, std::acos(std::max(-1.0, std::min(1.0, zz))));
    min_height = std::min(min_height, m->pose.pose.position.z);
  }
  void onEstimate(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu);
    estimates[m->header.stamp.toNSec()] = m;
    while (estimates.size() > 2000) estimates.erase(estimates.begin());
  }
  void onGait(const hexapod_msgs::GaitState::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu);
    gait = m;
  }
};

double simNow(Recorder& r) {
  std::lock_guard<std::mutex> l(r.mu);
  return r.odom ? r.odom->header.stamp.toSec() : -1;
}

// Waits (wall clock bounded) until pred() holds.
template <typename P>
bool waitFor(P pred, double wall_seconds) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(wall_seconds);
  while (ros::WallTime::now() < end) {
    if (pred()) return true;
    ros::WallDuration(0.01).sleep();
  }
  return pred();
}

}  // namespace

TEST(Stack, StandsAndWalks) {
  ros::NodeHandle nh, pnh("~");
  bool blind = true;
  double speed = 0.15, walk_time = 8.0, min_distance_ratio = 0.8, min_height = 0.12;
  pnh.param("blind", blind, blind);
  pnh.param("speed", speed, speed);
  pnh.param("walk_time", walk_time, walk_time);
  pnh.param("min_distance_ratio", min_distance_ratio, min_distance_ratio);
  pnh.param("min_height", min_height, min_height);
  // the estimate at the end of the walk against the truth of the same stamp (issue 10: <= 1 % of the
  // distance, 4.5 cm over the course; yaw <= 1 degree)
  bool check_estimate = true;
  double max_estimate_error = 0.045, max_estimate_yaw_deg = 1.0;
  pnh.param("check_estimate", check_estimate, check_estimate);
  pnh.param("max_estimate_error", max_estimate_error, max_estimate_error);
  pnh.param("max_estimate_yaw_deg", max_estimate_yaw_deg, max_estimate_yaw_deg);
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener(tf_buffer);

  Recorder rec;
  auto hints = ros::TransportHints().tcpNoDelay();
  auto s1 = nh.subscribe("ground_truth/odom", 10, &Recorder::onOdom, &rec, hints);
  auto s2 = nh.subscribe("gait_state", 10, &Recorder::onGait, &rec);
  auto s6 = nh.subscribe("odometry", 2000, &Recorder::onEstimate, &rec, hints);
  auto s3 = nh.subscribe<hexapod_msgs::ElevationMap>("elevation_map", 2, [&](const auto&) { ++rec.maps; });
  auto s4 = nh.subscribe<hexapod_msgs::FootholdRequest>("foothold_request", 10, [&](const auto&) { ++rec.requests; });
  auto s5 = nh.subscribe<hexapod_msgs::FootholdPlan>("foothold_plan", 10, [&](const hexapod_msgs::FootholdPlan::ConstPtr& p) {
    ++rec.plans;
    if (p->status == hexapod_msgs::FootholdPlan::STATUS_OK || p->status == hexapod_msgs::FootholdPlan::STATUS_MAX_ITERATIONS) ++rec.plans_ok;
  });
  ros::Publisher cmd = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);

  ASSERT_TRUE(waitFor([&] { return simNow(rec) > 0; }, 60)) << "no /ground_truth/odom from the simulator";
  ASSERT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> l(rec.mu);
    return rec.gait && rec.gait->mode == hexapod_msgs::GaitState::MODE_STANDING;
  }, 120)) << "the controller never reported MODE_STANDING";
  // stand a second
  const double t_stand = simNow(rec);
  ASSERT_TRUE(waitFor([&] { return simNow(rec) > t_stand + 1.0; }, 60));
  double x0, y0;
  {
    std::lock_guard<std::mutex> l(rec.mu);
    x0 = rec.odom->pose.pose.position.x;
    y0 = rec.odom->pose.pose.position.y;
    EXPECT_GT(rec.odom->pose.pose.position.z, 0.18) << "standing body height";
  }
  geometry_msgs::Twist t;
  t.linear.x = speed;
  const double t0 = simNow(rec);
  ASSERT_TRUE(waitFor([&] {
    cmd.publish(t);
    return simNow(rec) > t0 + walk_time;
  }, 600)) << "sim time did not advance while walking";
  cmd.publish(geometry_msgs::Twist());
  std::lock_guard<std::mutex> l(rec.mu);
  const double dx = rec.odom->pose.pose.position.x - x0, dy = rec.odom->pose.pose.position.y - y0;
  EXPECT_GT(dx, min_distance_ratio * speed * walk_time) << "walked " << dx << " m in " << walk_time << " s";
  EXPECT_LT(std::abs(dy), 0.15 * std::max(dx, 0.1)) << "lateral drift";
  EXPECT_GT(rec.min_height, min_height) << "the body came down: fall";
  EXPECT_LT(rec.max_tilt, 0.35) << "the body tilted by " << rec.max_tilt << " rad";
  EXPECT_NE(rec.gait->mode, hexapod_msgs::GaitState::MODE_DAMPING) << "the controller went into its safe damping mode";
  if (!blind) {
    EXPECT_GT(rec.maps, 10) << "perception published too few elevation maps";
    EXPECT_GT(rec.requests, 5) << "the controller sent too few foothold requests";
    EXPECT_GE(rec.plans, rec.requests - 1) << "the planner did not answer every request";
    EXPECT_GE(rec.plans_ok, 0.8 * rec.plans) << "too few plans with an OK status";
    EXPECT_GT(rec.gait->planned_steps, 0u) << "the controller never used a plan";
  }
  if (check_estimate) {
    EXPECT_FALSE(rec.estimates.empty()) << "no /odometry from the state estimator";
  }
  if (check_estimate && !rec.estimates.empty()) {
    // the estimate nearest the truth's last stamp (both at 200 Hz on the same ticks)
    const uint64_t t_true = rec.odom->header.stamp.toNSec();
    auto it = rec.estimates.lower_bound(t_true);
    if (it == rec.estimates.end() || (it != rec.estimates.begin() && t_true - std::prev(it)->first < it->first - t_true))
      it = std::prev(it);
    const nav_msgs::Odometry& est = *it->second;
    EXPECT_LE(std::abs(double(it->first) - double(t_true)) * 1e-9, 0.005) << "no estimate near the truth's stamp";
    EXPECT_EQ(est.header.frame_id, "odom");
    EXPECT_EQ(est.child_frame_id, "base_link");
    const auto& pe = est.pose.pose.position;
    const auto& pt = rec.odom->pose.pose.position;
    EXPECT_LT(std::hypot(pe.x - pt.x, pe.y - pt.y), max_estimate_error) << "the estimate drifted horizontally";
    EXPECT_LT(std::abs(pe.z - pt.z), 0.02) << "the estimate's height error";
    const auto yaw = [](const geometry_msgs::Quaternion& q) {
      return std::atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
    };
    const double dyaw = std::remainder(yaw(est.pose.pose.orientation) - yaw(rec.odom->pose.pose.orientation), 2 * M_PI);
    EXPECT_LT(std::abs(dyaw) * 180 / M_PI, max_estimate_yaw_deg) << "the estimate's yaw drift";
    // a real covariance: positive position and yaw variances
    EXPECT_GT(est.pose.covariance[0], 0.0);
    EXPECT_GT(est.pose.covariance[7], 0.0);
    EXPECT_GT(est.pose.covariance[35], 0.0);
    // TF odom -> base_link is the estimate (not the truth): at the estimate's stamp it is the same pose
    try {
      const auto tf = tf_buffer.lookupTransform("odom", "base_link", est.header.stamp, ros::Duration(0));
      EXPECT_NEAR(tf.transform.translation.x, pe.x, 1e-3) << "TF odom -> base_link is not /odometry";
      EXPECT_NEAR(tf.transform.translation.y, pe.y, 1e-3) << "TF odom -> base_link is not /odometry";
      EXPECT_NEAR(tf.transform.translation.z, pe.z, 1e-3) << "TF odom -> base_link is not /odometry";
    } catch (const tf2::TransformException& ex) {
      ADD_FAILURE() << "no TF odom -> base_link at the estimate's stamp: " << ex.what();
    }
  }
}

int main(int argc, char** argv) { return hexapod_description::runRostest(argc, argv, "stack_rostest", 2); }
