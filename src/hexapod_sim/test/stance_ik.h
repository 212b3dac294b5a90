// Standing command for the rostests: joint angles of the stack's nominal stance (hip yaw 0, foot
// 0.24 m out from the hip yaw axis along the mounting direction, 0.23 m below the hip) by a small
// planar two-link IK written here, independent of the simulator's own helper.
#pragma once

#include <hexapod_msgs/JointCommand.h>
#include <hexapod_description/robot_description.h>

#include <cmath>

namespace hexapod_sim_test {

inline hexapod_msgs::JointCommand standingCommand(const hexapod_description::RobotDescription& desc,
                                                         double kp = 200.0, double kd = 4.0, double reach = 0.24,
                                                         double depth = 0.23) {
  hexapod_msgs::JointCommand c;
  c.name = desc.jointNames();
  for (const auto& leg : desc.legs) {
    const double coxa = leg.joints[1].origin.translation().norm();
    const double thigh = leg.joints[2].origin.translation().norm();
    const double shank = leg.shank_to_foot.translation().norm();
    // foot relative to the thigh pitch axis, in the leg's vertical plane (x out, z up)
    const double x = reach - coxa, z = -depth;
    const double r2 = x * x + z * z;
    const double knee = std::acos((thigh * thigh + shank * shank - r2) / (2 * thigh * shank));  // interior angle
    const double shank_angle = -(M_PI - knee);  // knee up: negative about the -y axis
    const double alpha = std::atan2(z, x);
    const double beta = std::acos((thigh * thigh + r2 - shank * shank) / (2 * thigh * std::sqrt(r2)));
    const double thigh_angle = alpha + beta;  // thigh raised above the hip-foot line
    for (double q : {0.0, thigh_angle, shank_angle}) {
      c.position.push_back(q);
      c.velocity.push_back(0.0);
      c.effort.push_back(0.0);
      c.kp.push_back(kp);
      c.kd.push_back(kd);
    }
  }
  return c;
}

}  // namespace hexapod_sim_test
