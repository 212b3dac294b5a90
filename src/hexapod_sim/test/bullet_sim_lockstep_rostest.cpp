// rostest of bullet_sim in lockstep mode: the simulator advances exactly one tick per JointCommand
// answering the last tick, waits while none arrives, and falls back to holding after the timeout.
#include "rostest_util.h"

#include <hexapod_msgs/JointCommand.h>
#include <hexapod_msgs/LowState.h>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>

namespace {

hexapod_description::RobotDescription desc;
std::mutex mu;
std::condition_variable cv;
std::deque<uint64_t> ticks;  // /low_state ticks in arrival order
double last_clock = -1;

/// Waits for the next tick message; returns false on timeout.
bool nextTick(uint64_t* tick, double timeout) {
  std::unique_lock<std::mutex> l(mu);
  if (!cv.wait_for(l, std::chrono::duration<double>(timeout), [] { return !ticks.empty(); })) return false;
  *tick = ticks.front();
  ticks.pop_front();
  return true;
}
size_t pending() {
  std::lock_guard<std::mutex> l(mu);
  return ticks.size();
}

/// A /joint_command publisher connected to the simulator, answering tick `k` with the standing command.
struct LockstepClient {
  ros::Publisher pub;
  uint64_t k = 0;        ///< newest tick received
  uint64_t first = 0;    ///< k when connected
  ros::WallTime t0;      ///< wall time when connected
  hexapod_msgs::JointCommand cmd;
  void answer(uint64_t tick) {
    cmd.tick = tick;
    pub.publish(cmd);
  }
};

/// Connects `c` to the simulator and sets its newest tick, after draining whatever the start-up timeouts
/// produced.
testing::AssertionResult connectToSim(LockstepClient* c) {
  ros::NodeHandle nh;
  c->pub = nh.advertise<hexapod_msgs::JointCommand>("/joint_command", 10, false);
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(10.0);
  while (c->pub.getNumSubscribers() == 0 && ros::WallTime::now() < end) ros::WallDuration(0.01).sleep();
  if (c->pub.getNumSubscribers() == 0) return testing::AssertionFailure() << "bullet_sim never subscribed";
  if (!nextTick(&c->k, 10.0)) return testing::AssertionFailure() << "no /low_state within 10 s";
  while (pending() > 0)
    if (!nextTick(&c->k, 1.0)) return testing::AssertionFailure() << "pending tick lost";
  c->cmd = hexapod_sim_test::standingCommand(desc);
  c->first = c->k;
  c->t0 = ros::WallTime::now();
  return testing::AssertionSuccess();
}

}  // namespace

TEST(BulletSimLockstep, AdvancesExactlyOneTickPerCommand) {
  LockstepClient c;
  ASSERT_TRUE(connectToSim(&c));
  const int n = 500;
  for (int i = 0; i < n; ++i) {
    c.answer(c.k);
    uint64_t next = 0;
    ASSERT_TRUE(nextTick(&next, 0.4)) << "no tick after answering " << c.k;
    ASSERT_EQ(next, c.k + 1);
    c.k = next;
  }
  const double wall = (ros::WallTime::now() - c.t0).toSec();
  EXPECT_EQ(c.k, c.first + n);
  ros::WallDuration(0.05).sleep();  // /clock travels on its own connection
  {
    // /clock is tick * dt, published on every clock_every-th tick (rates/clock)
    double clock_rate = 0;
    ASSERT_TRUE(ros::NodeHandle("/bullet_sim").getParam("rates/clock", clock_rate));
    const uint64_t every = std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(1000.0 / clock_rate)));
    std::lock_guard<std::mutex> l(mu);
    EXPECT_NEAR(last_clock, 1e-3 * static_cast<double>(c.k / every * every), 1e-9);
  }
  RecordProperty("round_trips_per_s", static_cast<int>(n / wall));
  // without an answer the simulator waits ...
  ros::WallDuration(0.3).sleep();
  EXPECT_EQ(pending(), 0u);
  // ... a stale answer does not release it ...
  c.answer(c.k - 1);
  ros::WallDuration(0.1).sleep();
  EXPECT_EQ(pending(), 0u);
  // ... and after the 0.5 s timeout it goes ahead by exactly one tick holding the last command.
  uint64_t next = 0;
  ASSERT_TRUE(nextTick(&next, 1.0));
  EXPECT_EQ(next, c.k + 1);
  c.k = next;
  ros::WallDuration(0.3).sleep();
  EXPECT_EQ(pending(), 0u);
  c.answer(c.k);
  ASSERT_TRUE(nextTick(&next, 0.4));
  EXPECT_EQ(next, c.k + 1);
  c.k = next;
  // A command from the future (any node can publish one) is rejected: the simulator keeps waiting for the
  // answer to its own tick instead of running free.
  c.answer(uint64_t(1) << 62);
  ros::WallDuration(0.2).sleep();
  EXPECT_EQ(pending(), 0u) << "a command with tick 2^62 released lockstep";
  ASSERT_TRUE(nextTick(&next, 1.0));  // the 0.5 s timeout, one tick
  EXPECT_EQ(next, c.k + 1);
  c.k = next;
  for (int i = 0; i < 10; ++i) {
    c.answer(c.k);
    ASSERT_TRUE(nextTick(&next, 0.4));
    ASSERT_EQ(next, c.k + 1);
    c.k = next;
  }
  ros::WallDuration(0.2).sleep();
  EXPECT_EQ(pending(), 0u);
}

// Run by bullet_sim_lockstep_capped.test (mode/real_time true, real_time_factor 2): answered as fast as this
// test can, the lockstep loop still runs at no more than 2x real time, and not much less.
TEST(BulletSimLockstepCapped, RunsAtMostRealTimeFactor) {
  double factor = 0;
  ASSERT_TRUE(ros::NodeHandle("/bullet_sim").getParam("mode/real_time_factor", factor));
  LockstepClient c;
  ASSERT_TRUE(connectToSim(&c));
  const int n = 3000;  // 3 s of sim time
  for (int i = 0; i < n; ++i) {
    c.answer(c.k);
    ASSERT_TRUE(nextTick(&c.k, 1.0));
  }
  const double rtf = 1e-3 * static_cast<double>(c.k - c.first) / (ros::WallTime::now() - c.t0).toSec();
  RecordProperty("rtf", std::to_string(rtf));
  EXPECT_LE(rtf, factor * 1.03);
  EXPECT_GE(rtf, factor * 0.7);  // the uncapped loop over TCP runs at 4-6x here
}

int main(int argc, char** argv) {
  desc = hexapod_sim_test::initRostest(&argc, argv, "bullet_sim_lockstep_rostest");
  ros::NodeHandle nh;
  const auto hints = ros::TransportHints().tcpNoDelay();
  ros::Subscriber s1 = nh.subscribe<hexapod_msgs::LowState>(
      "/low_state", 1000,
      [](const hexapod_msgs::LowState::ConstPtr& m) {
        {
          std::lock_guard<std::mutex> l(mu);
          ticks.push_back(m->tick);
        }
        cv.notify_all();
      },
      ros::VoidConstPtr(), hints);
  ros::Subscriber s2 = nh.subscribe<rosgraph_msgs::Clock>(
      "/clock", 1000,
      [](const rosgraph_msgs::Clock::ConstPtr& m) {
        std::lock_guard<std::mutex> l(mu);
        last_clock = std::max(last_clock, m->clock.toSec());
      },
      ros::VoidConstPtr(), hints);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  return rc;
}
