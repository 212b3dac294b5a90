cmake_minimum_required(VERSION 3.16)
project(hexapod_perception)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  hexapod_msgs hexapod_description std_msgs geometry_msgs sensor_msgs nav_msgs visualization_msgs diagnostic_msgs
  diagnostic_updater std_srvs roscpp roslib nodelet pluginlib tf2 tf2_ros tf2_eigen message_filters)
find_package(Eigen3 REQUIRED)
find_package(octomap REQUIRED)
find_package(PCL REQUIRED COMPONENTS common filters)
find_package(Threads REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS hexapod_msgs hexapod_description std_msgs geometry_msgs sensor_msgs nav_msgs visualization_msgs
                 diagnostic_msgs diagnostic_updater std_srvs roscpp roslib nodelet pluginlib tf2 tf2_ros tf2_eigen message_filters
  DEPENDS EIGEN3 OCTOMAP PCL)

# ROS-free core: PCL filter chain, bounded OctoMap with clipped free-space carving, elevation + edges.
add_library(${PROJECT_NAME}_core
  src/cloud_filter.cpp src/terrain_map.cpp src/elevation_grid.cpp src/cloud_fusion.cpp
  src/elevation_mapper.cpp)
# hexapod_description: its header-only validation.h (ParameterError) only, no library, no roscpp.
target_include_directories(${PROJECT_NAME}_core PUBLIC include ${hexapod_description_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR}
  ${OCTOMAP_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS})
target_compile_definitions(${PROJECT_NAME}_core PUBLIC ${PCL_DEFINITIONS})
target_link_libraries(${PROJECT_NAME}_core PUBLIC ${OCTOMAP_LIBRARIES} ${PCL_COMMON_LIBRARIES}
  ${PCL_FILTERS_LIBRARIES})

install(TARGETS ${PROJECT_NAME}_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

# ROS layer: ElevationMappingNodelet, the one nodelet over the core's ElevationMapper.
add_library(${PROJECT_NAME}_nodelets src/nodelets/elevation_mapping_nodelet.cpp)
target_include_directories(${PROJECT_NAME}_nodelets PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelets ${catkin_EXPORTED_TARGETS})
install(TARGETS ${PROJECT_NAME}_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_core_test test/perception_core_test.cpp)
  target_include_directories(${PROJECT_NAME}_core_test PRIVATE test)
  target_link_libraries(${PROJECT_NAME}_core_test ${PROJECT_NAME}_core gtest_main)

  catkin_add_gtest(${PROJECT_NAME}_cloud_conversions_test test/cloud_conversions_test.cpp)
  target_include_directories(${PROJECT_NAME}_cloud_conversions_test BEFORE PRIVATE include ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_cloud_conversions_test ${PROJECT_NAME}_core ${catkin_LIBRARIES} gtest_main)

  find_package(rostest REQUIRED)
  add_rostest_gtest(${PROJECT_NAME}_faults_rostest test/perception_faults.test test/perception_faults_rostest.cpp)
  target_include_directories(${PROJECT_NAME}_faults_rostest BEFORE PRIVATE include test ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_faults_rostest ${PROJECT_NAME}_core ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_faults_rostest ${catkin_EXPORTED_TARGETS})

  # Simulator rostest: hexapod_sim (bullet_sim, loadTerrainFile/exportHeightGrid in hexapod_sim_core)
  # is a test dependency only; the perception libraries do not depend on the simulator.
  find_package(hexapod_sim REQUIRED)
  add_rostest_gtest(${PROJECT_NAME}_sim_rostest test/perception_sim.test test/perception_sim_rostest.cpp)
  target_include_directories(${PROJECT_NAME}_sim_rostest BEFORE PRIVATE include ${hexapod_sim_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_sim_rostest ${hexapod_sim_LIBRARIES} ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_sim_rostest ${catkin_EXPORTED_TARGETS})
  add_rostest(test/perception_sim_noise.test DEPENDENCIES ${PROJECT_NAME}_sim_rostest)
  add_rostest(test/perception_sim_standalone.test DEPENDENCIES ${PROJECT_NAME}_sim_rostest)

  # make bench-anchors (src/launch_configs/scripts/bench_anchors.sh): the recorded walk played to one
  # pipeline over ROS (ours or elevation_mapping); the simulator renders the clouds and the truth, so
  # like the simulator rostest it is built with the tests (hexapod_sim is a test dependency only).
  find_package(topic_tools REQUIRED)
  find_package(tf2_msgs REQUIRED)
  add_executable(${PROJECT_NAME}_anchors test/anchors_player.cpp)
  target_include_directories(${PROJECT_NAME}_anchors BEFORE PRIVATE ${hexapod_sim_INCLUDE_DIRS} ${topic_tools_INCLUDE_DIRS}
    ${tf2_msgs_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_anchors ${hexapod_sim_LIBRARIES} ${topic_tools_LIBRARIES} ${catkin_LIBRARIES}
    Threads::Threads)
  add_dependencies(${PROJECT_NAME}_anchors ${catkin_EXPORTED_TARGETS})
  install(TARGETS ${PROJECT_NAME}_anchors RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

add_executable(${PROJECT_NAME}_bench bench/perception_bench.cpp)
# test/support: scene, camera, OctoMap reference; catkin: the nodelet's PointCloud2 unpacking (ros/cloud_conversions.h).
target_include_directories(${PROJECT_NAME}_bench BEFORE PRIVATE include test ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_bench ${PROJECT_NAME}_core ${catkin_LIBRARIES} Threads::Threads)
add_dependencies(${PROJECT_NAME}_bench ${catkin_EXPORTED_TARGETS})
install(TARGETS ${PROJECT_NAME}_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(FILES bench/elevation_mapping_hexapod.yaml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/bench)
