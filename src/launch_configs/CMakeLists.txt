cmake_minimum_required(VERSION 3.16)
project(launch_configs)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

set(STACK_PACKAGES roscpp std_msgs geometry_msgs hexapod_msgs hexapod_description hexapod_perception hexapod_planner
    hexapod_control hexapod_sim hexapod_integration nav_msgs tf2_eigen tf2_ros)
find_package(catkin REQUIRED COMPONENTS ${STACK_PACKAGES})
catkin_package(INCLUDE_DIRS include CATKIN_DEPENDS ${STACK_PACKAGES})

find_package(Eigen3 REQUIRED)
# include/launch_configs/estimation_metrics.h: the ROS-free estimator and map error metrics of a run.
include_directories(include ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

# The deterministic lockstep mode (ROS-free): one walking run on the simulated timeline of the in-process
# closed loop (hexapod_integration's harness and PerceptionTimeline), and its ROS node (parameters).
add_library(${PROJECT_NAME}_walk src/walk_run.cpp)
target_include_directories(${PROJECT_NAME}_walk PUBLIC include ${EIGEN3_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_walk PUBLIC ${hexapod_integration_LIBRARIES})
add_dependencies(${PROJECT_NAME}_walk ${catkin_EXPORTED_TARGETS})
add_executable(deterministic_walk src/deterministic_walk_node.cpp)
target_link_libraries(deterministic_walk ${PROJECT_NAME}_walk ${catkin_LIBRARIES})
install(TARGETS ${PROJECT_NAME}_walk deterministic_walk
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Drives one walking run and records its ground-truth metrics (hexapod_sim/walk_metrics.h).
add_executable(walk_experiment src/walk_experiment_node.cpp)
target_link_libraries(walk_experiment ${catkin_LIBRARIES})
add_dependencies(walk_experiment ${catkin_EXPORTED_TARGETS})
install(TARGETS walk_experiment RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(DIRECTORY launch rviz config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY include/launch_configs/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(PROGRAMS scripts/snapshot.sh scripts/experiment_bench DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # Every #include of another package is declared in the including package's package.xml.
  # catkin's run_tests.py runs each COMMAND element as one shell command line, so this is one string.
  catkin_run_tests_target(check package_deps check-package_deps.xml
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_package_deps.py ${CMAKE_CURRENT_SOURCE_DIR}/.. --xunit ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/check-package_deps.xml --doc ${CMAKE_CURRENT_SOURCE_DIR}/../../docs/architecture.md")
  find_package(rostest REQUIRED)
  catkin_add_gtest(launch_configs_walk_metrics_test test/walk_metrics_test.cpp)
  target_link_libraries(launch_configs_walk_metrics_test ${catkin_LIBRARIES} gtest_main)
  catkin_add_gtest(launch_configs_estimation_metrics_test test/estimation_metrics_test.cpp)
  target_link_libraries(launch_configs_estimation_metrics_test ${catkin_LIBRARIES} gtest_main)
  # walk_experiment against a scripted robot with known estimator and map errors
  add_rostest_gtest(launch_configs_walk_experiment_rostest test/walk_experiment_node.test test/walk_experiment_rostest.cpp)
  target_link_libraries(launch_configs_walk_experiment_rostest ${catkin_LIBRARIES})
  add_dependencies(launch_configs_walk_experiment_rostest walk_experiment ${catkin_EXPORTED_TARGETS})
  # walk_experiment decides on stamps: a scripted robot at 20x real time that obeys /cmd_vel late
  add_rostest_gtest(launch_configs_walk_experiment_timeline_rostest test/walk_experiment_timeline.test
    test/walk_experiment_timeline_rostest.cpp)
  target_link_libraries(launch_configs_walk_experiment_timeline_rostest ${catkin_LIBRARIES})
  add_dependencies(launch_configs_walk_experiment_timeline_rostest walk_experiment ${catkin_EXPORTED_TARGETS})
  # the deterministic lockstep mode through roslaunch: the same run twice, and the walk's end
  catkin_add_gtest(launch_configs_determinism_test test/determinism_test.cpp TIMEOUT 900)
  target_link_libraries(launch_configs_determinism_test gtest_main)
  get_filename_component(HEXAPOD_SIM_SHARE "${hexapod_sim_DIR}/.." ABSOLUTE)
  target_compile_definitions(launch_configs_determinism_test PRIVATE HEXAPOD_SIM_SHARE_DEFAULT="${HEXAPOD_SIM_SHARE}")
  add_dependencies(launch_configs_determinism_test deterministic_walk)
  # issue #11's terrain families, one moderate course each, deterministic mode
  catkin_add_gtest(launch_configs_terrain_families_test test/terrain_families_test.cpp TIMEOUT 900)
  target_link_libraries(launch_configs_terrain_families_test gtest_main)
  target_compile_definitions(launch_configs_terrain_families_test PRIVATE HEXAPOD_SIM_SHARE_DEFAULT="${HEXAPOD_SIM_SHARE}")
  add_dependencies(launch_configs_terrain_families_test deterministic_walk)
  add_rostest_gtest(launch_configs_msg_roundtrip_rostest test/msg_roundtrip.test test/msg_roundtrip_rostest.cpp)
  target_link_libraries(launch_configs_msg_roundtrip_rostest ${catkin_LIBRARIES})
  add_dependencies(launch_configs_msg_roundtrip_rostest ${catkin_EXPORTED_TARGETS})

  # Full stack on the simulator (one test executable, two scenarios).
  add_executable(launch_configs_stack_rostest EXCLUDE_FROM_ALL test/stack_rostest.cpp)
  target_link_libraries(launch_configs_stack_rostest ${catkin_LIBRARIES} ${GTEST_LIBRARIES})
  add_dependencies(tests launch_configs_stack_rostest)
  add_rostest(test/stack_blind_flat.test DEPENDENCIES launch_configs_stack_rostest)
  add_rostest(test/stack_perceptive_strips.test DEPENDENCIES launch_configs_stack_rostest)

  # The experiment runner (scripts/experiment.py): its run list, launch args and merge on synthetic runs, then
  # two short runs of the stack with --jobs 2 merged into one results.json.
  catkin_run_tests_target(experiment runner check-experiment_runner.xml
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/experiment_runner_test.py --xunit ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/check-experiment_runner.xml")
endif()
