// Shared helpers of the hexapod_sim gtests.
#pragma once

#include <hexapod_description/robot_description.h>
#include <hexapod_description/validation.h>
#include <hexapod_sim/simulator.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

namespace hexapod_sim_test {

inline std::string descriptionDir() { return std::string(HEXAPOD_SIM_DIR) + "/../hexapod_description"; }
inline std::string urdfPath() { return descriptionDir() + "/urdf/hexapod.urdf"; }
inline std::string robotYaml() { return descriptionDir() + "/config/robot.yaml"; }
inline hexapod_description::RobotDescription loadDesc() {
  return hexapod_description::loadRobotDescription(urdfPath(), robotYaml());
}
inline std::string terrainPath(const std::string& name) {
  return std::string(HEXAPOD_SIM_DIR) + "/config/terrains/" + name + ".yaml";
}

/// Runs `f`: "<name> = <value>" of the hexapod_description::ParameterError it throws, or "accepted".
template <typename F>
std::string rejectedParameter(F&& f) {
  try {
    f();
  } catch (const hexapod_description::ParameterError& e) {
    return e.name() + " = " + e.value();
  }
  return "accepted";
}

/// Writes `text` to a unique temporary file and returns its path.
inline std::string writeTemp(const std::string& text, const std::string& suffix) {
  static int counter = 0;
  const std::string path = "/tmp/hexapod_sim_test_" + std::to_string(getpid()) + "_" + std::to_string(counter++) + suffix;
  std::ofstream(path) << text;
  return path;
}

/// A single rigid box link (optionally with sphere feet welded under its corners).
inline std::string boxUrdf(double sx, double sy, double sz, double mass, bool sphere_feet = false, double foot_r = 0.02) {
  auto inertia = [&](double m, double a, double b, double c) {
    return "<inertia ixx='" + std::to_string(m * (b * b + c * c) / 12) + "' ixy='0' ixz='0' iyy='" +
           std::to_string(m * (a * a + c * c) / 12) + "' iyz='0' izz='" + std::to_string(m * (a * a + b * b) / 12) + "'/>";
  };
  std::string s = "<robot name='box'><link name='body'><inertial><origin xyz='0 0 0'/><mass value='" +
                  std::to_string(mass) + "'/>" + inertia(mass, sx, sy, sz) +
                  "</inertial><collision><geometry><box size='" + std::to_string(sx) + " " + std::to_string(sy) + " " +
                  std::to_string(sz) + "'/></geometry></collision></link>";
  if (sphere_feet) {
    for (int k = 0; k < 4; ++k) {
      const double x = (k & 1 ? 0.5 : -0.5) * (sx - 2 * foot_r), y = (k & 2 ? 0.5 : -0.5) * (sy - 2 * foot_r);
      const std::string n = "foot" + std::to_string(k);
      s += "<link name='" + n + "'><inertial><mass value='0.01'/><inertia ixx='1e-6' ixy='0' ixz='0' iyy='1e-6' iyz='0' izz='1e-6'/></inertial>"
           "<collision><geometry><sphere radius='" + std::to_string(foot_r) + "'/></geometry></collision></link>"
           "<joint name='" + n + "_joint' type='fixed'><parent link='body'/><child link='" + n + "'/><origin xyz='" +
           std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(-0.5 * sz - foot_r) + "'/></joint>";
    }
  }
  return s + "</robot>";
}

}  // namespace hexapod_sim_test
