<?xml version="1.0"?>
<package format="2">
  <name>hexapod_sim</name>
  <version>0.1.0</version>
  <description>Bullet-physics simulator of the hexapod: builds the robot from the URDF, applies joint commands at 1 kHz, and publishes joint states, IMU, ground-truth odometry, TF, foot contacts, a ray-cast depth cloud and /clock on terrains read from files.</description>
  <maintainer email="hexapod@example.org">Hexapod stack maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>hexapod_msgs</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>hexapod_description</depend>
  <depend>eigen</depend>
  <depend>urdfdom</depend>
  <depend>yaml-cpp</depend>
  <depend>bullet</depend>
  <depend>embree</depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
