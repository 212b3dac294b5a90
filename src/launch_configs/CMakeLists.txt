cmake_minimum_required(VERSION 3.16)
project(launch_configs)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

set(STACK_PACKAGES roscpp std_msgs geometry_msgs hexapod_description hexapod_perception hexapod_planner
    hexapod_control hexapod_sim)
find_package(catkin REQUIRED COMPONENTS ${STACK_PACKAGES})
catkin_package(CATKIN_DEPENDS ${STACK_PACKAGES})

install(DIRECTORY launch rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(PROGRAMS scripts/snapshot.sh DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  include_directories(${catkin_INCLUDE_DIRS})
  add_rostest_gtest(launch_configs_msg_roundtrip_rostest test/msg_roundtrip.test test/msg_roundtrip_rostest.cpp)
  target_link_libraries(launch_configs_msg_roundtrip_rostest ${catkin_LIBRARIES})
  add_dependencies(launch_configs_msg_roundtrip_rostest ${catkin_EXPORTED_TARGETS})
endif()
