<?xml version="1.0"?>
<package format="2">
  <name>hexapod_description</name>
  <version>0.1.0</version>
  <description>URDF of a LittleStrong-like hexapod (the single source of the robot's geometry), its
    robot semantics (leg order, tripods), a ROS-free loader for both, and the robot's hardware-interface
    messages (joint command, foot contacts).</description>
  <maintainer email="hexapod@example.org">Hexapod stack maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>urdfdom</depend>
  <depend>yaml-cpp</depend>
  <depend>eigen</depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <test_depend>gtest</test_depend>
</package>
