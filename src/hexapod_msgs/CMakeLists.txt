cmake_minimum_required(VERSION 3.16)
project(hexapod_msgs)

# Messages and services only (no code): every package of the stack depends on this one.
find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs sensor_msgs)

add_message_files(FILES
  ElevationMap.msg
  FootContact.msg
  FootContactArray.msg
  FootholdPlan.msg
  FootholdRequest.msg
  GaitState.msg
  JointCommand.msg
  LowState.msg)
add_service_files(FILES LoadTerrain.srv ResetRobot.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs sensor_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs sensor_msgs)
