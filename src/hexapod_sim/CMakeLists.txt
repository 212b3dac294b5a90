cmake_minimum_required(VERSION 3.16)
project(hexapod_sim)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS hexapod_msgs std_msgs geometry_msgs hexapod_description
  roscpp nodelet pluginlib rosgraph_msgs sensor_msgs nav_msgs visualization_msgs tf2_ros tf2_eigen)
find_package(Eigen3 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED bullet-float64)
find_package(embree 3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS hexapod_msgs std_msgs geometry_msgs hexapod_description
  DEPENDS EIGEN3 urdfdom YAML_CPP)

# ROS-free core: URDF -> btMultiBody, actuators, terrain, contacts, IMU, depth camera.
add_library(${PROJECT_NAME}_core src/simulator.cpp src/sensor_model.cpp src/terrain.cpp src/depth_camera.cpp)
target_include_directories(${PROJECT_NAME}_core PUBLIC include ${EIGEN3_INCLUDE_DIRS} ${hexapod_description_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS}
  )
target_include_directories(${PROJECT_NAME}_core SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_compile_definitions(${PROJECT_NAME}_core PRIVATE BT_USE_DOUBLE_PRECISION)
target_link_libraries(${PROJECT_NAME}_core PUBLIC ${hexapod_description_LIBRARIES} ${urdfdom_LIBRARIES} yaml-cpp
  PRIVATE ${BULLET_LIBRARIES} embree)

# ROS layer: the simulator nodelet, and the bullet_sim executable that runs it as a plain node
add_library(${PROJECT_NAME}_nodelet src/nodelets/bullet_sim_nodelet.cpp)
target_include_directories(${PROJECT_NAME}_nodelet BEFORE PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelet ${catkin_EXPORTED_TARGETS})
add_executable(bullet_sim src/node/bullet_sim_node.cpp)
target_include_directories(bullet_sim PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(bullet_sim ${catkin_LIBRARIES})

# benchmarks
add_executable(sim_bench bench/sim_bench.cpp)
target_link_libraries(sim_bench ${PROJECT_NAME}_core)
target_compile_definitions(sim_bench PRIVATE HEXAPOD_SIM_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS bullet_sim sim_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  foreach(t simulator terrain camera sensor_model)
    catkin_add_gtest(${PROJECT_NAME}_${t}_test test/${t}_test.cpp)
    target_link_libraries(${PROJECT_NAME}_${t}_test ${PROJECT_NAME}_core gtest_main)
    target_compile_definitions(${PROJECT_NAME}_${t}_test PRIVATE HEXAPOD_SIM_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endforeach()
  add_rostest_gtest(${PROJECT_NAME}_node_rostest test/bullet_sim.test test/bullet_sim_rostest.cpp)
  target_link_libraries(${PROJECT_NAME}_node_rostest ${PROJECT_NAME}_core ${catkin_LIBRARIES} gtest_main)
  add_dependencies(${PROJECT_NAME}_node_rostest ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_nodelet)
  add_rostest_gtest(${PROJECT_NAME}_lockstep_rostest test/bullet_sim_lockstep.test test/bullet_sim_lockstep_rostest.cpp)
  target_link_libraries(${PROJECT_NAME}_lockstep_rostest ${PROJECT_NAME}_core ${catkin_LIBRARIES} gtest_main)
  add_dependencies(${PROJECT_NAME}_lockstep_rostest ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_nodelet)
  add_rostest(test/bullet_sim_lockstep_capped.test DEPENDENCIES ${PROJECT_NAME}_lockstep_rostest)
  add_rostest(test/bullet_sim_ideal.test DEPENDENCIES ${PROJECT_NAME}_node_rostest)
endif()
