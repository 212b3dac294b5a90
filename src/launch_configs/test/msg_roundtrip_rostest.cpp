// Round trip of every custom message: publish a fully populated instance, receive it through the
// ROS master and transport (not in-process), compare field by field via serialisation.
#include <hexapod_description/ros/rostest_main.h>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include <hexapod_msgs/GaitState.h>
#include <hexapod_msgs/FootContactArray.h>
#include <hexapod_msgs/JointCommand.h>
#include <hexapod_msgs/LowState.h>
#include <hexapod_msgs/ElevationMap.h>
#include <hexapod_msgs/FootholdPlan.h>
#include <hexapod_msgs/FootholdRequest.h>

#include <cmath>
#include <limits>

namespace {

template <typename M>
std::vector<uint8_t> bytes(const M& m) {
  std::vector<uint8_t> buf(ros::serialization::serializationLength(m));
  ros::serialization::OStream s(buf.data(), buf.size());
  ros::serialization::serialize(s, m);
  return buf;
}

template <typename M>
void roundTrip(const M& sent, const std::string& topic) {
  ros::NodeHandle nh;
  boost::shared_ptr<const M> got;
  ros::Subscriber sub = nh.subscribe<M>(topic, 1, [&](const boost::shared_ptr<const M>& m) { got = m; },
                                        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::Publisher pub = nh.advertise<M>(topic, 1);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10.0);
  while (!got && ros::WallTime::now() < deadline) {
    if (pub.getNumSubscribers() > 0) pub.publish(sent);
    ros::WallDuration(0.02).sleep();
  }
  ASSERT_TRUE(got) << "no " << ros::message_traits::datatype<M>() << " received on " << topic;
  EXPECT_EQ(bytes(*got), bytes(sent)) << ros::message_traits::datatype<M>() << " changed in transit";
}

geometry_msgs::Point point(double x, double y, double z) {
  geometry_msgs::Point p;
  p.x = x, p.y = y, p.z = z;
  return p;
}

}  // namespace

TEST(MsgRoundTrip, JointCommand) {
  hexapod_msgs::JointCommand m;
  m.header.stamp = ros::Time(12, 345);
  m.header.frame_id = "base_link";
  m.tick = 1234567890123ull;
  for (int i = 0; i < 18; ++i) {
    m.name.push_back("joint" + std::to_string(i));
    m.position.push_back(0.1 * i);
    m.velocity.push_back(-0.2 * i);
    m.effort.push_back(1.5 * i);
    m.kp.push_back(150);
    m.kd.push_back(3);
  }
  roundTrip(m, "rt/joint_command");
}

TEST(MsgRoundTrip, FootContactArray) {
  hexapod_msgs::FootContactArray m;
  m.header.frame_id = "odom";
  m.tick = 42;
  for (int i = 0; i < 6; ++i) {
    hexapod_msgs::FootContact c;
    c.foot = "leg" + std::to_string(i);
    c.in_contact = i % 2;
    c.normal_force = 80.0 + i;
    c.point = point(i, -i, 0.12);
    c.normal.z = 1.0;
    c.slip_speed = 0.01 * i;
    m.contacts.push_back(c);
  }
  roundTrip(m, "rt/foot_contacts");
}

TEST(MsgRoundTrip, LowState) {
  hexapod_msgs::LowState m;
  m.header.stamp = ros::Time(3, 1000000);
  m.header.frame_id = "odom";
  m.tick = 3001;
  m.joints.header.stamp = m.header.stamp;
  for (int i = 0; i < 18; ++i) {
    m.joints.name.push_back("joint" + std::to_string(i));
    m.joints.position.push_back(0.05 * i);
    m.joints.velocity.push_back(-0.1 * i);
    m.joints.effort.push_back(2.0 * i);
  }
  m.imu.header.stamp = m.header.stamp;
  m.imu.header.frame_id = "base_link";
  m.epoch = 2;
  // A real IMU without an orientation estimate (REP-145): orientation zero, covariance[0] = -1.
  m.imu.orientation.w = 0.0;
  m.imu.orientation_covariance[0] = -1.0;
  m.imu.angular_velocity.z = 0.3;
  m.imu.angular_velocity_covariance[0] = 1e-7;
  m.imu.linear_acceleration.z = 9.81;
  m.imu.linear_acceleration_covariance[8] = 3e-5;
  roundTrip(m, "rt/low_state");
}

TEST(MsgRoundTrip, ElevationMapKeepsNaN) {
  hexapod_msgs::ElevationMap m;
  m.header.frame_id = "odom";
  m.resolution = 0.02;
  m.rows = 100;
  m.cols = 50;
  m.origin = point(-1.0, -0.5, 0.0);
  m.robot = point(0.0, 0.0, 0.25);
  for (uint32_t k = 0; k < m.rows * m.cols; ++k) {
    m.elevation.push_back(k % 7 == 0 ? std::numeric_limits<float>::quiet_NaN() : 0.001f * k);
    m.edge.push_back(k % 11 == 0 ? std::numeric_limits<float>::quiet_NaN() : 0.12f);
  }
  roundTrip(m, "rt/elevation_map");
}

TEST(MsgRoundTrip, FootholdRequestAndPlan) {
  hexapod_msgs::FootholdRequest q;
  q.header.frame_id = "odom";
  q.step_id = 7;
  q.swing_group = hexapod_msgs::FootholdRequest::GROUP_B;
  q.legs = {1, 3, 5};
  q.preplanned = {point(0.3, -0.3, 0), point(-0.2, 0.3, 0), point(0.4, 0.3, 0.12)};
  q.max_adjustment = 0.06;
  q.deadline = 0.05;
  roundTrip(q, "rt/foothold_request");

  hexapod_msgs::FootholdPlan p;  // an answer to another step, so that no field echoes q by accident
  p.header.frame_id = "odom";
  p.header.stamp = ros::Time(12, 500);
  p.step_id = 8;
  p.swing_group = hexapod_msgs::FootholdRequest::GROUP_A;
  p.legs = {0, 2, 4};
  p.preplanned = {point(0.3, -0.28, 0), point(-0.25, 0.3, 0), point(0.1, 0.3, 0.12)};
  p.footholds = {point(0.31, -0.3, 0), point(-0.2, 0.32, 0), point(0.45, 0.3, 0.12)};
  p.cost_before = 1.0;
  p.cost_after = 0.1;
  p.status = hexapod_msgs::FootholdPlan::STATUS_OK;
  p.status_text = "converged";
  p.solver = "lbfgs";
  p.iterations = 9;
  p.solve_time = 1.2e-5;
  roundTrip(p, "rt/foothold_plan");
}

TEST(MsgRoundTrip, GaitState) {
  hexapod_msgs::GaitState m;
  m.header.frame_id = "odom";
  m.mode = hexapod_msgs::GaitState::MODE_WALKING;
  m.step_id = 3;
  m.swing_group = 0;
  m.phase = 0.25;
  for (int i = 0; i < 6; ++i) {
    m.contact.push_back(i % 2);
    m.swing.push_back(i % 2 == 0);
    m.foot_position.push_back(point(i, 0, 0));
    m.foot_target.push_back(point(i, 1, 0));
    geometry_msgs::Vector3 f;
    f.z = 70;
    m.force.push_back(f);
  }
  m.body_target.orientation.w = 1;
  m.body_velocity_target.linear.x = 0.2;
  m.qp_failures = 1;
  m.planned_steps = 10;
  m.blind_steps = 2;
  roundTrip(m, "rt/gait_state");
}

int main(int argc, char** argv) { return hexapod_description::runRostest(argc, argv, "msg_roundtrip_test"); }
