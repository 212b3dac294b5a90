// Publishes /joint_states holding every leg in the nominal stance (stanceJointPositions, the stack's one
// stance IK), so robot_state_publisher and rviz show the model without a simulator (Debian ships no
// joint_state_publisher). With ~odom_body_height >= 0 it also latches odom -> base_link on /tf_static.
#include "hexapod_description/robot_description.h"
#include "hexapod_description/ros/param_reader.h"

#include <geometry_msgs/TransformStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_msgs/TFMessage.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "stance_joint_state_publisher");
  ros::NodeHandle nh, pnh("~");
  namespace rp = hexapod_description::ros_params;
  try {
    std::string urdf;
    if (!nh.getParam("robot_description", urdf)) throw std::runtime_error("parameter robot_description is not set");
    const auto robot_yaml = rp::read<std::string>(pnh, "robot_yaml", "");
    const auto robot = hexapod_description::loadRobotDescriptionFromString(urdf, robot_yaml);
    const double reach = rp::readInRangeOpenLow(pnh, "foot_radius_from_hip", 0.24, 0.0, 2.0, "m");
    const double depth = rp::readInRangeOpenLow(pnh, "foot_depth", 0.23, 0.0, 2.0, "m");
    const double body_height = rp::readInRange(pnh, "odom_body_height", -1.0, -1.0, 5.0, "m");
    const double rate = rp::readInRangeOpenLow(pnh, "rate", 10.0, 0.0, 1000.0, "Hz");
    const Eigen::VectorXd q = hexapod_description::stanceJointPositions(robot, reach, depth);

    ros::Publisher js_pub = nh.advertise<sensor_msgs::JointState>("joint_states", 1);
    ros::Publisher tf_pub;
    if (body_height >= 0.0) {  // Debian ships no static_transform_publisher: put base_link above odom ourselves
      tf_pub = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);
      geometry_msgs::TransformStamped t;
      t.header.stamp = ros::Time::now();
      t.header.frame_id = "odom";
      t.child_frame_id = robot.base_link;
      t.transform.translation.z = body_height;
      t.transform.rotation.w = 1.0;
      tf2_msgs::TFMessage m;
      m.transforms.push_back(t);
      tf_pub.publish(m);
    }
    sensor_msgs::JointState js;
    js.name = robot.jointNames();
    js.position.assign(q.data(), q.data() + q.size());
    js.velocity.assign(js.name.size(), 0.0);
    js.effort.assign(js.name.size(), 0.0);
    ros::Rate r(rate);
    while (ros::ok()) {
      js.header.stamp = ros::Time::now();
      js_pub.publish(js);
      r.sleep();
    }
  } catch (const std::exception& e) {
    ROS_FATAL("stance_joint_state_publisher: %s", e.what());
    return 1;
  }
  return 0;
}
