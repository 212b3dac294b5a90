<?xml version="1.0"?>
<package format="2">
  <name>hexapod_msgs</name>
  <version>0.1.0</version>
  <description>Every message and service of the hexapod stack, and nothing else (the grid_map_msgs / quad_msgs
    convention): the low-level interface to a robot or the simulator (LowState, JointCommand, FootContact[Array]),
    the elevation map, the foothold request and plan, the gait state and the simulator's services. Every other
    package depends on this one instead of on each other, so the package graph follows the data flow.</description>
  <maintainer email="hexapod@example.org">Hexapod stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
</package>
