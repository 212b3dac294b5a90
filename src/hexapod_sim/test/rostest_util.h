// Shared helpers of the hexapod_sim rostests. The standing command is the stack's nominal stance (hexapod_description::stanceJointPositions:
// hip yaw 0, foot 0.24 m out from the hip yaw axis along the mounting direction, 0.23 m below the hip) as a
// /joint_command message with every joint named.
#pragma once

#include <hexapod_description/robot_description.h>
#include <hexapod_msgs/JointCommand.h>

#include <gtest/gtest.h>
#include <ros/init.h>
#include <ros/node_handle.h>

#include <string>

namespace hexapod_sim_test {

inline hexapod_msgs::JointCommand standingCommand(const hexapod_description::RobotDescription& desc, double kp = 200.0,
                                                  double kd = 4.0, double reach = 0.24, double depth = 0.23) {
  const Eigen::VectorXd q = hexapod_description::stanceJointPositions(desc, reach, depth);
  const size_t n = static_cast<size_t>(q.size());
  hexapod_msgs::JointCommand c;
  c.name = desc.jointNames();
  c.position.assign(q.data(), q.data() + q.size());
  c.velocity.assign(n, 0.0);
  c.effort.assign(n, 0.0);
  c.kp.assign(n, kp);
  c.kd.assign(n, kd);
  return c;
}

/// Initialises gtest and the test node `name`, and returns the robot named by its private ~urdf_path and
/// ~robot_yaml (set in the .test file).
inline hexapod_description::RobotDescription initRostest(int* argc, char** argv, const std::string& name) {
  testing::InitGoogleTest(argc, argv);
  ros::init(*argc, argv, name);
  const ros::NodeHandle pnh("~");
  std::string urdf, yaml;
  pnh.getParam("urdf_path", urdf);
  pnh.getParam("robot_yaml", yaml);
  return hexapod_description::loadRobotDescription(urdf, yaml);
}

}  // namespace hexapod_sim_test
