cmake_minimum_required(VERSION 3.16)
project(hexapod_integration)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS hexapod_msgs hexapod_description hexapod_control hexapod_sim
  hexapod_perception hexapod_planner roscpp roslib geometry_msgs nav_msgs)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_harness
  CATKIN_DEPENDS hexapod_description hexapod_control hexapod_sim hexapod_perception hexapod_planner
  DEPENDS EIGEN3)

# Share directories (URDF, robot.yaml, terrains): the source tree in a devel space, the install space else.
foreach(pkg hexapod_description hexapod_sim)
  if(${pkg}_SOURCE_PREFIX)
    set(${pkg}_SHARE ${${pkg}_SOURCE_PREFIX})
  else()
    get_filename_component(${pkg}_SHARE "${${pkg}_DIR}/.." ABSOLUTE)
  endif()
endforeach()
set(SHARE_DEFINITIONS HEXAPOD_DESCRIPTION_DIR="${hexapod_description_SHARE}"
  HEXAPOD_SIM_TERRAIN_DIR="${hexapod_sim_SHARE}/config/terrains")

# ---- ROS-free closed loop: controller core + simulator core in one process, and (the deterministic
# lockstep mode) the perception and planner cores as events on the simulated timeline --------------------
add_library(${PROJECT_NAME}_harness src/closed_loop_harness.cpp src/perception_timeline.cpp)
target_include_directories(${PROJECT_NAME}_harness PUBLIC include ${EIGEN3_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})
# hexapod_control_core and hexapod_sim_core only (no roscpp): the cores' entries of catkin's library lists
target_link_libraries(${PROJECT_NAME}_harness PUBLIC ${hexapod_control_LIBRARIES} ${hexapod_sim_LIBRARIES}
  ${hexapod_perception_LIBRARIES} ${hexapod_planner_LIBRARIES} pthread)
add_dependencies(${PROJECT_NAME}_harness ${catkin_EXPORTED_TARGETS})

add_executable(hexapod_closed_loop tools/closed_loop_main.cpp)
target_link_libraries(hexapod_closed_loop ${PROJECT_NAME}_harness)
target_compile_definitions(hexapod_closed_loop PRIVATE ${SHARE_DEFINITIONS})

# ---- ROS tool: the lockstep probe of launch/lockstep_bench.launch -------------------------------------
add_executable(lockstep_probe tools/lockstep_probe.cpp)
target_include_directories(lockstep_probe BEFORE PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(lockstep_probe ${catkin_LIBRARIES})

# ---- benchmark: closed loop in-process and the ROS lockstep loop ---------------------------------------
add_executable(closed_loop_bench bench/closed_loop_bench.cpp)
target_link_libraries(closed_loop_bench ${PROJECT_NAME}_harness)
target_compile_definitions(closed_loop_bench PRIVATE ${SHARE_DEFINITIONS})

install(TARGETS ${PROJECT_NAME}_harness
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS hexapod_closed_loop lockstep_probe closed_loop_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---- tests --------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_closed_loop_test test/closed_loop_test.cpp TIMEOUT 600)
  target_link_libraries(${PROJECT_NAME}_closed_loop_test ${PROJECT_NAME}_harness gtest_main)
  target_compile_definitions(${PROJECT_NAME}_closed_loop_test PRIVATE ${SHARE_DEFINITIONS})

  catkin_add_gtest(${PROJECT_NAME}_perception_timeline_test test/perception_timeline_test.cpp TIMEOUT 600)
  target_link_libraries(${PROJECT_NAME}_perception_timeline_test ${PROJECT_NAME}_harness gtest_main)
  target_compile_definitions(${PROJECT_NAME}_perception_timeline_test PRIVATE ${SHARE_DEFINITIONS})

  # the controller nodelet against the simulator nodelet (bullet_sim) in lockstep
  find_package(rostest REQUIRED)
  add_rostest_gtest(control_sim_rostest test/control_sim.test test/control_sim_rostest.cpp)
  target_include_directories(control_sim_rostest BEFORE PRIVATE include ${catkin_INCLUDE_DIRS})
  target_link_libraries(control_sim_rostest ${catkin_LIBRARIES} gtest)
  add_dependencies(control_sim_rostest ${catkin_EXPORTED_TARGETS})
  add_rostest(test/control_sim_sensor_topics.test DEPENDENCIES control_sim_rostest)
  add_rostest_gtest(control_strips_rostest test/control_strips.test test/control_strips_rostest.cpp)
  target_include_directories(control_strips_rostest BEFORE PRIVATE include ${catkin_INCLUDE_DIRS})
  target_link_libraries(control_strips_rostest ${catkin_LIBRARIES} gtest)
  add_dependencies(control_strips_rostest ${catkin_EXPORTED_TARGETS})
endif()
