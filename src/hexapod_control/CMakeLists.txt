cmake_minimum_required(VERSION 3.16)
project(hexapod_control)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS hexapod_msgs hexapod_description std_msgs geometry_msgs
  roscpp roslib nodelet pluginlib sensor_msgs nav_msgs visualization_msgs angles tf2_eigen tf2_ros
  diagnostic_msgs diagnostic_updater)
find_package(Eigen3 REQUIRED)
# eiquadprog: PyPI C++ wheel (LGPL-3, linked dynamically) in build/third_party/cmeel.prefix, see
# src/launch_configs/setup/pip-packages.txt; scripts/env.sh puts that prefix on CMAKE_PREFIX_PATH.
find_package(eiquadprog 1.3 REQUIRED
  HINTS ${CMAKE_CURRENT_SOURCE_DIR}/../../build/third_party/cmeel.prefix)
find_package(NLopt REQUIRED)
get_target_property(EIQUADPROG_LIBRARY eiquadprog::eiquadprog IMPORTED_LOCATION_RELEASE)
get_filename_component(EIQUADPROG_LIBDIR "${EIQUADPROG_LIBRARY}" DIRECTORY)
# The wheel's library is not in a system path: keep its directory in the rpath of everything we build/install.
set(CMAKE_INSTALL_RPATH "${EIQUADPROG_LIBDIR}")
set(CMAKE_BUILD_RPATH "${EIQUADPROG_LIBDIR}")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH TRUE)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS hexapod_msgs hexapod_description std_msgs geometry_msgs roscpp nodelet sensor_msgs nav_msgs
    visualization_msgs tf2_ros diagnostic_msgs diagnostic_updater
  DEPENDS EIGEN3)

# ---- ROS-free core --------------------------------------------------------------------------------
add_library(${PROJECT_NAME}_core
  src/leg_kinematics.cpp
  src/gait_scheduler.cpp
  src/foothold_preplanner.cpp
  src/swing_trajectory.cpp
  src/qp_solver.cpp
  src/balance_controller.cpp
  src/body_trajectory.cpp
  src/joint_command.cpp
  src/contact_detector.cpp
  src/state_estimator.cpp
  src/controller.cpp)
target_include_directories(${PROJECT_NAME}_core PUBLIC include ${EIGEN3_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})
# The core needs only hexapod_description's library (no roscpp): hexapod_description_LIBRARIES, set by
# find_package(catkin COMPONENTS hexapod_description), holds hexapod_description_core (a target in catkin_make).
target_link_libraries(${PROJECT_NAME}_core PUBLIC ${hexapod_description_LIBRARIES}
  PRIVATE eiquadprog::eiquadprog NLopt::nlopt)

# ---- ROS layer: the nodelet --------------------------------------------------------------------------
add_library(${PROJECT_NAME}_nodelet src/nodelets/tripod_controller_nodelet.cpp)
target_include_directories(${PROJECT_NAME}_nodelet BEFORE PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelet ${catkin_EXPORTED_TARGETS})

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---- benchmark of the core (tick, QP); the closed-loop figures are hexapod_integration's ---------------
get_filename_component(HEXAPOD_DESCRIPTION_SHARE "${hexapod_description_DIR}/.." ABSOLUTE)
add_executable(hexapod_control_bench bench/control_bench.cpp)
target_link_libraries(hexapod_control_bench ${PROJECT_NAME}_core)
target_compile_definitions(hexapod_control_bench PRIVATE HEXAPOD_DESCRIPTION_DIR="${HEXAPOD_DESCRIPTION_SHARE}")
install(TARGETS hexapod_control_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# the state estimator's update time on a synthetic walk
add_executable(hexapod_estimation_bench bench/estimation_bench.cpp)
target_link_libraries(hexapod_estimation_bench ${PROJECT_NAME}_core)
target_compile_definitions(hexapod_estimation_bench PRIVATE HEXAPOD_DESCRIPTION_DIR="${HEXAPOD_DESCRIPTION_SHARE}")
install(TARGETS hexapod_estimation_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---- tests ----------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  foreach(t kinematics gait foothold swing balance controller contact_detector estimator)
    catkin_add_gtest(${PROJECT_NAME}_${t}_test test/${t}_test.cpp)
    target_link_libraries(${PROJECT_NAME}_${t}_test ${PROJECT_NAME}_core NLopt::nlopt gtest_main)
    target_compile_definitions(${PROJECT_NAME}_${t}_test PRIVATE
      HEXAPOD_DESCRIPTION_DIR="${HEXAPOD_DESCRIPTION_SHARE}")
  endforeach()
  find_package(rostest REQUIRED)
  add_rostest_gtest(${PROJECT_NAME}_bad_input_rostest test/control_bad_input.test test/control_bad_input_rostest.cpp)
  target_include_directories(${PROJECT_NAME}_bad_input_rostest BEFORE PRIVATE include ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_bad_input_rostest ${PROJECT_NAME}_core ${catkin_LIBRARIES} gtest)
  add_dependencies(${PROJECT_NAME}_bad_input_rostest ${catkin_EXPORTED_TARGETS})
endif()
