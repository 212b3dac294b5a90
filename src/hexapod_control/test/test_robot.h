// Loads the real robot description for the tests.
#pragma once

#include <hexapod_description/robot_description.h>

#include <string>

namespace hexapod_control::test {

inline const hexapod_description::RobotDescription& robot() {
  static const hexapod_description::RobotDescription r = hexapod_description::loadRobotDescription(
      std::string(HEXAPOD_DESCRIPTION_DIR) + "/urdf/hexapod.urdf",
      std::string(HEXAPOD_DESCRIPTION_DIR) + "/config/robot.yaml");
  return r;
}

}  // namespace hexapod_control::test
