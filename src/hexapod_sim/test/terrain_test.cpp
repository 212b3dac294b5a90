// Terrain files and generators; the exported height grid is checked against Bullet ray casts of
// the simulated world (a second, independent implementation of the same geometry).
#include "test_util.h"

#include <hexapod_sim/terrain.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <algorithm>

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

// ---- terrain families (config/terrains/families/) ----

namespace {

std::string familyPath(const std::string& name) { return hexapod_sim_test::terrainPath("families/" + name); }

/// Maximal runs of cells along a line where pred(height) holds: (start, end) in the line's coordinate.
/// Only runs bounded on both sides (by cells where pred fails) when `bounded`.
std::vector<std::pair<double, double>> runs(const std::function<double(double)>& height, double a, double b,
                                            double step, const std::function<bool(double)>& pred, bool bounded) {
  std::vector<std::pair<double, double>> out;
  bool on = false, seen_other = false;
  double start = a;
  for (double s = a; s <= b; s += step) {
    const bool p = pred(height(s));
    if (p && !on) start = s;
    if (!p && on && (!bounded || seen_other)) out.emplace_back(start, s);
    if (!p) seen_other = true;
    on = p;
  }
  if (on && !bounded) out.emplace_back(start, b);
  return out;
}

/// The steps seen along the centre line: (start x, height) of every level stretch longer than 5 cm.
std::vector<std::pair<double, double>> levels(const Terrain& t, double x0, double x1) {
  std::vector<std::pair<double, double>> out;
  const double step = 0.002;
  double start = x0, z = terrainHeightAt(t, x0, 0.0);
  for (double x = x0 + step; x <= x1; x += step) {
    const double h = terrainHeightAt(t, x, 0.0);
    if (std::abs(h - z) > 1e-6) {
      if (x - start > 0.05) out.emplace_back(start, z);
      start = x;
      z = h;
    }
  }
  out.emplace_back(start, z);
  return out;
}

}  // namespace

class FamilyTerrain : public ::testing::TestWithParam<std::string> {};

TEST_P(FamilyTerrain, LoadsMatchesRayCastsAndStartsFlat) {
  const std::string file = familyPath(GetParam());
  const Terrain t = loadTerrainFile(file);
  EXPECT_EQ(t.name, GetParam());
  int n = 0;
  EXPECT_GT(agreement(file, 1e-3, &n), 0.99);  // cells on a box edge may differ
  // >= 1 m of flat ground around the spawn point for the stand-up (the stones' start platform is flat too)
  const double z0 = terrainHeightAt(t, 0.0, 0.0);
  for (double x = -0.2; x <= 0.8; x += 0.01)
    for (double y = -0.5; y <= 0.5; y += 0.05) ASSERT_NEAR(terrainHeightAt(t, x, y), z0, 1e-9) << x << " " << y;
  // something to walk over within the 4.5 m walk: heights spread over more than 5 cm
  double highest = -1e9, lowest = 1e9;
  for (double x = 1.0; x <= 4.5; x += 0.01) {
    highest = std::max(highest, terrainHeightAt(t, x, 0.0));
    lowest = std::min(lowest, terrainHeightAt(t, x, 0.0));
  }
  EXPECT_GT(highest - lowest, 0.05);
}

INSTANTIATE_TEST_SUITE_P(All, FamilyTerrain,
                         ::testing::Values("strips_tall_0.12", "strips_tall_0.15", "stairs_0.08", "stairs_0.10",
                                           "stairs_0.12", "stones_0.08", "stones_0.12", "blocks_0.06", "blocks_0.10",
                                           "slope_10", "slope_15", "course", "course_hard"),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string s = i.param;
                           for (char& ch : s)
                             if (ch == '.') ch = '_';
                           return s;
                         });

TEST(TerrainFamilies, StairsRiseRunAndDescentFollowTheParameters) {
  for (const double rise : {0.08, 0.10, 0.12}) {
    char name[32];
    std::snprintf(name, sizeof(name), "stairs_%.2f", rise);
    const Terrain t = loadTerrainFile(familyPath(name));
    const auto lv = levels(t, -0.5, 6.0);
    // ground, four steps up, the landing, three steps down (the fourth is the ground again)
    ASSERT_EQ(lv.size(), 9u) << name;
    EXPECT_NEAR(lv[0].second, 0.0, 1e-9);
    EXPECT_NEAR(lv[1].first, 1.0, 0.003);
    for (int k = 1; k <= 4; ++k) {
      const double r = lv[k].second - lv[k - 1].second;
      EXPECT_GE(r, rise - 0.01 - 1e-9) << name << " step " << k;
      EXPECT_LE(r, rise + 1e-9) << name << " step " << k;
      if (k < 4) {
        const double run = lv[k + 1].first - lv[k].first;
        EXPECT_GT(run, 0.28 - 0.004) << name;
        EXPECT_LT(run, 0.32 + 0.004) << name;
      }
      // the way down mirrors the way up: same heights in reverse order
      EXPECT_NEAR(lv[8 - k].second, lv[k].second, 1e-9) << name << " step " << k;
    }
    EXPECT_NEAR(lv[8].second, 0.0, 1e-9);
    // the top step: its run up, top_length, its run down
    EXPECT_GT(lv[5].first - lv[4].first, 1.0 + 2 * 0.28 - 0.004);
    EXPECT_LT(lv[5].first - lv[4].first, 1.0 + 2 * 0.32 + 0.004);
  }
  // a scalar rise and run stay exact (the shipped 6 cm stairs)
  const Terrain s = parseTerrainYaml("primitives: [{type: stairs, seed: 9, start_x: 1.0, rise: 0.1, run: 0.5, count: 2}]");
  EXPECT_NEAR(terrainHeightAt(s, 1.7, 0), 0.2, 1e-12);
}

TEST(TerrainFamilies, SlopeAngleUpAndDown) {
  for (const double deg : {10.0, 15.0}) {
    const Terrain t = loadTerrainFile(familyPath("slope_" + std::to_string(static_cast<int>(deg))));
    const double slope = std::tan(deg * M_PI / 180.0), top = 1.2 * slope;
    // finite differences of the true height on the ramps (away from their ends)
    for (double x = 1.1; x < 2.1; x += 0.1) {
      const double g = (terrainHeightAt(t, x + 0.01, 0.2) - terrainHeightAt(t, x - 0.01, 0.2)) / 0.02;
      EXPECT_NEAR(g, slope, 1e-6) << deg << " up at " << x;
      EXPECT_NEAR(terrainHeightAt(t, x, -0.3), (x - 1.0) * slope, 1e-6);
    }
    for (double x = 2.2; x < 3.0; x += 0.1) EXPECT_NEAR(terrainHeightAt(t, x, 0.0), top, 1e-6) << "plateau " << x;
    for (double x = 3.1; x < 4.1; x += 0.1) {
      const double g = (terrainHeightAt(t, x + 0.01, 0.0) - terrainHeightAt(t, x - 0.01, 0.0)) / 0.02;
      EXPECT_NEAR(g, -slope, 1e-6) << deg << " down at " << x;
    }
    EXPECT_NEAR(terrainHeightAt(t, 4.3, 0.0), 0.0, 1e-9);
  }
}

TEST(TerrainFamilies, SteppingStoneGapsAndPitsFollowTheParameters) {
  for (const double gap_max : {0.08, 0.12}) {
    char name[32];
    std::snprintf(name, sizeof(name), "stones_%.2f", gap_max);
    const Terrain t = loadTerrainFile(familyPath(name));
    const double gap_min = gap_max - 0.04, step = 0.004;
    auto low = [](double h) { return h < 0.05; };
    double lowest_top = 1, highest_top = 0;
    int pits = 0;
    for (double y = -0.7; y <= 0.7; y += 0.02) {
      // along x: every pit between two stones is at least gap_min long
      // (the pits inside the field; the last column may end closer than gap_min to the exit platform)
      for (const auto& r : runs([&](double x) { return terrainHeightAt(t, x, y); }, 0.5, 4.6, step, low, true)) {
        EXPECT_GT(r.second - r.first, gap_min - 2 * step) << name << " y " << y;
        ++pits;
      }
      for (double x = 1.0; x < 5.0; x += 0.02) {
        const double h = terrainHeightAt(t, x, y);
        if (low(h)) {
          EXPECT_NEAR(h, 0.0, 1e-9);  // the pit floor
        } else {
          lowest_top = std::min(lowest_top, h);
          highest_top = std::max(highest_top, h);
        }
      }
    }
    // The layout: columns across x, consecutive columns gap_min..gap_max apart; in a column, consecutive stones
    // gap_min..gap_max apart; the pit floor (the ground) at the middle of every gap.
    std::map<long, std::vector<std::pair<double, double>>> columns;  // x0 [mm] -> stones' (y0, y1)
    std::map<long, double> column_end;
    for (const auto& box : t.boxes) {
      if (box.position.x() < 1.0 || box.position.x() > 5.0) continue;  // the platforms
      const long x0 = std::lround((box.position.x() - 0.5 * box.size.x()) * 1000);
      columns[x0].emplace_back(box.position.y() - 0.5 * box.size.y(), box.position.y() + 0.5 * box.size.y());
      column_end[x0] = box.position.x() + 0.5 * box.size.x();
    }
    ASSERT_GT(columns.size(), 12u) << name;
    double prev_end = std::nan("");
    for (auto& [x0, stones] : columns) {
      const double x = x0 / 1000.0;
      if (std::isfinite(prev_end)) {
        EXPECT_GE(x - prev_end, gap_min - 1e-6) << name << " column gap at x " << x;
        EXPECT_LE(x - prev_end, gap_max + 1e-6) << name << " column gap at x " << x;
        EXPECT_NEAR(terrainHeightAt(t, 0.5 * (x + prev_end), 0.0), 0.0, 1e-9);
      }
      prev_end = column_end[x0];
      std::sort(stones.begin(), stones.end());
      ASSERT_GE(stones.size(), 4u);
      for (size_t k = 1; k < stones.size(); ++k) {
        const double g = stones[k].first - stones[k - 1].second;
        EXPECT_GE(g, gap_min - 1e-6) << name << " x " << x;
        EXPECT_LE(g, gap_max + 1e-6) << name << " x " << x;
        EXPECT_NEAR(terrainHeightAt(t, x + 0.01, 0.5 * (stones[k].first + stones[k - 1].second)), 0.0, 1e-9);
      }
    }
    EXPECT_GT(pits, 100);
    EXPECT_GE(lowest_top, 0.12 - 1e-9);
    EXPECT_LE(highest_top, 0.16 + 1e-9);
    EXPECT_GT(highest_top - lowest_top, 0.02);  // mixed heights
  }
}

TEST(TerrainFamilies, StripAndBlockHeightsFollowTheParameters) {
  for (const double h : {0.12, 0.15}) {
    char name[32];
    std::snprintf(name, sizeof(name), "strips_tall_%.2f", h);
    const Terrain t = loadTerrainFile(familyPath(name));
    double hi = 0, lo = 1;
    for (const auto& r : runs([&](double x) { return terrainHeightAt(t, x, 0.0); }, 0.0, 6.5, 0.002,
                              [](double z) { return z > 1e-6; }, false)) {
      const double z = terrainHeightAt(t, 0.5 * (r.first + r.second), 0.0);
      hi = std::max(hi, z);
      lo = std::min(lo, z);
    }
    EXPECT_LE(hi, h + 1e-9) << name;
    EXPECT_GT(hi, h - 0.03) << name;  // nine draws reach near the top of the range
    EXPECT_GE(lo, 0.06 - 1e-9) << name;
  }
  for (const double h : {0.06, 0.10}) {
    char name[32];
    std::snprintf(name, sizeof(name), "blocks_%.2f", h);
    const Terrain t = loadTerrainFile(familyPath(name));
    ASSERT_GT(t.boxes.size(), 30u);
    double hi = 0;
    for (double x = 1.0; x < 5.6; x += 0.01)
      for (double y = -1.0; y < 1.0; y += 0.01) hi = std::max(hi, terrainHeightAt(t, x, y));
    EXPECT_LE(hi, h + 1e-9) << name;
    EXPECT_GT(hi, h - 0.01) << name;
  }
}

TEST(TerrainFamilies, ReseedingChangesTheWorldButNotItsParameters) {
  const std::string base =
      "primitives: [{type: stepping_stones, seed: %d, x_range: [1, 3], y_range: [-0.5, 0.5], size: [0.18, 0.24], "
      "gap: [0.04, 0.08], height: [0.12, 0.16]}, {type: stairs, seed: %d, rise: [0.09, 0.1], run: [0.28, 0.32], "
      "count: 3, start_x: 4}]";
  char a[512], b[512];
  std::snprintf(a, sizeof(a), base.c_str(), 1, 1);
  std::snprintf(b, sizeof(b), base.c_str(), 2, 2);
  const Terrain t1 = parseTerrainYaml(a), t1b = parseTerrainYaml(a), t2 = parseTerrainYaml(b);
  ASSERT_EQ(t1.boxes.size(), t1b.boxes.size());
  for (size_t i = 0; i < t1.boxes.size(); ++i) EXPECT_EQ(t1.boxes[i].position, t1b.boxes[i].position);
  EXPECT_NE(terrainHeightAt(t1, 4.1, 0) + terrainHeightAt(t1, 4.8, 0), terrainHeightAt(t2, 4.1, 0) + terrainHeightAt(t2, 4.8, 0));
  for (const Terrain* t : {&t1, &t2})
    for (const auto& box : t->boxes)
      if (box.position.x() < 3.5) {  // stones
        EXPECT_LE(box.size.z(), 0.16 + 1e-9);
        EXPECT_GE(box.size.z(), 0.12 - 1e-9);
      }
}
