// Issue #11's families at their moderate setting (hexapod_sim/config/terrains/families, docs/terrain_format.md):
// the perceptive robot, deterministic lockstep mode, realistic sensors, crosses each course (4.5 m) without
// a fall; blind and perceptive both cross the mixed course. One seed each: the benchmark has the statistics
// (experiment.py --suite families / full).
#include "run_launch.h"

#include <string>

namespace {

using launch_configs_test::runDeterministic;

void expectCrossed(const std::string& family, const std::string& mode_args) {
  const std::string file = family == "strips" ? launch_configs_test::simShare() + "/config/terrains/strips.yaml"
                                              : launch_configs_test::simShare() + "/config/terrains/families/" + family + ".yaml";
  const nlohmann::json r = runDeterministic("family_" + family, mode_args + " terrain:=" + file + " distance:=4.5 timeout:=80");
  ASSERT_TRUE(r.contains("result")) << family;
  EXPECT_EQ(r.value("result", ""), "completed") << family;
  EXPECT_FALSE(r.value("fell", true)) << family;
  EXPECT_GE(r.value("distance", 0.0), 4.5) << family;
  std::printf("[%s %s] %s: %d slips, %d/%d edge touchdowns, %.3f m, pitch var %.2e, planned steps %d\n", family.c_str(),
              mode_args.c_str(), r.value("result", "").c_str(), r.value("slips", -1), r.value("edge_touchdowns", -1),
              r.value("touchdowns", -1), r.value("distance", 0.0), r.value("pitch_variance", 0.0), r.value("planned_steps", -1));
}

}  // namespace

TEST(TerrainFamilies, TallStrips) { expectCrossed("strips_tall_0.12", "blind:=false"); }
TEST(TerrainFamilies, Stairs) { expectCrossed("stairs_0.10", "blind:=false"); }
TEST(TerrainFamilies, SteppingStones) { expectCrossed("stones_0.08", "blind:=false"); }
TEST(TerrainFamilies, RandomBlocks) { expectCrossed("blocks_0.06", "blind:=false"); }
TEST(TerrainFamilies, Slopes) { expectCrossed("slope_10", "blind:=false"); }
TEST(TerrainFamilies, MixedCourse) {
  expectCrossed("course", "blind:=false");
  expectCrossed("course", "blind:=true");
}
