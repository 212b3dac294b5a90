// The deterministic lockstep mode through the command experiment.py runs: two runs of
// `roslaunch launch_configs walk_experiment.launch clock:=sim` with the same terrain, seed and settings, each
// on a master of its own, must write the same JSON apart from its "wall" keys (wall times); and the walk ends
// on the simulated timeline at the requested distance (within one tick of walking, far less than a step).
#include "run_launch.h"

namespace {
using launch_configs_test::runDeterministic;
std::string terrain() { return launch_configs_test::simShare() + "/config/terrains/strips.yaml"; }
}  // namespace

TEST(DeterministicMode, TheSameRunTwiceGivesTheSameResult) {
  const std::string args = "blind:=false terrain:=" + terrain() + " distance:=1.5 sensor_seed:=4";
  nlohmann::json a = runDeterministic("a", args, "determinism"), b = runDeterministic("b", args, "determinism");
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
    const nlohmann::json r = runDeterministic(std::string("d") + blind,
                                     std::string("blind:=") + blind + " terrain:=" + terrain() + " distance:=1.2");
    ASSERT_TRUE(r.contains("distance")) << blind;
    EXPECT_EQ(r.value("result", ""), "completed") << blind;
    // decided every tick on the truth: at most one tick of walking (0.15 mm at 0.15 m/s) past the request
    EXPECT_GE(r["distance"].get<double>(), 1.2) << blind;
    EXPECT_LE(r["distance"].get<double>(), 1.2 + 0.001) << blind;
  }
}
