<?xml version="1.0"?>
<package format="2">
  <name>hexapod_control</name>
  <version>0.1.0</version>
  <description>Tripod-trot controller of paper Section 5: gait scheduler, foothold preplanning (Eq. 3), body trajectory correction (Eq. 12), cycloid swing (Eq. 13-15), centroidal balance control (Eq. 16-21) and joint PD with feed-forward torque (Eq. 22-23), on its own state estimate (an EKF of IMU and stance-leg kinematics, contact from foot switches or joint torques), as a nodelet over a ROS-free core.</description>
  <maintainer email="hexapod@example.org">Hexapod stack maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>hexapod_msgs</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>hexapod_description</depend>
  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>angles</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_ros</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>eigen</depend>
  <depend>nlopt</depend>
  <!-- eiquadprog (LGPL-3, dynamically linked): the rosdep key; the library itself comes as a PyPI C++ wheel,
       src/launch_configs/setup/pip-packages.txt -->
  <depend>eiquadprog</depend>
  <test_depend>rosgraph_msgs</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
