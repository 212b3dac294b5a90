// The deterministic lockstep mode through the command experiment.py runs: two runs of
// `roslaunch launch_configs walk_experiment.launch clock:=sim` with the same terrain, seed and settings, each
// on a master of its own, must write the same JSON apart from its "wall" keys (wall times); and the walk ends
// on the simulated timeline at the requested distance (within one tick of walking, far less than a step).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace {

nlohmann::json runOnce(const std::string& label, const std::string& args) {
  const std::string out = "/tmp/launch_configs_determinism_" + std::to_string(getpid()) + "_" + label + ".json";
  std::remove(out.c_str());
  const int port = 21000 + static_cast<int>((getpid() * 7 + label.size() * 131) % 20000);
  const std::string cmd = "ROS_MASTER_URI=http://127.0.0.1:" + std::to_string(port) +
                          " ROS_HOSTNAME=127.0.0.1 timeout 300 roslaunch -p " + std::to_string(port) +
                          " --no-summary launch_configs walk_experiment.launch clock:=sim " + args +
                          " output:=" + out + " label:=determinism >/dev/null 2>&1";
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

std::string terrain() {
  const char* share = std::getenv("HEXAPOD_SIM_SHARE");
  return std::string(share ? share : HEXAPOD_SIM_SHARE_DEFAULT) + "/config/terrains/strips.yaml";
}

}  // namespace

TEST(DeterministicMode, TheSameRunTwiceGivesTheSameResult) {
  const std::string args = "blind:=false terrain:=" + terrain() + " distance:=1.5 sensor_seed:=4";
  nlohmann::json a = runOnce("a", args), b = runOnce("b", args);
  ASSERT_TRUE(a.contains("wall") && b.contains("wall"));
  EXPECT_EQ(a.value("clock", ""), "sim");
  EXPECT_EQ(a.value("result", ""), "completed");
  EXPECT_GT(a["touchdowns"].get<int>(), 50);
  EXPECT_GT(a["planned_steps"].get<int>(), 10);  // perceptive: plans were used
  EXPECT_GT(a["timeline"]["maps"].get<int>(), 100);
  a.erase("wall");
  b.erase("wall");
  EXPECT_EQ(a.dump(), b.dump()) << "first:\n" << a.dump(1) << "\nsecond:\n" << b.dump(1);
}

TEST(DeterministicMode, TheWalkEndsAtTheRequestedDistance) {
  for (const char* blind : {"true", "false"}) {
    const nlohmann::json r = runOnce(std::string("d") + blind,
                                     std::string("blind:=") + blind + " terrain:=" + terrain() + " distance:=1.2");
    ASSERT_TRUE(r.contains("distance")) << blind;
    EXPECT_EQ(r.value("result", ""), "completed") << blind;
    // decided every tick on the truth: at most one tick of walking (0.15 mm at 0.15 m/s) past the request
    EXPECT_GE(r["distance"].get<double>(), 1.2) << blind;
    EXPECT_LE(r["distance"].get<double>(), 1.2 + 0.001) << blind;
  }
}
