// Terrain files and generators; the exported height grid is checked against Bullet ray casts of
// the simulated world (a second, independent implementation of the same geometry).
#include "test_util.h"

#include <hexapod_sim/terrain.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace hexapod_sim;

namespace {

/// Fraction of cells whose exported height agrees with a vertical Bullet ray cast within tol.
double agreement(const std::string& file, double tol, int* compared) {
  const auto desc = hexapod_sim_test::loadDesc();
  SimConfig cfg;
  cfg.spawn_position = Eigen::Vector3d(200, 200, 0.3);  // keep the robot out of the rays
  const Terrain t = loadTerrainFile(file);
  Simulator sim(desc, t, cfg);
  const hexapod_description::GridLayer g = exportHeightGrid(t, 0.02, -1.0, 5.0, -1.2, 1.2);
  int ok = 0, n = 0;
  for (int i = 0; i < g.rows(); i += 2)
    for (int j = 0; j < g.cols(); j += 2) {
      const Eigen::Vector2d c = g.geometry().cellCenter(i, j);
      const double top = 5.0, bottom = -5.0;
      const double f = sim.rayTest(Eigen::Vector3d(c.x(), c.y(), top), Eigen::Vector3d(c.x(), c.y(), bottom));
      const double z = f <= 1.0 ? top + f * (bottom - top) : std::nan("");
      ++n;
      if ((std::isnan(z) && std::isnan(g.at(i, j))) || std::abs(z - g.at(i, j)) < tol) ++ok;
    }
  *compared = n;
  return static_cast<double>(ok) / n;
}

}  // namespace

class ShippedTerrain : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedTerrain, LoadsAndHeightGridMatchesRayCasts) {
  const std::string file = hexapod_sim_test::terrainPath(GetParam());
  const Terrain t = loadTerrainFile(file);
  EXPECT_EQ(t.name, GetParam());
  int n = 0;
  // Cells exactly on a box edge may legitimately differ; everything else must agree to 1 mm.
  EXPECT_GT(agreement(file, 1e-3, &n), 0.995);
  EXPECT_GT(n, 1000);
}

INSTANTIATE_TEST_SUITE_P(All, ShippedTerrain,
                         ::testing::Values("flat", "strips", "stairs", "stepping_stones", "random_blocks"));

TEST(Terrain, StripsAreThePapersCourse) {
  const Terrain t = loadTerrainFile(hexapod_sim_test::terrainPath("strips"));
  ASSERT_GE(t.boxes.size(), 5u);
  // along the centre line: the first strip starts ~0.6 m ahead, strips 0.18-0.22 m wide (along x,
  // up to the yaw jitter), 0.12 m high, gaps 0.3-0.5 m
  const hexapod_description::GridLayer g = exportHeightGrid(t, 0.002, 0.0, 6.0, -0.001, 0.001);
  std::vector<std::pair<double, double>> strips;
  bool on = false;
  double start = 0;
  for (int i = 0; i < g.rows(); ++i) {
    const double x = g.geometry().cellCenter(i, 0).x();
    const bool high = g.at(i, 0) > 0.06;
    if (high && !on) start = x;
    if (!high && on) strips.emplace_back(start, x);
    if (high) {
      EXPECT_NEAR(g.at(i, 0), 0.12, 1e-6);
    }
    on = high;
  }
  ASSERT_EQ(strips.size(), t.boxes.size());
  EXPECT_NEAR(strips[0].first, 0.6, 0.01);
  for (size_t k = 0; k < strips.size(); ++k) {
    const double w = strips[k].second - strips[k].first;
    EXPECT_GT(w, 0.18 - 0.005);
    EXPECT_LT(w, 0.22 / std::cos(0.15) + 0.005);
    if (k > 0) {
      const double gap = strips[k].first - strips[k - 1].second;
      EXPECT_GT(gap, 0.3 - 0.04);  // yaw jitter moves the edges a little at y = 0
      EXPECT_LT(gap, 0.5 + 0.04);
    }
  }
}

TEST(Terrain, GeneratorsAreDeterministicPerSeed) {
  const std::string a = "primitives: [{type: random_blocks, seed: 5, x_range: [0, 2], y_range: [-1, 1], density: 3}]";
  const std::string b = "primitives: [{type: random_blocks, seed: 6, x_range: [0, 2], y_range: [-1, 1], density: 3}]";
  const Terrain t1 = parseTerrainYaml(a), t2 = parseTerrainYaml(a), t3 = parseTerrainYaml(b);
  ASSERT_EQ(t1.boxes.size(), 12u);
  ASSERT_EQ(t1.boxes.size(), t2.boxes.size());
  for (size_t i = 0; i < t1.boxes.size(); ++i) EXPECT_EQ(t1.boxes[i].position, t2.boxes[i].position);
  EXPECT_NE(t1.boxes[0].position, t3.boxes[0].position);
}

TEST(Terrain, StairsAndSlopeHeights) {
  const Terrain s = parseTerrainYaml(
      "primitives: [{type: stairs, start_x: 1.0, rise: 0.1, run: 0.5, count: 3, top_length: 1.0}]");
  EXPECT_NEAR(terrainHeightAt(s, 0.9, 0), 0.0, 1e-12);
  EXPECT_NEAR(terrainHeightAt(s, 1.2, 0), 0.1, 1e-12);
  EXPECT_NEAR(terrainHeightAt(s, 1.7, 0), 0.2, 1e-12);
  EXPECT_NEAR(terrainHeightAt(s, 2.7, 0), 0.3, 1e-12);
  const Terrain sl = parseTerrainYaml("primitives: [{type: slope, angle_deg: 20, start_x: 1.0, length: 2.0}]");
  EXPECT_NEAR(terrainHeightAt(sl, 2.0, 0.3), std::tan(20 * M_PI / 180), 1e-9);
}

TEST(Terrain, HeightmapFromRowsMatchesRayCasts) {
  const std::string yaml =
      "name: bumps\nprimitives:\n  - type: heightmap\n    resolution: 0.1\n    origin: [0.5, -0.2]\n"
      "    heights: [[0, 0.02, 0.05, 0.01], [0.03, 0.1, 0.08, 0.0], [0.0, 0.04, 0.12, 0.02]]\n";
  const std::string file = hexapod_sim_test::writeTemp(yaml, ".yaml");
  const Terrain t = loadTerrainFile(file);
  ASSERT_EQ(t.heightmaps.size(), 1u);
  EXPECT_NEAR(terrainHeightAt(t, 0.6, -0.1), 0.1, 1e-12);   // a vertex
  EXPECT_NEAR(terrainHeightAt(t, 0.55, -0.2), 0.015, 1e-12);  // edge midpoint
  int n = 0;
  EXPECT_GT(agreement(file, 1e-6, &n), 0.999);
}

TEST(Terrain, HeightmapFromPgmImage) {
  const std::string img = hexapod_sim_test::writeTemp("P2\n3 2\n255\n0 255 51\n102 0 255\n", ".pgm");
  const std::string yaml = "primitives: [{type: heightmap, resolution: 0.1, origin: [0, 0], image: '" + img +
                           "', scale: 0.2}]";
  const Terrain t = parseTerrainYaml(yaml);
  ASSERT_EQ(t.heightmaps.size(), 1u);
  EXPECT_EQ(t.heightmaps[0].heights.rows(), 2);
  EXPECT_EQ(t.heightmaps[0].heights.cols(), 3);
  EXPECT_NEAR(terrainHeightAt(t, 0.0, 0.1), 0.2, 1e-12);
  EXPECT_NEAR(terrainHeightAt(t, 0.1, 0.0), 0.08, 1e-12);
}

TEST(Terrain, BadFilesGiveClearErrors) {
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const TerrainError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([] { loadTerrainFile("/nonexistent/terrain.yaml"); }).find("/nonexistent/terrain.yaml"),
            std::string::npos);
  EXPECT_NE(message([] { parseTerrainYaml("primitives: [ {type: box", "bad.yaml"); }).find("bad.yaml"), std::string::npos);
  EXPECT_NE(message([] { parseTerrainYaml("primitives: [{type: pyramid}]"); }).find("pyramid"), std::string::npos);
  EXPECT_NE(message([] { parseTerrainYaml("primitives: [{type: box, size: [1, -1, 1], position: [0, 0, 0]}]"); })
                .find("size"),
            std::string::npos);
  EXPECT_NE(message([] { parseTerrainYaml("primitives: [{type: box, size: [1, 1], position: [0, 0, 0]}]"); })
                .find("size"),
            std::string::npos);
  EXPECT_NE(message([] { parseTerrainYaml("primitives: [{type: strips, gap: [0.5, 0.3]}]"); }).find("gap"),
            std::string::npos);
  EXPECT_NE(message([] { parseTerrainYaml("primitives: [{type: heightmap, origin: [0, 0], image: nope.pgm}]"); })
                .find("nope.pgm"),
            std::string::npos);
  EXPECT_NE(message([] { parseTerrainYaml("ground: false\nprimitives: []"); }).find("empty"), std::string::npos);
}
