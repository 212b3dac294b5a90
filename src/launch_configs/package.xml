<?xml version="1.0"?>
<package format="2">
  <name>launch_configs</name>
  <version>0.1.0</version>
  <description>Launch files for the full hexapod stack, rviz configurations, headless rviz snapshots, the experiment runner for the paper's Table 1, and the workspace set-up script.</description>
  <maintainer email="hexapod@example.org">Hexapod stack maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>hexapod_msgs</depend>
  <depend>hexapod_description</depend>
  <depend>hexapod_perception</depend>
  <depend>hexapod_planner</depend>
  <depend>hexapod_control</depend>
  <depend>hexapod_sim</depend>
  <depend>hexapod_integration</depend>
  <depend>eigen</depend>
  <depend>nlohmann-json3-dev</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_ros</depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
</package>
