<?xml version="1.0"?>
<package format="2">
  <name>hexapod_integration</name>
  <version>0.1.0</version>
  <description>The in-process closed loop: the controller (hexapod_control) and the Bullet simulator (hexapod_sim) in one process, lockstep at 1 kHz without ROS. Holds the closed-loop harness library, its tuning tool hexapod_closed_loop, the closed-loop test, the rostests that run the controller nodelet against bullet_sim, and the benchmarks that need both (closed_loop_bench: in-process and ROS lockstep real-time factors, with the lockstep_probe node and launch/lockstep_bench.launch). The one package that may depend on both the controller and the simulator.</description>
  <maintainer email="hexapod@example.org">Hexapod stack maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>hexapod_msgs</depend>
  <depend>hexapod_description</depend>
  <depend>hexapod_control</depend>
  <depend>hexapod_sim</depend>
  <depend>hexapod_perception</depend>
  <depend>hexapod_planner</depend>
  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>eigen</depend>
  <exec_depend>nodelet</exec_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
</package>
