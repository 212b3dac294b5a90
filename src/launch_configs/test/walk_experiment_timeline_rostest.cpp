// The walk_experiment node decides the end of the walk and every metric sample on the simulated timeline.
// This test plays a robot that runs far faster than real time on stamps of its own (1 ms ticks, 20 ticks
// per wall millisecond, no /clock), obeys /cmd_vel a second of sim time late (as a robot does when the
// recorder lags its queues), steps in a tripod pattern (touchdowns at known stamps) with scripted slips of
// one foot, and walks on past the end of the walk. From its own record of what it published it computes
// the walk's start (the first truth sample `stand_time` after the first), its end (the first truth sample
// `distance` from the start) and the touchdowns and slips between them, and checks the node's JSON against
// them: the distance of that truth sample (within one odometry sample of the request), exactly those
// touchdowns, those slips, and no lost contact messages, although the robot's overrun past the end holds
// further touchdowns and slips.
#include <hexapod_description/ros/rostest_main.h>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include <geometry_msgs/Twist.h>
#include <hexapod_msgs/FootContactArray.h>
#include <hexapod_msgs/GaitState.h>
#include <nav_msgs/Odometry.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

namespace {

nav_msgs::Odometry odometry(const ros::Time& stamp, double x, double vx) {
  nav_msgs::Odometry m;
  m.header.stamp = stamp;
  m.header.frame_id = "odom";
  m.child_frame_id = "base_link";
  m.pose.pose.position.x = x;
  m.pose.pose.position.z = 0.25;
  m.pose.pose.orientation.w = 1.0;
  m.twist.twist.linear.x = vx;
  return m;
}

constexpr int kPeriod = 600;               // [ticks] one tripod cycle
constexpr int kSwing = 250;                // [ticks] a group's swing
constexpr double kSlipSpeed = 0.45;        // [m/s] foot 0's sliding in a slipping stance
constexpr int kSlide = 150;                // [ticks] of sliding from its touchdown on
constexpr double kSlipCrossing = 0.0745;   // [s] after touchdown: 30 ms settling + 0.02 m / 0.45 m/s
constexpr double kAmbiguity = 0.003;       // [s] a crossing this near the walk's end may fall on either side

// Leg i swings during its group's window: group A {0, 2, 4} at ticks [0, 250) of a cycle, B at [300, 550).
bool swinging(int leg, uint64_t k) {
  const int phase = static_cast<int>(k % kPeriod);
  return leg % 2 == 0 ? phase < kSwing : phase >= kPeriod / 2 && phase < kPeriod / 2 + kSwing;
}

}  // namespace

TEST(WalkExperimentTimeline, EndsTheWalkAndCountsOnStamps) {
  ros::NodeHandle nh, pnh("~");
  std::string output;
  ASSERT_TRUE(pnh.getParam("output", output));
  const double distance = pnh.param("distance", 1.5), stand_time = pnh.param("stand_time", 0.5025);
  const int ticks_per_ms = pnh.param("ticks_per_ms", 20);
  const double cmd_delay = pnh.param("cmd_delay", 1.0), stop_time = pnh.param("stop_time", 1.5);
  std::remove(output.c_str());

  std::mutex mu;
  double cmd_vx = 0;
  auto cmd_sub = nh.subscribe<geometry_msgs::Twist>("cmd_vel", 100, [&](const geometry_msgs::Twist::ConstPtr& t) {
    std::lock_guard<std::mutex> l(mu);
    cmd_vx = t->linear.x;
  });
  // queues large enough that nothing is dropped on this side, however far behind the node reads
  auto truth_pub = nh.advertise<nav_msgs::Odometry>("ground_truth/odom", 100000);
  auto est_pub = nh.advertise<nav_msgs::Odometry>("odometry", 100000);
  auto contacts_pub = nh.advertise<hexapod_msgs::FootContactArray>("ground_truth/foot_contacts", 100000);
  auto gait_pub = nh.advertise<hexapod_msgs::GaitState>("gait_state", 100000);
  const ros::WallTime connect_deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  while (ros::ok() && ros::WallTime::now() < connect_deadline &&
         (truth_pub.getNumSubscribers() == 0 || est_pub.getNumSubscribers() == 0 ||
          contacts_pub.getNumSubscribers() == 0 || gait_pub.getNumSubscribers() == 0 || cmd_sub.getNumPublishers() == 0))
    ros::WallDuration(0.01).sleep();
  ASSERT_GT(contacts_pub.getNumSubscribers(), 0u) << "walk_experiment did not connect";
  ros::WallDuration(0.5).sleep();  // the connections' headers exchanged both ways

  struct Sample {
    double t, x;
  };
  std::vector<Sample> odom;            // every truth sample published
  std::vector<double> touchdowns;      // stamps of every touchdown (any foot)
  std::vector<double> slip_crossings;  // stamps at which a slipping stance of foot 0 passes 2 cm of sliding
  std::deque<std::pair<double, double>> cmd_history;  // (stamp, commanded vx) as the robot received it
  double x = 0, vx = 0;
  bool was_in_contact[6] = {false, false, false, false, false, false};
  int foot0_touchdowns = 0;
  uint64_t k = 0;
  ros::WallRate rate(1000.0);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(90.0);
  bool written = false;
  while (ros::ok() && ros::WallTime::now() < deadline && k < 120000) {
    if (std::ifstream(output).good()) {  // the node writes the file when the run ends (and then shuts down)
      written = true;
      break;
    }
    for (int n = 0; n < ticks_per_ms; ++n, ++k) {
      ros::Time stamp;
      stamp.fromNSec(1000000000000ull + k * 1000000ull);  // t = 1000 s + k ms
      const double t = stamp.toSec();
      {
        std::lock_guard<std::mutex> l(mu);
        cmd_history.emplace_back(t, cmd_vx);
      }
      while (cmd_history.size() > 1 && cmd_history[1].first <= t - cmd_delay) cmd_history.pop_front();
      vx = cmd_history.front().first <= t - cmd_delay ? cmd_history.front().second : 0.0;
      x += vx * 1e-3;

      hexapod_msgs::FootContactArray c;
      c.header.stamp = stamp;
      c.header.frame_id = "odom";
      c.tick = k + 1;
      for (int i = 0; i < 6; ++i) {
        hexapod_msgs::FootContact f;
        f.foot = "leg" + std::to_string(i);
        f.in_contact = !swinging(i, k);
        if (f.in_contact && !was_in_contact[i]) {
          touchdowns.push_back(t);
          if (i == 0 && foot0_touchdowns++ % 2 == 1) slip_crossings.push_back(t + kSlipCrossing);
        }
        was_in_contact[i] = f.in_contact;
        // foot 0 slides in every second stance, for kSlide ticks after its touchdown
        const uint64_t since_touchdown = (k % kPeriod) - kSwing;
        if (i == 0 && f.in_contact && foot0_touchdowns % 2 == 0 && foot0_touchdowns > 0 && since_touchdown < kSlide)
          f.slip_speed = kSlipSpeed;
        f.point.x = x + (i < 2 ? 0.3 : i < 4 ? 0.0 : -0.3);
        f.point.y = i % 2 ? 0.3 : -0.3;
        f.normal.z = 1;
        c.contacts.push_back(f);
      }
      contacts_pub.publish(c);
      if (k % 5 == 0) {
        truth_pub.publish(odometry(stamp, x, vx));
        est_pub.publish(odometry(stamp, x, vx));
        odom.push_back({t, x});
        hexapod_msgs::GaitState g;
        g.header.stamp = stamp;
        g.mode = hexapod_msgs::GaitState::MODE_STANDING;
        gait_pub.publish(g);
      }
    }
    rate.sleep();
  }
  ASSERT_TRUE(written) << "walk_experiment wrote no " << output;
  ros::WallDuration(0.2).sleep();
  std::ifstream in(output);
  const nlohmann::json r = nlohmann::json::parse(in);
  std::remove(output.c_str());
  std::printf("%s\n", r.dump(2).c_str());

  // The walk as the stamps define it.
  ASSERT_FALSE(odom.empty());
  const double start = odom.front().t;
  size_t s = 0;
  while (s < odom.size() && !(odom[s].t - start >= stand_time)) ++s;
  ASSERT_LT(s, odom.size());
  const double walk_start = odom[s].t, x0 = odom[s].x;
  size_t e = s;
  while (e < odom.size() && !(std::hypot(odom[e].x - x0, 0.0) >= distance)) ++e;
  ASSERT_LT(e, odom.size()) << "the script never walked the distance";
  const double walk_end = odom[e].t, walked = odom[e].x - x0;
  int expected_touchdowns = 0, touchdowns_after = 0;
  for (double t : touchdowns) {
    if (t >= walk_start && t <= walk_end) ++expected_touchdowns;
    if (t > walk_end) ++touchdowns_after;
  }
  int slips_lo = 0, slips_hi = 0, slips_after = 0;
  for (double t : slip_crossings) {
    if (t >= walk_start + kAmbiguity && t <= walk_end - kAmbiguity) ++slips_lo;
    if (t >= walk_start - kAmbiguity && t <= walk_end + kAmbiguity) ++slips_hi;
    if (t > walk_end + kAmbiguity) ++slips_after;
  }
  std::printf("walk %.3f..%.3f s, %.4f m; the robot walked on to %.3f m; touchdowns %d in the walk, %d after; "
              "slips %d..%d in the walk, %d after\n",
              walk_start, walk_end, walked, x - x0, expected_touchdowns, touchdowns_after, slips_lo, slips_hi, slips_after);
  // the script really lagged: the robot went on walking, and stepped and slipped, past the walk's end
  ASSERT_GT(x - x0, distance + 0.5 * std::min(cmd_delay, stop_time) * 0.15);
  ASSERT_GT(touchdowns_after, 0);
  ASSERT_GT(slips_after, 0);

  EXPECT_EQ(r["result"], "completed");
  EXPECT_NEAR(r["distance"].get<double>(), walked, 1e-9);
  EXPECT_GE(r["distance"].get<double>(), distance);
  EXPECT_LE(r["distance"].get<double>(), distance + 5 * 0.15e-3 + 1e-9);  // one odometry sample at 0.15 m/s
  EXPECT_NEAR(r["walk_time"].get<double>(), walk_end - walk_start, 1e-6);
  EXPECT_EQ(r["touchdowns"].get<int>(), expected_touchdowns);
  EXPECT_GE(r["slips"].get<int>(), slips_lo);
  EXPECT_LE(r["slips"].get<int>(), slips_hi);
  EXPECT_EQ(r["edge_touchdowns"].get<int>(), 0);
  EXPECT_EQ(r["contact_msgs_dropped"].get<int>(), 0);
  EXPECT_EQ(r["estimator_unpaired"].get<int>(), 0);
  EXPECT_NEAR(r["estimator_pos_drift_m"].get<double>(), 0.0, 1e-9);
}

int main(int argc, char** argv) { return hexapod_description::runRostest(argc, argv, "walk_experiment_timeline_rostest", 2); }
