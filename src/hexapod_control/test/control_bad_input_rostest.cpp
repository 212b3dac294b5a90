// rostest: bad inputs to TripodControllerNodelet, driven by a scripted lockstep "simulator" in this test: a
// robot standing still (fixed joint angles, joint torques of a 38 N load per foot, the IMU at rest).
#include "hexapod_control/leg_kinematics.h"

#include <hexapod_msgs/GaitState.h>
#include <hexapod_msgs/JointCommand.h>
#include <hexapod_msgs/LowState.h>
#include <hexapod_description/robot_description.h>
#include <hexapod_msgs/FootholdPlan.h>
#include <hexapod_msgs/FootholdRequest.h>
#include <hexapod_msgs/ElevationMap.h>

#include <geometry_msgs/Twist.h>
#include <hexapod_description/ros/rostest_main.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include <diagnostic_msgs/DiagnosticArray.h>

#include <condition_variable>
#include <limits>
#include <mutex>

namespace {

class FakeSim {
 public:
  explicit FakeSim(ros::NodeHandle& nh) {
    const std::string dir = ros::package::getPath("hexapod_description");
    robot_ = hexapod_description::loadRobotDescription(dir + "/urdf/hexapod.urdf", dir + "/config/robot.yaml");
    q_.resize(robot_.numJoints());
    tau_.resize(robot_.numJoints());
    for (int i = 0; i < robot_.numLegs(); ++i) {
      hexapod_control::LegKinematics k(robot_.legs[i]);
      Eigen::Vector3d q;
      k.inverse(Eigen::Vector3d(0.24 * std::cos(k.mountYaw()), 0.24 * std::sin(k.mountYaw()), -0.23), q);
      const Eigen::Vector3d tau = k.jacobian(q).transpose() * Eigen::Vector3d(0, 0, -38.0);  // the foot pushes down
      standing_height_ += (-(robot_.legs[i].hip_position.z() + k.forward(q).z()) + robot_.legs[i].foot_radius) /
                          robot_.numLegs();
      for (int j = 0; j < 3; ++j) {
        q_[3 * i + j] = q[j];
        tau_[3 * i + j] = tau[j];
      }
    }
    clock_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    low_ = nh.advertise<hexapod_msgs::LowState>("/low_state", 10);
    odom_sub_ = nh.subscribe("/odometry", 100, &FakeSim::onOdometry, this);
    diag_sub_ = nh.subscribe("/diagnostics", 100, &FakeSim::onDiagnostics, this);
    cmd_vel_ = nh.advertise<geometry_msgs::Twist>("/cmd_vel", 10);
    cmd_sub_ = nh.subscribe("/joint_command", 100, &FakeSim::onCommand, this);
    gait_sub_ = nh.subscribe("/gait_state", 100, &FakeSim::onGait, this);
    req_sub_ = nh.subscribe("/foothold_request", 10, &FakeSim::onRequest, this);
    plan_pub_ = nh.advertise<hexapod_msgs::FootholdPlan>("/foothold_plan", 10);
    map_pub_ = nh.advertise<hexapod_msgs::ElevationMap>("/elevation_map", 10);
  }
  /// A flat 10 x 10 map at 2 cm in `frame`, stamped `ahead` seconds after the next tick.
  void sendMap(const std::string& frame, double ahead) {
    hexapod_msgs::ElevationMap m;
    m.header.frame_id = frame;
    m.header.stamp = ros::Time(tick_ * 0.001 + 1.0 + ahead);
    m.resolution = 0.02;
    m.rows = m.cols = 10;
    m.elevation.assign(100, 0.0f);
    m.edge.assign(100, 0.0f);
    map_pub_.publish(m);
  }
  bool mapConnected() const { return map_pub_.getNumSubscribers() > 0; }
  /// Ticks until a request newer than `after_step` arrived (false after max_ticks).
  bool tickUntilRequest(unsigned after_step, int max_ticks, hexapod_msgs::FootholdRequest& out) {
    for (int k = 0; k < max_ticks; ++k) {
      if (!tick()) return false;
      for (int w = 0; w < 20; ++w) {
        {
          std::lock_guard<std::mutex> l(m_);
          if (have_req_ && req_.step_id > after_step) {
            out = req_;
            return true;
          }
        }
        ros::WallDuration(0.001).sleep();
      }
    }
    return false;
  }
  void sendPlan(const hexapod_msgs::FootholdRequest& r, double dx) {
    hexapod_msgs::FootholdPlan p;
    p.header = r.header;
    p.step_id = r.step_id;
    p.swing_group = r.swing_group;
    p.legs = r.legs;
    p.preplanned = r.preplanned;
    p.footholds = r.preplanned;
    for (auto& f : p.footholds) f.x += dx;
    p.status = hexapod_msgs::FootholdPlan::STATUS_OK;
    plan_pub_.publish(p);
  }
  bool planConnected() const { return plan_pub_.getNumSubscribers() > 0 && req_sub_.getNumPublishers() > 0; }
  unsigned plannedSteps() {
    std::lock_guard<std::mutex> l(m_);
    return planned_;
  }
  unsigned blindSteps() {
    std::lock_guard<std::mutex> l(m_);
    return blind_;
  }

  bool connected() const {
    return low_.getNumSubscribers() > 0 && cmd_sub_.getNumPublishers() > 0 && cmd_vel_.getNumSubscribers() > 0;
  }

  enum class Imu { kGood, kNan, kStale };
  /// Publishes tick k (the IMU as `imu` says; joint `glitch_joint` offset by glitch rad), waits for the answer.
  /// Returns false on timeout.
  bool tick(Imu imu = Imu::kGood, double wall_timeout = 2.0, int glitch_joint = -1, double glitch = 0.0) {
    const ros::Time stamp(tick_ * 0.001 + 1.0);
    rosgraph_msgs::Clock c;
    c.clock = stamp;
    clock_.publish(c);
    hexapod_msgs::LowState low;
    low.header.stamp = stamp;
    low.header.frame_id = "odom";
    low.tick = tick_;
    low.joints.header.stamp = stamp;
    low.joints.name = robot_.jointNames();
    low.joints.position.assign(q_.begin(), q_.end());
    if (glitch_joint >= 0) low.joints.position[glitch_joint] += glitch;
    low.joints.velocity.assign(q_.size(), 0.0);
    low.joints.effort.assign(tau_.begin(), tau_.end());
    low.foot_switch.assign(robot_.numLegs(), true);
    low.imu.header.stamp = imu == Imu::kStale ? ros::Time(1.0) : stamp;  // a driver repeating its last sample
    low.imu.header.frame_id = "base_link";
    low.imu.orientation.w = 1.0;
    low.imu.orientation_covariance[0] = -1.0;  // no orientation (REP-145)
    low.imu.linear_acceleration.z = imu == Imu::kNan ? std::numeric_limits<double>::quiet_NaN() : 9.81;
    low_.publish(low);
    std::unique_lock<std::mutex> l(m_);
    const bool ok = cv_.wait_for(l, std::chrono::duration<double>(wall_timeout),
                                 [&] { return last_.tick == tick_ && have_; });
    ++tick_;
    return ok;
  }
  hexapod_msgs::JointCommand last() {
    std::lock_guard<std::mutex> l(m_);
    return last_;
  }
  uint8_t mode() {
    std::lock_guard<std::mutex> l(m_);
    return mode_;
  }
  /// Publishes /cmd_vel vx, and with `repeat` again every 50 ms (wall) until the next call, as a teleop would.
  void sendCmdVel(double vx, bool repeat = true) {
    geometry_msgs::Twist t;
    t.linear.x = vx;
    {
      std::lock_guard<std::mutex> l(m_);
      cmd_msg_ = t;
      repeat_ = repeat;
    }
    cmd_vel_.publish(t);
  }
  /// The repeating /cmd_vel publisher (a wall timer of the test's node).
  void startRepeating(ros::NodeHandle& nh) {
    repeat_timer_ = nh.createWallTimer(ros::WallDuration(0.05), [this](const ros::WallTimerEvent&) {
      std::lock_guard<std::mutex> l(m_);
      if (repeat_) cmd_vel_.publish(cmd_msg_);
    });
  }
  uint64_t ticks() const { return tick_; }
  int commandsAfter(uint64_t t) {
    std::lock_guard<std::mutex> l(m_);
    return static_cast<int>(count_) - static_cast<int>(t);
  }
  /// base_link above the ground under the feet for the scripted joint angles (the feet are spheres) [m].
  double standingHeight() const { return standing_height_; }
  /// The latest /odometry (the estimate) and whether one came.
  bool odometry(nav_msgs::Odometry& out) {
    std::lock_guard<std::mutex> l(m_);
    out = odom_msg_;
    return have_odom_;
  }
  /// The latest /diagnostics status named like `name` (substring): level, message and its key-values.
  bool diagnostic(const std::string& name, diagnostic_msgs::DiagnosticStatus& out) {
    std::lock_guard<std::mutex> l(m_);
    for (const auto& s : diag_.status)
      if (s.name.find(name) != std::string::npos) {
        out = s;
        return true;
      }
    return false;
  }
  /// Waits (wall) for a diagnostics message newer than now.
  bool waitDiagnostics(double seconds) {
    const unsigned n0 = diag_count();
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::WallTime::now() < end) {
      if (diag_count() > n0) return true;
      ros::WallDuration(0.02).sleep();
    }
    return false;
  }
  double lastKpMax() {
    std::lock_guard<std::mutex> l(m_);
    double k = 0;
    for (double v : last_.kp) k = std::max(k, v);
    return k;
  }

 private:
  void onCommand(const hexapod_msgs::JointCommand::ConstPtr& c) {
    {
      std::lock_guard<std::mutex> l(m_);
      last_ = *c;
      have_ = true;
      ++count_;
    }
    cv_.notify_all();
  }
  unsigned diag_count() {
    std::lock_guard<std::mutex> l(m_);
    return diag_n_;
  }
  void onOdometry(const nav_msgs::Odometry::ConstPtr& o) {
    std::lock_guard<std::mutex> l(m_);
    odom_msg_ = *o;
    have_odom_ = true;
  }
  void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& d) {
    std::lock_guard<std::mutex> l(m_);
    bool ours = false;
    for (const auto& s : d->status) ours = ours || s.name.find("state estimator") != std::string::npos;
    if (!ours) return;
    diag_ = *d;
    ++diag_n_;
  }
  void onGait(const hexapod_msgs::GaitState::ConstPtr& g) {
    std::lock_guard<std::mutex> l(m_);
    mode_ = g->mode;
    planned_ = g->planned_steps;
    blind_ = g->blind_steps;
  }
  void onRequest(const hexapod_msgs::FootholdRequest::ConstPtr& r) {
    std::lock_guard<std::mutex> l(m_);
    req_ = *r;
    have_req_ = true;
  }
  hexapod_description::RobotDescription robot_;
  geometry_msgs::Twist cmd_msg_;
  bool repeat_ = false;
  ros::WallTimer repeat_timer_;
  std::vector<double> q_, tau_;
  double standing_height_ = 0.0;
  ros::Publisher clock_, low_, cmd_vel_;
  ros::Subscriber cmd_sub_, gait_sub_, req_sub_, odom_sub_, diag_sub_;
  nav_msgs::Odometry odom_msg_;
  bool have_odom_ = false;
  diagnostic_msgs::DiagnosticArray diag_;
  unsigned diag_n_ = 0;
  ros::Publisher plan_pub_, map_pub_;
  hexapod_msgs::FootholdRequest req_;
  bool have_req_ = false;
  unsigned planned_ = 0, blind_ = 0;
  std::mutex m_;
  std::condition_variable cv_;
  hexapod_msgs::JointCommand last_;
  bool have_ = false;
  uint8_t mode_ = 255;
  uint64_t tick_ = 0, count_ = 0;
};

FakeSim* sim = nullptr;

}  // namespace

TEST(ControlBadInput, AnswersEveryTickAndStands) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(30.0);
  while (!sim->connected() && ros::WallTime::now() < end) ros::WallDuration(0.05).sleep();
  ASSERT_TRUE(sim->connected());
  ros::WallDuration(0.5).sleep();
  // the first ticks may come before every subscription is up; from then on each one is answered
  for (int k = 0; k < 20; ++k) sim->tick(FakeSim::Imu::kGood, 0.5);
  for (int k = 0; k < 500; ++k) ASSERT_TRUE(sim->tick()) << "tick " << sim->ticks();
  EXPECT_GT(sim->lastKpMax(), 0.0);
  const auto c = sim->last();
  for (double e : c.effort) EXPECT_TRUE(std::isfinite(e));
  EXPECT_EQ(c.name.size(), 18u);
  nav_msgs::Odometry o;
  ASSERT_TRUE(sim->odometry(o));  // the estimator is ready: the robot stands at its nominal height
  EXPECT_NEAR(o.pose.pose.position.z, sim->standingHeight(), 0.005);
  EXPECT_EQ(o.header.frame_id, "odom");
  EXPECT_EQ(o.child_frame_id, "base_link");
  EXPECT_GT(o.pose.covariance[0], 0.0);
}

TEST(ControlBadInput, NanImuIsDroppedAndCounted) {
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(sim->tick(FakeSim::Imu::kNan));
  for (double p : sim->last().position) EXPECT_TRUE(std::isfinite(p));
  for (double e : sim->last().effort) EXPECT_TRUE(std::isfinite(e));
  ASSERT_TRUE(sim->tick());
  ASSERT_TRUE(sim->waitDiagnostics(3.0));
  diagnostic_msgs::DiagnosticStatus d;
  ASSERT_TRUE(sim->diagnostic("state estimator", d));
  bool found = false;
  for (const auto& kv : d.values)
    if (kv.key == "imu samples rejected (non-finite)") {
      found = true;
      EXPECT_EQ(kv.value, "3");
    }
  EXPECT_TRUE(found);
}

TEST(ControlBadInput, ImuSilentForAWhilePropagatesOnKinematicsAndSaysSo) {
  nav_msgs::Odometry before, after;
  ASSERT_TRUE(sim->odometry(before));
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(sim->tick(FakeSim::Imu::kStale));  // 0.2 s: the driver repeats a sample
  EXPECT_GT(sim->lastKpMax(), 0.0);  // still standing (not damping)
  ASSERT_TRUE(sim->waitDiagnostics(3.0));
  diagnostic_msgs::DiagnosticStatus d;
  ASSERT_TRUE(sim->diagnostic("state estimator", d));
  EXPECT_EQ(d.level, diagnostic_msgs::DiagnosticStatus::ERROR) << d.message;
  EXPECT_NE(d.message.find("no IMU"), std::string::npos) << d.message;
  ASSERT_TRUE(sim->odometry(after));
  EXPECT_NEAR(after.pose.pose.position.x, before.pose.pose.position.x, 0.01);
  EXPECT_NEAR(after.pose.pose.position.z, before.pose.pose.position.z, 0.01);
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(sim->tick());
  ASSERT_TRUE(sim->waitDiagnostics(3.0));
  ASSERT_TRUE(sim->diagnostic("state estimator", d));
  EXPECT_EQ(d.level, diagnostic_msgs::DiagnosticStatus::OK) << d.message;
}

TEST(ControlBadInput, EncoderGlitchIsGatedOut) {
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(sim->tick());
  nav_msgs::Odometry before, after;
  ASSERT_TRUE(sim->odometry(before));
  ASSERT_TRUE(sim->tick(FakeSim::Imu::kGood, 2.0, 4, 0.5));  // one sample of one knee 0.5 rad off
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(sim->tick());
  ASSERT_TRUE(sim->odometry(after));
  const double dx = after.pose.pose.position.x - before.pose.pose.position.x;
  const double dy = after.pose.pose.position.y - before.pose.pose.position.y;
  const double dz = after.pose.pose.position.z - before.pose.pose.position.z;
  EXPECT_LT(std::sqrt(dx * dx + dy * dy + dz * dz), 0.005);
}

TEST(ControlBadInput, NanCmdVelIsRejected) {
  for (int k = 0; k < 2100; ++k) ASSERT_TRUE(sim->tick());  // finish the stand-up
  EXPECT_EQ(sim->mode(), 2u);
  sim->sendCmdVel(std::numeric_limits<double>::quiet_NaN());
  ros::WallDuration(0.2).sleep();
  for (int k = 0; k < 300; ++k) ASSERT_TRUE(sim->tick());
  EXPECT_EQ(sim->mode(), 2u);  // still standing: the NaN command became zero
  for (double p : sim->last().position) EXPECT_TRUE(std::isfinite(p));
}

TEST(ControlBadInput, PlansWithinTheDeadlineAreUsedLateOnesAreNot) {
  ASSERT_TRUE(sim->planConnected());
  sim->sendCmdVel(0.1);
  ros::WallDuration(0.2).sleep();
  hexapod_msgs::FootholdRequest r;
  ASSERT_TRUE(sim->tickUntilRequest(0, 500, r));
  EXPECT_EQ(r.legs.size(), 3u);
  EXPECT_NEAR(r.deadline, 0.15, 1e-12);
  sim->sendPlan(r, 0.02);  // in time: sim time stands still until the next tick
  ros::WallDuration(0.2).sleep();
  for (int k = 0; k < 30; ++k) ASSERT_TRUE(sim->tick());
  EXPECT_EQ(sim->plannedSteps(), 1u);
  // the next step: answer only after 0.2 s of sim time (> the 0.15 s deadline)
  hexapod_msgs::FootholdRequest r2;
  ASSERT_TRUE(sim->tickUntilRequest(r.step_id, 1000, r2));
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(sim->tick());
  const unsigned blind_before = sim->blindSteps();
  sim->sendPlan(r2, 0.02);
  ros::WallDuration(0.2).sleep();
  for (int k = 0; k < 30; ++k) ASSERT_TRUE(sim->tick());
  EXPECT_EQ(sim->plannedSteps(), 1u);  // the late plan was ignored
  EXPECT_GE(sim->blindSteps(), blind_before);
  EXPECT_GE(sim->blindSteps(), 1u);
  sim->sendCmdVel(0.0);
  ros::WallDuration(0.1).sleep();
}

TEST(ControlBadInput, SilentCmdVelStopsTheRobot) {
  sim->sendCmdVel(0.1);  // repeated every 50 ms
  ros::WallDuration(0.2).sleep();
  for (int k = 0; k < 3000 && sim->mode() != 3u; ++k) ASSERT_TRUE(sim->tick());
  ASSERT_EQ(sim->mode(), 3u);  // walking
  sim->sendCmdVel(0.1, false);  // one last message, then the publisher falls silent
  const ros::WallTime silent = ros::WallTime::now();
  bool stopped = false;
  for (int k = 0; k < 20000 && !stopped; ++k) {
    ASSERT_TRUE(sim->tick());
    stopped = sim->mode() == 2u;
  }
  EXPECT_TRUE(stopped) << "still walking after the /cmd_vel publisher fell silent";
  EXPECT_GT((ros::WallTime::now() - silent).toSec(), 0.5);  // not before the 0.5 s deadman timeout
}

TEST(ControlBadInput, MapsInAnotherFrameOrFromTheFutureAreRejected) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(10.0);
  while (!sim->mapConnected() && ros::WallTime::now() < end) ros::WallDuration(0.05).sleep();
  ASSERT_TRUE(sim->mapConnected());
  auto rejected = [] {
    EXPECT_TRUE(sim->waitDiagnostics(3.0));
    diagnostic_msgs::DiagnosticStatus d;
    EXPECT_TRUE(sim->diagnostic(": controller", d));
    for (const auto& kv : d.values)
      if (kv.key == "elevation maps rejected") return std::stoi(kv.value);
    ADD_FAILURE() << "no 'elevation maps rejected' in the controller's diagnostics";
    return -1;
  };
  const int before = rejected();
  sim->sendMap("odom", 0.0);  // valid
  ros::WallDuration(0.2).sleep();
  ASSERT_TRUE(sim->tick());
  EXPECT_EQ(rejected(), before);
  sim->sendMap("map", 0.0);  // another frame
  ros::WallDuration(0.2).sleep();  // the controller keeps one map in its queue
  sim->sendMap("odom", 10.0);  // 10 s in the future
  ros::WallDuration(0.2).sleep();
  ASSERT_TRUE(sim->tick());
  EXPECT_EQ(rejected(), before + 2);
}

int main(int argc, char** argv) {
  return hexapod_description::runRostest(argc, argv, "control_bad_input_rostest", 2, [] {
    ros::NodeHandle nh;
    auto s = std::make_shared<FakeSim>(nh);
    s->startRepeating(nh);
    sim = s.get();
    return s;
  });
}
