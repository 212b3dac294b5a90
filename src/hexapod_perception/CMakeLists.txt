cmake_minimum_required(VERSION 3.16)
project(hexapod_perception)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  message_generation std_msgs geometry_msgs sensor_msgs nav_msgs visualization_msgs diagnostic_msgs
  std_srvs roscpp nodelet pluginlib tf2 tf2_ros tf2_eigen message_filters)
find_package(Eigen3 REQUIRED)
find_package(octomap REQUIRED)
find_package(PCL REQUIRED COMPONENTS common filters)
find_package(Threads REQUIRED)

add_message_files(FILES ElevationMap.msg)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelets
  CATKIN_DEPENDS message_runtime std_msgs geometry_msgs sensor_msgs nav_msgs visualization_msgs
                 diagnostic_msgs std_srvs roscpp nodelet pluginlib tf2 tf2_ros tf2_eigen message_filters
  DEPENDS EIGEN3 OCTOMAP PCL)

# ROS-free core: PCL filter chain, bounded OctoMap with clipped free-space carving, elevation + edges.
add_library(${PROJECT_NAME}_core
  src/cloud_filter.cpp src/terrain_map.cpp src/elevation_grid.cpp src/cloud_fusion.cpp)
target_include_directories(${PROJECT_NAME}_core PUBLIC include ${EIGEN3_INCLUDE_DIR}
  ${OCTOMAP_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS})
target_compile_definitions(${PROJECT_NAME}_core PUBLIC ${PCL_DEFINITIONS})
target_link_libraries(${PROJECT_NAME}_core PUBLIC ${OCTOMAP_LIBRARIES} ${PCL_COMMON_LIBRARIES}
  ${PCL_FILTERS_LIBRARIES})

install(TARGETS ${PROJECT_NAME}_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_core_test test/perception_core_test.cpp)
  target_include_directories(${PROJECT_NAME}_core_test PRIVATE test)
  target_link_libraries(${PROJECT_NAME}_core_test ${PROJECT_NAME}_core gtest_main)
endif()
