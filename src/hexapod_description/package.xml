<?xml version="1.0"?>
<package format="2">
  <name>hexapod_description</name>
  <version>0.1.0</version>
  <description>The robot and the facts every package shares. The URDF of a LittleStrong-like hexapod
    (the single source of the robot's geometry) and its semantics (config/robot.yaml: leg order, tripods),
    and a ROS-free core: the loader for both, the stance IK, the shared robot types (joint command, foot
    contact), the stack's one 2-D grid type (grid.h) and its one parameter-validation helper
    (validation.h). Header-only ROS helpers: the grid &lt;-&gt; hexapod_msgs/ElevationMap conversion and the
    validated parameter reader. A stance joint-state publisher shows the model in rviz without a simulator.</description>
  <maintainer email="hexapod@example.org">Hexapod stack maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>hexapod_msgs</depend>
  <depend>roscpp</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>tf2_msgs</depend>
  <depend>urdfdom</depend>
  <depend>yaml-cpp</depend>
  <depend>eigen</depend>
  <build_export_depend>gtest</build_export_depend>  <!-- ros/rostest_main.h, for the rostests of every package -->
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <test_depend>gtest</test_depend>
</package>
