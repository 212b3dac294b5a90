cmake_minimum_required(VERSION 3.16)
project(launch_configs)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS std_msgs geometry_msgs hexapod_description hexapod_perception hexapod_planner hexapod_control hexapod_sim)

catkin_package(CATKIN_DEPENDS std_msgs geometry_msgs hexapod_description hexapod_perception hexapod_planner hexapod_control hexapod_sim)
