// rostest: TripodControllerNodelet + bullet_sim in lockstep. Ground truth from /ground_truth/odom and
// /ground_truth/foot_contacts (slips counted with hexapod_sim::WalkMetrics, the rules the experiment uses).
#include <hexapod_msgs/GaitState.h>
#include <hexapod_msgs/FootContactArray.h>
#include <hexapod_msgs/JointCommand.h>
#include <hexapod_sim/walk_metrics.h>

#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include <cmath>
#include <cstdio>
#include <mutex>
#include <set>
#include <utility>
#include <string>

namespace {

struct Monitor {
  std::mutex m;
  nav_msgs::Odometry odom;
  bool have_odom = false;
  uint8_t mode = 0;
  std::set<uint64_t> state_ticks, answered_ticks;
  hexapod_sim::WalkMetrics metrics{6, nullptr};
  bool recording = false;
  // standing window statistics
  bool stand_window = false;
  double z_min = 1e9, z_max = -1e9, rp_max = 0.0;

  void onOdom(const nav_msgs::Odometry::ConstPtr& o) {
    std::lock_guard<std::mutex> l(m);
    odom = *o;
    have_odom = true;
    if (stand_window) {
      z_min = std::min(z_min, o->pose.pose.position.z);
      z_max = std::max(z_max, o->pose.pose.position.z);
      const auto& q = o->pose.pose.orientation;
      const Eigen::Matrix3d r = Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix();
      rp_max = std::max({rp_max, std::abs(std::atan2(r(2, 1), r(2, 2))), std::abs(std::asin(-r(2, 0)))});
    }
  }
  void onContacts(const hexapod_msgs::FootContactArray::ConstPtr& c) {
    std::lock_guard<std::mutex> l(m);
    state_ticks.insert(c->tick);
    if (!have_odom) return;
    std::vector<bool> in(c->contacts.size());
    std::vector<double> slip(c->contacts.size());
    std::vector<Eigen::Vector3d> p(c->contacts.size());
    for (size_t i = 0; i < c->contacts.size(); ++i) {
      in[i] = c->contacts[i].in_contact;
      slip[i] = c->contacts[i].slip_speed;
      p[i] = Eigen::Vector3d(c->contacts[i].point.x, c->contacts[i].point.y, c->contacts[i].point.z);
    }
    const auto& q = odom.pose.pose.orientation;
    metrics.update(c->header.stamp.toSec(), in, slip, p,
                   Eigen::Vector3d(odom.pose.pose.position.x, odom.pose.pose.position.y, odom.pose.pose.position.z),
                   Eigen::Quaterniond(q.w, q.x, q.y, q.z), recording);
  }
  void onCommand(const hexapod_msgs::JointCommand::ConstPtr& c) {
    std::lock_guard<std::mutex> l(m);
    answered_ticks.insert(c->tick);
  }
  void onGait(const hexapod_msgs::GaitState::ConstPtr& g) {
    std::lock_guard<std::mutex> l(m);
    mode = g->mode;
  }
};

Monitor* mon = nullptr;
ros::Publisher* cmd_pub = nullptr;

double simNow() { return ros::Time::now().toSec(); }
bool waitUntil(double t_sim, double wall_timeout) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(wall_timeout);
  while (ros::ok() && simNow() < t_sim) {
    if (ros::WallTime::now() > end) return false;
    ros::WallDuration(0.005).sleep();
  }
  return true;
}
double yawOf(const nav_msgs::Odometry& o) {
  const auto& q = o.pose.pose.orientation;
  return std::atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
}
void sendCmd(double vx, double vy, double wz) {
  geometry_msgs::Twist t;
  t.linear.x = vx;
  t.linear.y = vy;
  t.angular.z = wz;
  cmd_pub->publish(t);
}

}  // namespace

TEST(ControlSim, StandsTenSeconds) {
  ASSERT_TRUE(waitUntil(3.0, 120.0)) << "sim time did not reach 3 s (is the simulator running?)";
  {
    std::lock_guard<std::mutex> l(mon->m);
    ASSERT_TRUE(mon->have_odom);
    mon->stand_window = true;
  }
  ASSERT_TRUE(waitUntil(13.0, 120.0));
  std::lock_guard<std::mutex> l(mon->m);
  mon->stand_window = false;
  EXPECT_EQ(mon->mode, 2u);  // MODE_STANDING
  EXPECT_GT(mon->z_min, 0.25 - 0.01);
  EXPECT_LT(mon->z_max, 0.25 + 0.01);
  EXPECT_LT(mon->rp_max, 1.0 * M_PI / 180);
  std::printf("stand: z in [%.4f, %.4f], max roll/pitch %.3f deg\n", mon->z_min, mon->z_max, mon->rp_max * 180 / M_PI);
}

TEST(ControlSim, WalksThreeMetresWithoutSlips) {
  nav_msgs::Odometry start;
  {
    std::lock_guard<std::mutex> l(mon->m);
    start = mon->odom;
    mon->recording = true;
  }
  const double t0 = simNow();
  const ros::WallTime w0 = ros::WallTime::now();
  double t_mid = -1, x_mid = 0;
  nav_msgs::Odometry now;
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(200.0);
  while (ros::ok() && ros::WallTime::now() < end) {
    sendCmd(0.2, 0.0, 0.0);
    ros::WallDuration(0.01).sleep();
    {
      std::lock_guard<std::mutex> l(mon->m);
      now = mon->odom;
    }
    const double t = simNow();
    if (t_mid < 0 && t > t0 + 2.0) {
      t_mid = t;
      x_mid = now.pose.pose.position.x;
    }
    if (now.pose.pose.position.x - start.pose.pose.position.x >= 3.0 || t > t0 + 25.0) break;
  }
  const double t1 = simNow();
  const double rtf = (t1 - t0) / (ros::WallTime::now() - w0).toSec();
  const double dx = now.pose.pose.position.x - start.pose.pose.position.x;
  EXPECT_GE(dx, 3.0);
  const double mean_speed = (now.pose.pose.position.x - x_mid) / (t1 - t_mid);
  EXPECT_NEAR(mean_speed, 0.2, 0.01);
  EXPECT_LT(std::abs(std::remainder(yawOf(now) - yawOf(start), 2 * M_PI)), 3.0 * M_PI / 180);
  // stop and settle
  const double ts = simNow();
  while (ros::ok() && simNow() < ts + 2.0) {
    sendCmd(0.0, 0.0, 0.0);
    ros::WallDuration(0.01).sleep();
  }
  std::lock_guard<std::mutex> l(mon->m);
  mon->recording = false;
  const auto tot = mon->metrics.totals();
  ROS_INFO("walk: dx %.3f m, mean speed %.4f m/s, yaw drift %.2f deg, slips %d, touchdowns %d, lockstep rtf %.2f", dx,
           mean_speed, std::remainder(yawOf(now) - yawOf(start), 2 * M_PI) * 180 / M_PI, tot.slips, tot.touchdowns, rtf);
  std::printf("walk: dx=%.3f mean_speed=%.4f yaw_drift_deg=%.2f slips=%d touchdowns=%d lockstep_rtf=%.2f\n", dx,
              mean_speed, std::remainder(yawOf(now) - yawOf(start), 2 * M_PI) * 180 / M_PI, tot.slips, tot.touchdowns,
              rtf);
  EXPECT_EQ(tot.slips, 0);
  EXPECT_GT(tot.touchdowns, 100);
  EXPECT_FALSE(tot.fell);
  EXPECT_EQ(mon->mode, 2u);  // stopped: standing again
}

namespace {
/// Commands (vx, vy, wz) for `seconds` of sim time, then zero for 1.5 s; returns start and end odometry.
std::pair<nav_msgs::Odometry, nav_msgs::Odometry> drive(double vx, double vy, double wz, double seconds) {
  nav_msgs::Odometry a, b;
  {
    std::lock_guard<std::mutex> l(mon->m);
    a = mon->odom;
    mon->recording = true;
  }
  const double t0 = simNow();
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(120.0);
  while (ros::ok() && simNow() < t0 + seconds && ros::WallTime::now() < end) {
    sendCmd(vx, vy, wz);
    ros::WallDuration(0.01).sleep();
  }
  const double t1 = simNow();
  while (ros::ok() && simNow() < t1 + 1.5 && ros::WallTime::now() < end) {
    sendCmd(0.0, 0.0, 0.0);
    ros::WallDuration(0.01).sleep();
  }
  std::lock_guard<std::mutex> l(mon->m);
  mon->recording = false;
  b = mon->odom;
  return {a, b};
}
}  // namespace

TEST(ControlSim, TurnsNinetyDegreesInPlace) {
  const int slips_before = [] {
    std::lock_guard<std::mutex> l(mon->m);
    return mon->metrics.totals().slips;
  }();
  const auto [a, b] = drive(0.0, 0.0, 0.5, M_PI / 2 / 0.5);
  const double yaw = std::remainder(yawOf(b) - yawOf(a), 2 * M_PI);
  const double moved = std::hypot(b.pose.pose.position.x - a.pose.pose.position.x,
                                  b.pose.pose.position.y - a.pose.pose.position.y);
  std::printf("turn: %.2f deg, moved %.3f m\n", yaw * 180 / M_PI, moved);
  EXPECT_NEAR(yaw, M_PI / 2, 5.0 * M_PI / 180);
  EXPECT_LT(moved, 0.1);
  std::lock_guard<std::mutex> l(mon->m);
  EXPECT_EQ(mon->metrics.totals().slips, slips_before);
  EXPECT_FALSE(mon->metrics.totals().fell);
}

TEST(ControlSim, WalksSideways) {
  const auto [a, b] = drive(0.0, 0.1, 0.0, 8.0);
  // sideways in the body frame; the body now faces +y after the turn, so "left" is -x in odom
  const double yaw0 = yawOf(a);
  const double dx = b.pose.pose.position.x - a.pose.pose.position.x, dy = b.pose.pose.position.y - a.pose.pose.position.y;
  const double left = -std::sin(yaw0) * dx + std::cos(yaw0) * dy, fwd = std::cos(yaw0) * dx + std::sin(yaw0) * dy;
  std::printf("side: %.3f m left, %.3f m forward, yaw drift %.2f deg\n", left, fwd,
              std::remainder(yawOf(b) - yaw0, 2 * M_PI) * 180 / M_PI);
  EXPECT_NEAR(left, 0.8, 0.08);  // 8 s at 0.1 m/s (the ramp-up lag is recovered by the ramp-down)
  EXPECT_LT(std::abs(fwd), 0.05);
  EXPECT_LT(std::abs(std::remainder(yawOf(b) - yaw0, 2 * M_PI)), 3.0 * M_PI / 180);
  std::lock_guard<std::mutex> l(mon->m);
  EXPECT_FALSE(mon->metrics.totals().fell);
}

TEST(ControlSim, EveryTickAnsweredInLockstep) {
  std::lock_guard<std::mutex> l(mon->m);
  ASSERT_GT(mon->state_ticks.size(), 10000u);
  ASSERT_GT(mon->answered_ticks.size(), 10000u);
  // The answers form one gap-free run of ticks: in lockstep the simulator advances only on the answer of its
  // current tick, so a skipped tick would show as a gap (and a 1 s lockstep timeout in the simulator). The
  // first 200 ticks are excluded: the controller's topics connect one by one. (Compared with the command
  // stream only: under load this test's own subscriber may drop some /ground_truth/foot_contacts messages.)
  const uint64_t first = *mon->answered_ticks.begin() + 200, last = *mon->answered_ticks.rbegin();
  size_t missing = 0;
  std::string which;
  for (uint64_t t = first; t <= last; ++t)
    if (mon->answered_ticks.count(t) == 0) {
      if (++missing <= 20) which += " " + std::to_string(t);
    }
  EXPECT_EQ(missing, 0u) << "unanswered ticks:" << which;
  // and the answers follow the published ticks (none from the future)
  EXPECT_LE(last, *mon->state_ticks.rbegin() + 1);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "control_sim_rostest");
  ros::NodeHandle nh;
  Monitor m;
  mon = &m;
  ros::Publisher p = nh.advertise<geometry_msgs::Twist>("/cmd_vel", 10);
  cmd_pub = &p;
  auto s1 = nh.subscribe("/ground_truth/odom", 100, &Monitor::onOdom, &m);
  auto s2 = nh.subscribe("/ground_truth/foot_contacts", 10000, &Monitor::onContacts, &m, ros::TransportHints().tcpNoDelay());
  auto s3 = nh.subscribe("/joint_command", 10000, &Monitor::onCommand, &m, ros::TransportHints().tcpNoDelay());
  auto s4 = nh.subscribe("/gait_state", 100, &Monitor::onGait, &m);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  return rc;
}
