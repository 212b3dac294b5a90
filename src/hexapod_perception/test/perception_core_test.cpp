/// Core tests against ray-cast ground truth (test/support/synthetic_depth_camera.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <iostream>
#include <random>
#include <thread>
#include <atomic>

#include "hexapod_perception/cloud_fusion.h"
#include "hexapod_perception/elevation_grid.h"
#include "hexapod_perception/elevation_mapper.h"
#include "support/octomap_insertion.h"
#include "support/pcl_filter_chain.h"
#include "support/synthetic_depth_camera.h"

using namespace hexapod_perception;
using hexapod_perception::test::Box;
using hexapod_perception::test::CameraModel;
using hexapod_perception::test::Scene;

namespace {

struct Rig {
  TerrainMapConfig map_config;
  CloudFilterConfig filter_config;
  ElevationGridConfig grid_config;
  EdgeDetectorConfig edge_config;
  CameraModel cam;
};

/// Renders the scene from the robot's head camera at `base` and fuses it `n` times.
void observe(const Scene& scene, const Rig& rig, const Eigen::Vector3d& base, double yaw, int n,
             TerrainMap& map, CloudFusion& fusion, std::mt19937* rng = nullptr) {
  const Eigen::Isometry3d cam = test::robotCameraPose(base, yaw);
  for (int k = 0; k < n; ++k) {
    const Cloud c = test::render(scene, rig.cam, cam, rng);
    fusion.process(c, cam.cast<float>(), base.cast<float>(), map);
  }
}

ElevationGrid grid(const TerrainMap& map, const Rig& rig, const Eigen::Vector3d& base, double yaw) {
  ElevationGrid g;
  buildElevationGrid(map, rig.grid_config, rig.edge_config, base, yaw, g);
  return g;
}

/// Distance [m] from (x, y) to the boundary of the box's x-y rectangle.
double distanceToBorder(const Box& b, double x, double y) {
  // Chebyshev distance (a diagonal neighbour of a corner cell is "1 cell" away).
  const bool inside = x >= b.min.x() && x <= b.max.x() && y >= b.min.y() && y <= b.max.y();
  if (inside)
    return std::min({x - b.min.x(), b.max.x() - x, y - b.min.y(), b.max.y() - y});
  const double dx = std::max({b.min.x() - x, 0.0, x - b.max.x()});
  const double dy = std::max({b.min.y() - y, 0.0, y - b.max.y()});
  return std::max(dx, dy);
}

const Eigen::Vector3d kBase(0.0, 0.0, 0.25);

}  // namespace

class FlatFloor : public ::testing::TestWithParam<std::tuple<std::string, double>> {};

TEST_P(FlatFloor, GivesFlatGridWithoutEdges) {
  Rig rig;
  Scene scene;
  scene.ground_z = std::get<1>(GetParam());
  const Eigen::Vector3d base(kBase.x(), kBase.y(), scene.ground_z + 0.25);
  const std::unique_ptr<TerrainMap> map_ptr = test::makeTerrainMap(std::get<0>(GetParam()), rig.map_config);
  TerrainMap& map = *map_ptr;
  CloudFusion fusion(rig.filter_config);
  observe(scene, rig, base, 0.0, 5, map, fusion);
  const ElevationGrid g = grid(map, rig, base, 0.0);
  ASSERT_EQ(g.geometry.rows, 100);
  ASSERT_EQ(g.geometry.cols, 50);
  // The camera's footprint inside the window (0.07..0.9 m ahead of the camera) must be known.
  EXPECT_GT(g.numKnown(), 1000u);
  std::size_t edges_known = 0;
  for (int i = 0; i < g.geometry.rows; ++i)
    for (int j = 0; j < g.geometry.cols; ++j) {
      const float h = g.elevation[g.geometry.index(i, j)];
      if (std::isfinite(h)) {
        EXPECT_NEAR(h, scene.ground_z, 0.002) << "cell " << i << "," << j;
      }
      const float e = g.edge[g.geometry.index(i, j)];
      if (std::isfinite(e)) {
        ++edges_known;
        EXPECT_LE(e, 0.004) << "spurious edge at " << i << "," << j;
      }
    }
  EXPECT_GT(edges_known, 500u);
}

INSTANTIATE_TEST_SUITE_P(Modes, FlatFloor,
                         ::testing::Combine(::testing::Values("clipped_carve", "discretized"),
                                            ::testing::Values(0.0, 0.013, -0.031)));

class BoxScene : public ::testing::TestWithParam<std::string> {};

TEST_P(BoxScene, HeightInsideAndEdgesOnTheBorder) {
  Rig rig;
  Scene scene;
  // Off-centre so that its -y side faces the camera: the floor beside the +y side and behind the
  // box is in its shadow (unknown), the floor before the front and the -y side is seen.
  const Box box{Eigen::Vector3d(0.511, 0.093, 0.0), Eigen::Vector3d(0.747, 0.357, 0.12)};
  scene.boxes.push_back(box);
  const std::unique_ptr<TerrainMap> map_ptr = test::makeTerrainMap(GetParam(), rig.map_config);
  TerrainMap& map = *map_ptr;
  CloudFusion fusion(rig.filter_config);
  observe(scene, rig, kBase, 0.0, 5, map, fusion);
  const ElevationGrid g = grid(map, rig, kBase, 0.0);
  const double res = g.geometry.resolution;
  std::size_t inside = 0, inside_known = 0;
  for (int i = 0; i < g.geometry.rows; ++i)
    for (int j = 0; j < g.geometry.cols; ++j) {
      const double x = g.geometry.origin.x() + (i + 0.5) * res, y = g.geometry.origin.y() + (j + 0.5) * res;
      const double d = distanceToBorder(box, x, y);
      const bool in_box = x > box.min.x() && x < box.max.x() && y > box.min.y() && y < box.max.y();
      const float h = g.elevation[g.geometry.index(i, j)];
      if (in_box && d > res) {  // cells fully inside the top
        ++inside;
        if (std::isfinite(h)) {
          ++inside_known;
          EXPECT_NEAR(h, 0.12, 0.002) << "box top cell " << i << "," << j;
        }
      }
      const float e = g.edge[g.geometry.index(i, j)];
      if (std::isfinite(e) && e > 0.06) {
        // An edge cell must touch the border: its centre within 1.5 cells of the rectangle's edge.
        EXPECT_LE(d, 1.5 * res) << "edge " << e << " at " << i << "," << j << " is " << d << " m from the border";
      }
    }
  EXPECT_GT(inside, 80u);
  EXPECT_GE(inside_known, inside * 9 / 10);
  // Front border (x = min.x, facing the camera) and both sides: found along >= 90 % of their length,
  // within +-1 cell.
  auto edgeNear = [&](double x, double y) {
    int ci, cj;
    if (!g.geometry.cellOf(Eigen::Vector2d(x, y), ci, cj)) return false;
    for (int a = -1; a <= 1; ++a)
      for (int b = -1; b <= 1; ++b) {
        const int i = ci + a, j = cj + b;
        if (i < 0 || j < 0 || i >= g.geometry.rows || j >= g.geometry.cols) continue;
        const float e = g.edge[g.geometry.index(i, j)];
        if (std::isfinite(e) && e > 0.06) return true;
      }
    return false;
  };
  int front = 0, front_found = 0, side = 0, side_found = 0;
  for (double y = box.min.y() + 0.03; y < box.max.y() - 0.03; y += res) {
    ++front;
    front_found += edgeNear(box.min.x(), y);
  }
  for (double x = box.min.x() + 0.03; x < box.max.x() - 0.03; x += res) {
    ++side;
    side_found += edgeNear(x, box.min.y());
  }
  EXPECT_GE(front_found, front * 9 / 10) << front_found << "/" << front;
  EXPECT_GE(side_found, side * 9 / 10) << side_found << "/" << side;
}

INSTANTIATE_TEST_SUITE_P(Modes, BoxScene, ::testing::Values("clipped_carve", "discretized", "full_rays"));

TEST(CloudFilter, NanAndOutOfRangePointsAreIgnored) {
  Rig rig;
  rig.filter_config.max_depth = 1.5;
  rig.map_config.keep_half_size = 2.5;  // so that the depth limit, not the crop, must drop them
  Scene scene;
  scene.boxes.push_back({Eigen::Vector3d(0.5, -0.1, 0.0), Eigen::Vector3d(0.7, 0.1, 0.12)});
  const Eigen::Isometry3d cam = test::robotCameraPose(kBase, 0.0);
  CameraModel model = rig.cam;
  model.max_range = 1.5;  // the clean cloud has no returns beyond the filter's limit either
  const Cloud clean = test::render(scene, model, cam);

  Cloud dirty = clean;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Isometry3d opt_T_world = cam.inverse();
  auto addWorld = [&](const Eigen::Vector3d& w) {
    const Eigen::Vector3d p = opt_T_world * w;
    dirty.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  };
  for (int k = 0; k < 500; ++k) {
    dirty.push_back(pcl::PointXYZ(nan, nan, nan));
    dirty.push_back(pcl::PointXYZ(0.1f, nan, 0.5f));
    dirty.push_back(pcl::PointXYZ(0.f, 0.f, std::numeric_limits<float>::infinity()));
    // Beyond max_depth (1.8 m along the optical axis), yet inside the kept box and height band
    // (about 2.4 m ahead, 0.22 m below the floor).
    dirty.push_back(pcl::PointXYZ(0.001f * (k % 100), -1.2f, 1.8f));
    // Above and below the height band, inside the window.
    addWorld(Eigen::Vector3d(0.3 + 0.001 * k, 0.0, 0.25 + 0.6));
    addWorld(Eigen::Vector3d(0.3 + 0.001 * k, 0.1, 0.25 - 0.8));
    // Closer than min_depth.
    dirty.push_back(pcl::PointXYZ(0.f, 0.f, 0.05f));
  }
  dirty.width = static_cast<std::uint32_t>(dirty.size());
  dirty.height = 1;

  TerrainMap map_clean(rig.map_config), map_dirty(rig.map_config);
  CloudFusion fa(rig.filter_config), fb(rig.filter_config);
  for (int k = 0; k < 3; ++k) {
    fa.process(clean, cam.cast<float>(), kBase.cast<float>(), map_clean);
    const FusionStats s = fb.process(dirty, cam.cast<float>(), kBase.cast<float>(), map_dirty);
    EXPECT_EQ(s.counts.input, clean.size() + 3500u);
    EXPECT_LE(s.counts.finite, s.counts.input - 1500u);  // every NaN/inf point removed
  }
  EXPECT_EQ(map_clean.columns().numCells(), map_dirty.columns().numCells());
  const ElevationGrid ga = grid(map_clean, rig, kBase, 0.0), gb = grid(map_dirty, rig, kBase, 0.0);
  ASSERT_EQ(ga.elevation.size(), gb.elevation.size());
  for (std::size_t k = 0; k < ga.elevation.size(); ++k) {
    if (std::isnan(ga.elevation[k])) {
      EXPECT_TRUE(std::isnan(gb.elevation[k])) << k;
    } else {
      EXPECT_FLOAT_EQ(ga.elevation[k], gb.elevation[k]) << k;
    }
  }
  // A cloud of only NaN changes nothing.
  Cloud all_nan;
  for (int k = 0; k < 1000; ++k) all_nan.push_back(pcl::PointXYZ(nan, nan, nan));
  const std::size_t before = map_dirty.tree().size();
  const FusionStats s = fb.process(all_nan, cam.cast<float>(), kBase.cast<float>(), map_dirty);
  EXPECT_EQ(s.counts.output, 0u);
  EXPECT_EQ(map_dirty.tree().size(), before);
  // And an empty cloud.
  EXPECT_EQ(fb.process(Cloud(), cam.cast<float>(), kBase.cast<float>(), map_dirty).counts.output, 0u);
}

// Self-filter: exactly the points within the radius of a leg capsule are removed; truth = distance to
// a densely sampled segment (not the projection formula of SelfCapsule::contains).
TEST(CloudFilter, SelfFilterRemovesPointsOnTheLegsOnly) {
  CloudFilterConfig fc;
  CloudFilter filter(fc);
  const Eigen::Vector3f a(0.2f, -0.1f, 1.0f), b(0.35f, 0.05f, 1.2f);
  const float r = 0.04f;
  filter.setSelfCapsules({SelfCapsule{a, b, r}, SelfCapsule{Eigen::Vector3f(-0.3f, 0.3f, 1.5f),
                                                             Eigen::Vector3f(-0.3f, 0.3f, 1.5f), 0.02f}});
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> ux(0.0f, 0.6f), uy(-0.3f, 0.3f), uz(0.8f, 1.4f);
  Cloud in;
  for (int k = 0; k < 20000; ++k) in.push_back(pcl::PointXYZ(ux(rng), uy(rng), uz(rng)));
  for (int k = 0; k < 200; ++k) in.push_back(pcl::PointXYZ(-0.3f + 0.0001f * k, 0.3f, 1.5f));  // in the ball
  in.width = static_cast<std::uint32_t>(in.size());
  in.height = 1;
  Box3 region;
  region.min = Eigen::Vector3f(-5, -5, -5);
  region.max = Eigen::Vector3f(5, 5, 5);
  Cloud out;
  const FilterCounts c = filter.apply(in, Eigen::Isometry3f::Identity(), region, out);
  auto dist = [&](const Eigen::Vector3f& p) {
    double d = 1e9;
    for (int k = 0; k <= 2000; ++k) d = std::min(d, (p - (a + (b - a) * (k / 2000.f))).cast<double>().norm());
    return d;
  };
  std::size_t expect_removed = 200, checked = 0;
  std::vector<char> kept_flag;
  for (std::size_t k = 0; k < 20000; ++k) {
    const double d = dist(in.points[k].getVector3fMap());
    if (d < r - 1e-3) ++expect_removed;
    else if (d > r + 1e-3) ++checked;
  }
  // Every output point is outside both capsules (by the sampled distance) ...
  for (const auto& p : out.points) {
    EXPECT_GT(dist(p.getVector3fMap()), r - 1e-3);
    EXPECT_GT((p.getVector3fMap() - Eigen::Vector3f(-0.3f, 0.3f, 1.5f)).norm(), 0.02f - 1e-4f);
  }
  // ... and all points clearly outside survive.
  EXPECT_GE(out.size(), checked);
  EXPECT_LE(out.size(), in.size() - expect_removed);
  EXPECT_EQ(c.self, in.size() - out.size());
  EXPECT_GT(c.self, 300u);  // the capsule is ~0.8 % of the sampled volume (~160 points) + 200 in the ball
  // No capsules: nothing removed.
  filter.setSelfCapsules({});
  EXPECT_EQ(filter.apply(in, Eigen::Isometry3f::Identity(), region, out).self, 0u);
  EXPECT_EQ(out.size(), in.size());
}

// The one-pass filter against the PCL chain it replaces (test/support/pcl_filter_chain.h): the same
// points kept, in the same order, at bit-identical coordinates (the transform sums in PCL's order), and
// the same counts per stage, on a rendered cloud with NaN, out-of-range, out-of-box and leg points.
TEST(CloudFilter, OnePassMatchesThePclChain) {
  CloudFilterConfig fc;
  CloudFilter filter(fc);
  // Two "legs" standing on the floor in the camera's view.
  const std::vector<SelfCapsule> legs = {{Eigen::Vector3f(0.6f, 0.1f, 0.15f), Eigen::Vector3f(0.65f, 0.15f, 0.0f), 0.04f},
                                         {Eigen::Vector3f(0.7f, -0.1f, 0.15f), Eigen::Vector3f(0.75f, -0.2f, 0.0f), 0.04f}};
  filter.setSelfCapsules(legs);
  const Scene scene = test::stripsScene();
  CameraModel model;
  model.max_range = 5.0;
  const Eigen::Isometry3d cam = test::robotCameraPose(kBase, 0.0);
  Cloud in = test::render(scene, model, cam);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 4.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int k = 0; k < 3000; ++k) {
    in.push_back(pcl::PointXYZ(u(rng), u(rng), u(rng)));
    if (k % 10 == 0) in.push_back(pcl::PointXYZ(nan, 0.f, 1.f));
    if (k % 10 == 1) in.push_back(pcl::PointXYZ(0.f, std::numeric_limits<float>::infinity(), 1.f));
  }
  in.width = static_cast<std::uint32_t>(in.size());
  in.height = 1;
  TerrainMap map(TerrainMapConfig{});
  const Box3 region = map.keepBox(kBase.cast<float>());
  Cloud a, b;
  FilterCounts ca, cb;
  ca = filter.apply(in, cam.cast<float>(), region, a);
  test::pclFilterChain(fc, legs, in, cam.cast<float>(), region, b, cb);
  EXPECT_EQ(ca.input, cb.input);
  EXPECT_EQ(ca.finite, cb.finite);
  EXPECT_EQ(ca.in_range, cb.in_range);
  EXPECT_EQ(ca.output, cb.output);
  EXPECT_GT(cb.self, 50u) << "no leg point in the cloud: the test would not test the self-filter";
  EXPECT_LT(cb.in_region, cb.in_range) << "nothing outside the box: the test would not test the crop";
  // A point within float rounding of the box border may fall on the other side in one of the two.
  EXPECT_NEAR(static_cast<double>(ca.in_region), static_cast<double>(cb.in_region), 2.0);
  EXPECT_NEAR(static_cast<double>(ca.self), static_cast<double>(cb.self), 2.0);
  ASSERT_NEAR(static_cast<double>(a.size()), static_cast<double>(b.size()), 4.0);
  std::size_t j = 0, matched = 0;
  for (std::size_t i = 0; i < a.size() && j < b.size(); ++i) {
    // Walk both in order; skip a border point present in only one of them.
    while (j < b.size() && (a[i].getVector3fMap() - b[j].getVector3fMap()).norm() > 0.f &&
           (j + 1 < b.size()) && (a[i].getVector3fMap() - b[j + 1].getVector3fMap()).norm() <= 0.f)
      ++j;
    if (a[i].getVector3fMap() == b[j].getVector3fMap()) {
      ++matched;
      ++j;
    }
  }
  EXPECT_GE(matched + 4, b.size());
  EXPECT_GT(b.size(), 10000u);
}

TEST(ElevationGrid, MovingWindowKeepsWorldCellsConsistent) {
  Rig rig;
  const Scene scene = test::stripsScene(0.45, 0.3);
  TerrainMap map(rig.map_config);
  CloudFusion fusion(rig.filter_config);
  // Walk forward 0.5 m in 1 cm steps while observing: the map is spliced over the motion.
  for (int k = 0; k <= 50; ++k) observe(scene, rig, kBase + Eigen::Vector3d(0.01 * k, 0.003 * k, 0), 0.0, 1, map, fusion);
  const Eigen::Vector3d a(0.5, 0.15, 0.25), b(0.637, 0.071, 0.25);
  const ElevationGrid ga = grid(map, rig, a, 0.0), gb = grid(map, rig, b, 0.1);
  // Origins on the cell lattice.
  for (double o : {ga.geometry.origin.x(), ga.geometry.origin.y(), gb.geometry.origin.x(), gb.geometry.origin.y()})
    EXPECT_NEAR(o / ga.geometry.resolution, std::round(o / ga.geometry.resolution), 1e-9);
  std::size_t common = 0, strip_cells = 0;
  for (int i = 0; i < ga.geometry.rows; ++i)
    for (int j = 0; j < ga.geometry.cols; ++j) {
      const double x = ga.geometry.origin.x() + (i + 0.5) * ga.geometry.resolution, y = ga.geometry.origin.y() + (j + 0.5) * ga.geometry.resolution;
      int bi, bj;
      if (!gb.geometry.cellOf(Eigen::Vector2d(x, y), bi, bj)) continue;
      const float ha = ga.elevation[ga.geometry.index(i, j)], hb = gb.elevation[gb.geometry.index(bi, bj)];
      ASSERT_EQ(std::isnan(ha), std::isnan(hb)) << x << "," << y;
      if (std::isnan(ha)) continue;
      ++common;
      EXPECT_EQ(ha, hb);
      // And the world cell holds the world's height (cells away from strip borders).
      const double d = std::min(std::abs(std::fmod(x - 0.45, 0.5)), std::abs(std::fmod(x - 0.65, 0.5)));
      if (d > 0.03) {
        EXPECT_NEAR(ha, scene.heightAt(x, y), 0.003) << x << "," << y;
        strip_cells += scene.heightAt(x, y) > 0.1;
      }
    }
  EXPECT_GT(common, 1500u);
  EXPECT_GT(strip_cells, 200u);
}

TEST(TerrainMap, FreeSpaceClearsARemovedBox) {
  int clouds_to_clear[2] = {0, 0};  // clipped_carve with carve_interleave 1 and 3
  for (const auto& variant : {std::make_pair("clipped_carve", 1), std::make_pair("clipped_carve", 3),
                              std::make_pair("discretized", 1)}) {
    const char* mode = variant.first;
    Rig rig;
    rig.map_config.carve_interleave = variant.second;
    Scene with_box;
    const Box box{Eigen::Vector3d(0.45, -0.1, 0.0), Eigen::Vector3d(0.65, 0.1, 0.12)};
    with_box.boxes.push_back(box);
    const std::unique_ptr<TerrainMap> map_ptr = test::makeTerrainMap(mode, rig.map_config);
    TerrainMap& map = *map_ptr;
    CloudFusion fusion(rig.filter_config);
    observe(with_box, rig, kBase, 0.0, 5, map, fusion);
    int i, j;
    ElevationGrid g = grid(map, rig, kBase, 0.0);
    ASSERT_TRUE(g.geometry.cellOf(Eigen::Vector2d(0.55, 0.0), i, j));
    ASSERT_NEAR(g.elevation[g.geometry.index(i, j)], 0.12, 0.002) << mode;
    int cleared = 0;
    for (int k = 1; k <= 30; ++k) {  // box gone
      observe(Scene(), rig, kBase, 0.0, 1, map, fusion);
      g = grid(map, rig, kBase, 0.0);
      if (cleared == 0 && std::abs(g.elevation[g.geometry.index(i, j)]) <= 0.002) cleared = k;
    }
    EXPECT_NEAR(g.elevation[g.geometry.index(i, j)], 0.0, 0.002) << mode << " interleave " << variant.second;
    EXPECT_GT(cleared, 0);
    if (variant.first == std::string("clipped_carve")) clouds_to_clear[variant.second == 1 ? 0 : 1] = cleared;
    // With carving off, the stale top stays: the clearing above is the carving's doing.
    rig.map_config.carve_free_space = false;
    const std::unique_ptr<TerrainMap> raw_ptr = test::makeTerrainMap(mode, rig.map_config);
    TerrainMap& raw = *raw_ptr;
    observe(with_box, rig, kBase, 0.0, 5, raw, fusion);
    observe(Scene(), rig, kBase, 0.0, 30, raw, fusion);
    g = grid(raw, rig, kBase, 0.0);
    EXPECT_NEAR(g.elevation[g.geometry.index(i, j)], 0.12, 0.002) << mode;
  }
  // Interleaved carving (a third of the rays per cloud) clears at most ~3x slower.
  std::printf("clouds to clear the removed box: interleave 1: %d, interleave 3: %d\n", clouds_to_clear[0],
              clouds_to_clear[1]);
  EXPECT_LE(clouds_to_clear[1], 3 * clouds_to_clear[0] + 3);
}

// The clamped-free cache only skips updates that would not change the tree: a map with it and one
// without, fed the same noisy clouds along a walk with crops, hold identical leaves and columns.
TEST(TerrainMap, FreeCacheIsExact) {
  Rig rig;
  rig.cam.width = 64;
  rig.cam.height = 48;
  rig.map_config.keep_half_size = 1.0;
  rig.map_config.deferred_crop = true;
  TerrainMapConfig off = rig.map_config;
  off.free_cache = false;
  TerrainMap a(rig.map_config), b(off);
  CloudFusion fa(rig.filter_config), fb(rig.filter_config);
  Scene scene = test::stripsScene(0.5, 0.4, 6.0);
  std::size_t skipped = 0;
  for (int k = 0; k < 240; ++k) {
    // Walk 1.2 m forward and back, and a box appears half way (hits on voxels carved free before).
    if (k == 120) scene.boxes.push_back({Eigen::Vector3d(1.0, -0.2, 0.0), Eigen::Vector3d(1.2, 0.2, 0.2)});
    const double x = k < 120 ? 0.01 * k : 0.01 * (240 - k);
    const Eigen::Vector3d base(x, 0.0, 0.25);
    std::mt19937 ra(k), rb(k);
    const Eigen::Isometry3d cam = test::robotCameraPose(base, 0.0);
    const Cloud ca = test::render(scene, rig.cam, cam, &ra), cb = test::render(scene, rig.cam, cam, &rb);
    skipped += fa.process(ca, cam.cast<float>(), base.cast<float>(), a).insert.free_skipped;
    EXPECT_EQ(fb.process(cb, cam.cast<float>(), base.cast<float>(), b).insert.free_skipped, 0u);
    a.maintain(base.cast<float>());
    b.maintain(base.cast<float>());
    if (k % 40 == 39 || k == 239) {
      ASSERT_EQ(a.tree().size(), b.tree().size()) << k;
      std::size_t leaves = 0;
      for (auto it = a.tree().begin_leafs(), end = a.tree().end_leafs(); it != end; ++it) {
        const octomap::OcTreeNode* nb = b.tree().search(it.getKey(), it.getDepth());
        ASSERT_NE(nb, nullptr) << k;
        ASSERT_EQ(nb->getLogOdds(), it->getLogOdds()) << k;
        ++leaves;
      }
      EXPECT_GT(leaves, 1000u);
      ASSERT_EQ(a.columns().numCells(), b.columns().numCells()) << k;
      a.columns().forEach([&](std::uint16_t kx, std::uint16_t ky, const ColumnCell& c) {
        const auto* col = b.columns().column(kx, ky);
        ASSERT_NE(col, nullptr);
        bool found = false;
        for (const ColumnCell& d : *col) found = found || (d.kz == c.kz && d.z == c.z);
        EXPECT_TRUE(found);
      });
    }
  }
  EXPECT_GT(skipped, 10000u) << "the cache never skipped anything: the test would not test it";
}

TEST(TerrainMap, MergeStopCarvesNearlyAllOfTheFullTraversal) {
  Rig rig;
  const Scene scene = test::stripsScene();
  const Eigen::Isometry3d cam = test::robotCameraPose(kBase, 0.0);
  const Cloud c = test::render(scene, rig.cam, cam);
  rig.map_config.merge_stop_voxels = 0;  // walk every ray fully
  TerrainMap full(rig.map_config);
  CloudFusion fa(rig.filter_config);
  const FusionStats a = fa.process(c, cam.cast<float>(), kBase.cast<float>(), full);
  double last_cover = 0.0;
  for (int stop : {2, 4, 8, 16, 32}) {
    rig.map_config.merge_stop_voxels = stop;
    TerrainMap merged(rig.map_config);
    CloudFusion fb(rig.filter_config);
    const FusionStats b = fb.process(c, cam.cast<float>(), kBase.cast<float>(), merged);
    const double cover = static_cast<double>(b.insert.free_voxels) / static_cast<double>(a.insert.free_voxels);
    const double work = static_cast<double>(b.insert.ray_steps) / static_cast<double>(a.insert.ray_steps);
    std::cout << "merge_stop " << stop << ": carved " << 100 * cover << " % of the full traversal's voxels with "
              << 100 * work << " % of its steps\n";
    EXPECT_EQ(a.insert.occupied_voxels, b.insert.occupied_voxels);
    EXPECT_LE(b.insert.ray_steps, a.insert.ray_steps);
    EXPECT_LE(b.insert.free_voxels, a.insert.free_voxels);
    EXPECT_GE(cover, last_cover - 1e-9);  // more patience never carves less
    last_cover = cover;
  }
  EXPECT_GE(last_cover, 0.97);
}

// deferred: insert() never crops, TerrainMap::maintain() runs after each cloud (as the nodelets do
// after publishing the grid).
void longWalk(bool deferred) {
  Rig rig;
  rig.cam.width = 48;
  rig.cam.height = 36;
  rig.map_config.keep_half_size = 1.0;
  rig.map_config.deferred_crop = deferred;
  std::size_t crops = 0;
  const Scene scene = test::stripsScene(0.5, 0.4, 200.0);
  TerrainMap map(rig.map_config);
  CloudFusion fusion(rig.filter_config);
  std::size_t mem_early = 0, mem_max_late = 0, nodes_max_late = 0;
  const double half = rig.map_config.keep_half_size + rig.map_config.crop_distance;
  for (int k = 0; k < 10000; ++k) {
    // A 100 m zig-zag walk: 1 cm per cloud along x, +-1 m sideways.
    const double s = 0.01 * k;
    const Eigen::Vector3d base(s, std::sin(0.1 * s), 0.25);
    const double yaw = std::atan(0.1 * std::cos(0.1 * s));
    const bool due = map.cropDue(base.cast<float>());
    observe(scene, rig, base, yaw, 1, map, fusion);
    if (deferred) {
      EXPECT_EQ(map.cropDue(base.cast<float>()), due) << "insert() cropped although deferred, k = " << k;
      const double ms = map.maintain(base.cast<float>());
      EXPECT_EQ(ms > 0.0, due) << k;
      EXPECT_FALSE(map.cropDue(base.cast<float>())) << k;
      crops += ms > 0.0;
    }
    if (k >= 500 && k < 1000) mem_early = std::max(mem_early, map.memoryBytes());
    if (k >= 1000) {
      mem_max_late = std::max(mem_max_late, map.memoryBytes());
      nodes_max_late = std::max(nodes_max_late, map.tree().size());
    }
    if (k % 1000 == 999) {
      // Everything the map holds lies within the kept box plus one crop hysteresis.
      double x0, y0, z0, x1, y1, z1;
      const_cast<BoundedOcTree&>(map.tree()).getMetricMin(x0, y0, z0);
      const_cast<BoundedOcTree&>(map.tree()).getMetricMax(x1, y1, z1);
      EXPECT_GE(x0, base.x() - half - 0.1) << k;
      EXPECT_LE(x1, base.x() + half + 0.1) << k;
      EXPECT_GE(y0, base.y() - half - 0.1) << k;
      EXPECT_LE(y1, base.y() + half + 0.1) << k;
    }
  }
  EXPECT_GT(mem_early, 0u);
  EXPECT_LE(mem_max_late, mem_early * 3 / 2) << "early " << mem_early << " late max " << mem_max_late;
  // Independent bound: the kept box (with hysteresis) at full 2 cm resolution over the height band
  // the camera can see (<= 0.35 m) could not hold more leaves than this.
  const double bound = std::pow(2 * half / 0.02, 2) * (0.35 / 0.02) * 8.0 / 7.0;
  EXPECT_LT(static_cast<double>(nodes_max_late), bound);
  // 100 m / crop_distance (0.25 m) = 400 crops by distance, plus the first.
  if (deferred) {
    EXPECT_NEAR(static_cast<double>(crops), 100.0 / rig.map_config.crop_distance, 20.0);
  }
}

TEST(TerrainMap, MemoryStaysBoundedOverALongWalk) { longWalk(false); }
TEST(TerrainMap, MemoryStaysBoundedOverALongWalkWithDeferredCrop) { longWalk(true); }

TEST(EdgeDetector, StepAndUnknownPropagation) {
  ElevationGrid g;
  g.geometry.rows = 10;
  g.geometry.cols = 8;
  g.geometry.resolution = 0.02;
  g.elevation.assign(80, 0.f);
  for (int i = 5; i < 10; ++i)
    for (int j = 0; j < 8; ++j) g.elevation[i * 8 + j] = 0.1f;  // step between rows 4 and 5
  g.elevation[2 * 8 + 2] = std::numeric_limits<float>::quiet_NaN();
  computeEdges(EdgeDetectorConfig{}, g);
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 8; ++j) {
      const float e = g.edge[g.geometry.index(i, j)];
      const bool border = i == 0 || j == 0 || i == 9 || j == 7;
      const bool near_nan = std::abs(i - 2) <= 1 && std::abs(j - 2) <= 1;
      if (border || near_nan) {
        EXPECT_TRUE(std::isnan(e)) << i << "," << j;
      } else if (i == 4 || i == 5) {
        EXPECT_FLOAT_EQ(e, 0.1f) << i << "," << j;
      } else {
        EXPECT_FLOAT_EQ(e, 0.f) << i << "," << j;
      }
    }
}

/// Bitwise equality of two grids' geometry and layers (NaN == NaN).
void expectSameGrid(const ElevationGrid& a, const ElevationGrid& b) {
  ASSERT_EQ(a.geometry.rows, b.geometry.rows);
  ASSERT_EQ(a.geometry.cols, b.geometry.cols);
  EXPECT_EQ(a.geometry.origin, b.geometry.origin);
  ASSERT_EQ(a.elevation.size(), b.elevation.size());
  ASSERT_EQ(a.edge.size(), b.edge.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < a.elevation.size(); ++k) {
    const auto same = [](float x, float y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
    differ += !same(a.elevation[k], b.elevation[k]) || !same(a.edge[k], b.edge[k]);
  }
  EXPECT_EQ(differ, 0u);
}

// The mapper runs the same filter + insertion + extraction as the separate pieces: the strips walk
// inserted through it gives the grid the pieces give, also while another thread extracts all along.
TEST(ElevationMapper, MatchesThePiecesAndExtractsDuringInsertion) {
  Rig rig;
  rig.map_config.deferred_crop = true;
  ElevationMapperConfig config{rig.map_config, rig.filter_config, rig.grid_config, rig.edge_config};
  ElevationMapper mapper(config);
  TerrainMap map(rig.map_config);
  CloudFusion fusion(rig.filter_config);
  const Scene scene = test::stripsScene(0.5, 0.4, 3.0);
  RobotPose pose;
  EXPECT_FALSE(mapper.latestPose(pose));
  std::atomic<bool> done{false};
  std::size_t extractions = 0, known_max = 0;
  std::thread reader([&] {
    while (!done) {
      RobotPose p;
      mapper.latestPose(p);
      known_max = std::max(known_max, mapper.extract(p).numKnown());
      ++extractions;
    }
  });
  for (int k = 0; k < 40; ++k) {
    pose.position = Eigen::Vector3d(0.01 * k, 0.0, 0.25);
    const Eigen::Isometry3d cam = test::robotCameraPose(pose.position, 0.0);
    const Cloud cloud = test::render(scene, rig.cam, cam);
    const FusionStats a = mapper.insert(cloud, cam.cast<float>(), pose, {});
    const FusionStats b = fusion.process(cloud, cam.cast<float>(), pose.position.cast<float>(), map);
    EXPECT_EQ(a.counts.output, b.counts.output);
    EXPECT_EQ(a.insert.occupied_voxels, b.insert.occupied_voxels);
    mapper.maintain();
    map.maintain(pose.position.cast<float>());
  }
  done = true;
  reader.join();
  EXPECT_GT(extractions, 0u);
  RobotPose latest;
  ASSERT_TRUE(mapper.latestPose(latest));
  EXPECT_EQ(latest.position, pose.position);
  ElevationGrid reference;
  buildElevationGrid(map, rig.grid_config, rig.edge_config, pose.position, 0.0, reference);
  const ElevationGrid g = mapper.extract(latest);
  expectSameGrid(g, reference);
  EXPECT_GT(g.numKnown(), 1000u);
  EXPECT_LE(known_max, g.geometry.size());
  EXPECT_EQ(mapper.size().tree_nodes, map.tree().size());
  // clear() forgets the map, not the pose.
  mapper.clear();
  EXPECT_EQ(mapper.extract(latest).numKnown(), 0u);
  EXPECT_TRUE(mapper.latestPose(latest));
}

TEST(ElevationMapper, RejectsInconsistentConfig) {
  ElevationMapperConfig config;
  config.filter.voxel_size = 0.03;  // != terrain_map.resolution
  EXPECT_THROW(ElevationMapper{config}, hexapod_description::ParameterError);
  config.filter.voxel_size = 0.0;
  config.grid.band_max = config.map.band_max + 0.1;  // grid band outside the map band
  EXPECT_THROW(ElevationMapper{config}, hexapod_description::ParameterError);
}

TEST(Config, ValidateNamesParameterValueAndRange) {
  TerrainMapConfig m;
  m.resolution = 0.0;
  try {
    m.validate();
    FAIL() << "no throw";
  } catch (const hexapod_description::ParameterError& e) {
    EXPECT_EQ(e.name(), "terrain_map.resolution");
    EXPECT_NE(std::string(e.what()).find("= 0 "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[0.005, 0.5]"), std::string::npos) << e.what();
  }
  ElevationGridConfig g;
  g.resolution = 0.03;
  EXPECT_THROW(g.validate(0.02), hexapod_description::ParameterError);
  g.resolution = 0.04;
  EXPECT_NO_THROW(g.validate(0.02));
  CloudFilterConfig f;
  f.max_depth = 0.05;
  EXPECT_THROW(f.validate(), hexapod_description::ParameterError);
  EXPECT_THROW(test::makeTerrainMap("fast", TerrainMapConfig()), hexapod_description::ParameterError);
}
