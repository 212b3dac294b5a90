<?xml version="1.0"?>
<package format="2">
  <name>hexapod_perception</name>
  <version>0.1.0</version>
  <description>Depth clouds + TF into an OctoMap, and the robot-centric elevation grid and height-difference (edge) map of paper Section 3.2 (/elevation_map, read by the planner and the controller): one nodelet (ElevationMappingNodelet) over a ROS-free core whose ElevationMapper owns the map.</description>
  <maintainer email="hexapod@example.org">Hexapod stack maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>hexapod_msgs</depend>
  <depend>hexapod_description</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>std_srvs</depend>
  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>urdfdom</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>message_filters</depend>
  <depend>eigen</depend>
  <depend>octomap</depend>
  <depend>libpcl-all-dev</depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>hexapod_sim</test_depend>
  <test_depend>robot_state_publisher</test_depend>
  <!-- hexapod_perception_anchors (test/anchors_player.cpp, make bench-anchors) -->
  <test_depend>topic_tools</test_depend>
  <test_depend>tf2_msgs</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
