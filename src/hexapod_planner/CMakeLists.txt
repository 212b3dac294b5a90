cmake_minimum_required(VERSION 3.16)
project(hexapod_planner)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  hexapod_msgs hexapod_description std_msgs geometry_msgs nav_msgs visualization_msgs diagnostic_msgs diagnostic_updater
  tf2_eigen roscpp nodelet pluginlib)
find_package(Eigen3 REQUIRED)
find_package(NLopt REQUIRED)  # Debian libnlopt-cxx-dev: imported target NLopt::nlopt_cxx

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS hexapod_msgs hexapod_description std_msgs geometry_msgs nav_msgs visualization_msgs diagnostic_msgs
    diagnostic_updater tf2_eigen roscpp nodelet pluginlib
  DEPENDS EIGEN3)

# ---------------------------------------------------------------- ROS-free core (Eigen, NLopt, hexapod_description's grid)
add_library(${PROJECT_NAME}_core
  src/ndci_costmap.cpp
  src/foothold_optimizer.cpp
  src/solvers.cpp
  src/synthetic_terrain.cpp)
target_include_directories(${PROJECT_NAME}_core PUBLIC include ${hexapod_description_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
# libnlopt-cxx-dev ships two CMake packages named NLopt (targets NLopt::nlopt and NLopt::nlopt_cxx);
# both libraries export the C API used here (nlopt.h), so link whichever was found.
if(TARGET NLopt::nlopt_cxx)
  target_link_libraries(${PROJECT_NAME}_core PRIVATE NLopt::nlopt_cxx)
else()
  target_link_libraries(${PROJECT_NAME}_core PRIVATE NLopt::nlopt)
endif()

# ---------------------------------------------------------------- ROS layer (nodelet)
add_library(${PROJECT_NAME}_nodelet src/nodelets/foothold_planner_nodelet.cpp src/ros/conversions.cpp)
target_include_directories(${PROJECT_NAME}_nodelet PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelet ${catkin_EXPORTED_TARGETS})

# ---------------------------------------------------------------- benchmark
# The bench compares the production solvers with NLopt's other algorithms (bench/compared_solvers.h) and the
# grid oracle of the tests (test/grid_oracle.h).
add_executable(${PROJECT_NAME}_bench bench/planner_bench.cpp)
target_include_directories(${PROJECT_NAME}_bench PRIVATE bench test)
target_link_libraries(${PROJECT_NAME}_bench ${PROJECT_NAME}_core)
# Runs from install/lib/<pkg>/ without a sourced environment (make bench).
set_target_properties(${PROJECT_NAME}_bench PROPERTIES
  INSTALL_RPATH "${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_LIB_DESTINATION}" INSTALL_RPATH_USE_LINK_PATH TRUE)

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS ${PROJECT_NAME}_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---------------------------------------------------------------- tests
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(${PROJECT_NAME}_ndci_costmap_test test/ndci_costmap_test.cpp)
  target_link_libraries(${PROJECT_NAME}_ndci_costmap_test ${PROJECT_NAME}_core gtest_main)
  catkin_add_gtest(${PROJECT_NAME}_foothold_optimizer_test test/foothold_optimizer_test.cpp)
  target_include_directories(${PROJECT_NAME}_foothold_optimizer_test PRIVATE bench test)
  target_link_libraries(${PROJECT_NAME}_foothold_optimizer_test ${PROJECT_NAME}_core gtest_main)

  catkin_add_gtest(${PROJECT_NAME}_conversions_test test/conversions_test.cpp)
  target_include_directories(${PROJECT_NAME}_conversions_test PRIVATE include ${catkin_INCLUDE_DIRS}
   )
  target_link_libraries(${PROJECT_NAME}_conversions_test ${PROJECT_NAME}_nodelet ${catkin_LIBRARIES} gtest_main)
  add_dependencies(${PROJECT_NAME}_conversions_test ${catkin_EXPORTED_TARGETS})

  add_rostest_gtest(${PROJECT_NAME}_nodelet_rostest test/planner_nodelet.test test/planner_nodelet_rostest.cpp)
  target_include_directories(${PROJECT_NAME}_nodelet_rostest PRIVATE include ${catkin_INCLUDE_DIRS}
   )
  target_link_libraries(${PROJECT_NAME}_nodelet_rostest ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelet
    ${catkin_LIBRARIES} gtest)
  add_dependencies(${PROJECT_NAME}_nodelet_rostest ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_nodelet)
endif()
