// One deterministic walking run through the command experiment.py runs (`roslaunch launch_configs
// walk_experiment.launch clock:=sim ...` on a master of its own), for the gtests; returns the run's JSON.
#pragma once

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace launch_configs_test {

/// `tag` names the output file (and the master port); `label` the run (the JSON's "label"; default: the tag).
inline nlohmann::json runDeterministic(const std::string& tag, const std::string& args, std::string label = "") {
  if (label.empty()) label = tag;
  const std::string out = "/tmp/launch_configs_" + std::to_string(getpid()) + "_" + tag + ".json";
  std::remove(out.c_str());
  const std::size_t h = std::hash<std::string>()(tag);
  const int port = 21000 + static_cast<int>((static_cast<std::size_t>(getpid()) * 7 + h) % 20000);
  const std::string cmd = "ROS_MASTER_URI=http://127.0.0.1:" + std::to_string(port) +
                          " ROS_HOSTNAME=127.0.0.1 timeout 300 roslaunch -p " + std::to_string(port) +
                          " --no-summary launch_configs walk_experiment.launch clock:=sim " + args + " output:=" + out +
                          " label:=" + label + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd;
  std::ifstream in(out);
  EXPECT_TRUE(in.good()) << "no result from: " << cmd;
  if (!in.good()) return nlohmann::json::object();
  nlohmann::json j;
  in >> j;
  std::remove(out.c_str());
  return j;
}

/// hexapod_sim's share directory (terrain files).
inline std::string simShare() {
  const char* share = std::getenv("HEXAPOD_SIM_SHARE");
  return share ? share : HEXAPOD_SIM_SHARE_DEFAULT;
}

}  // namespace launch_configs_test
