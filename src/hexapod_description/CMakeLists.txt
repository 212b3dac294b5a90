cmake_minimum_required(VERSION 3.16)
project(hexapod_description)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

# roscpp, hexapod_msgs, sensor_msgs, tf2_msgs: only for the stance publisher and the header-only ros/ helpers.
find_package(catkin REQUIRED COMPONENTS roscpp hexapod_msgs sensor_msgs geometry_msgs tf2_msgs)
find_package(Eigen3 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS hexapod_msgs
  DEPENDS EIGEN3 urdfdom YAML_CPP)

# ROS-free core: URDF + robot.yaml loader, stance IK; header-only grid.h, validation.h, robot_types.h,
# statistics.h. The ros/ headers (param reader, grid <-> message) are header-only too.
add_library(${PROJECT_NAME}_core src/robot_description.cpp)
target_include_directories(${PROJECT_NAME}_core PUBLIC include ${EIGEN3_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_core PUBLIC ${urdfdom_LIBRARIES} yaml-cpp)

# ROS layer: the stance publisher for display.launch.
add_executable(stance_joint_state_publisher src/nodes/stance_joint_state_publisher.cpp)
target_include_directories(stance_joint_state_publisher BEFORE PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(stance_joint_state_publisher ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(stance_joint_state_publisher ${catkin_EXPORTED_TARGETS})

install(TARGETS ${PROJECT_NAME}_core stance_joint_state_publisher
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY urdf config launch rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/generate_urdf.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_urdf_test test/urdf_test.cpp)
  target_link_libraries(${PROJECT_NAME}_urdf_test ${PROJECT_NAME}_core gtest_main)
  target_compile_definitions(${PROJECT_NAME}_urdf_test PRIVATE
    HEXAPOD_DESCRIPTION_DIR="${CMAKE_CURRENT_SOURCE_DIR}" PYTHON3="/usr/bin/python3")
  catkin_add_gtest(${PROJECT_NAME}_core_test test/core_test.cpp)
  target_link_libraries(${PROJECT_NAME}_core_test ${PROJECT_NAME}_core gtest_main)
  target_compile_definitions(${PROJECT_NAME}_core_test PRIVATE HEXAPOD_DESCRIPTION_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
