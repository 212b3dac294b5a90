<?xml version="1.0"?>
<package format="2">
  <name>hexapod_planner</name>
  <version>0.1.0</version>
  <description>The foothold planner: turns the elevation map into the NDCI terrain costmap (paper Eq. 1-2) and answers each FootholdRequest with the bounded foothold optimisation of one tripod step (Eq. 9-11; NLopt LBFGS with a lattice seed by default, bounded Levenberg-Marquardt selectable). A ROS-free core library plus the FootholdPlannerNodelet (/elevation_map, /foothold_request -> /foothold_plan, rviz views, /diagnostics).</description>
  <maintainer email="hexapod@example.org">Hexapod stack maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>hexapod_msgs</depend>
  <depend>hexapod_description</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>tf2_eigen</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>eigen</depend>
  <depend>nlopt</depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
