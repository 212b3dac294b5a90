// launch_configs/estimation_metrics.h against hand-computable cases: the map error of a grid offset by a
// known height, an estimate error that must be compensated, strip edges that must be skipped, the
// estimator's error metrics and the stamp pairing.
#include <gtest/gtest.h>

#include <hexapod_sim/terrain.h>
#include <launch_configs/estimation_metrics.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

using hexapod_description::TerrainGrid;
using launch_configs::accumulateMapError;
using launch_configs::BodyState;
using launch_configs::EstimatorErrorMetrics;
using launch_configs::MapErrorOptions;
using launch_configs::MapErrorStats;
using launch_configs::StampPairer;
using launch_configs::StatePair;

namespace {

// Ground at 0 and one 0.2 m wide, 0.1 m high strip across y with x in [0.9, 1.1].
hexapod_sim::Terrain stripTerrain() {
  hexapod_sim::Terrain t;
  hexapod_sim::TerrainBox b;
  b.size = Eigen::Vector3d(0.2, 4.0, 0.1);
  b.position = Eigen::Vector3d(1.0, 0.0, 0.05);
  t.boxes.push_back(b);
  return t;
}

// A 2 x 1 m map at 2 cm in the estimate's frame, centred on (cx, cy), filled from `height(x, y)`.
template <typename F>
TerrainGrid makeMap(double cx, double cy, F height) {
  TerrainGrid g;
  g.geometry.resolution = 0.02;
  g.geometry.rows = 100;
  g.geometry.cols = 50;
  g.geometry.origin = Eigen::Vector2d(cx - 1.0, cy - 0.5);
  g.elevation.resize(g.geometry.size());
  for (int i = 0; i < g.geometry.rows; ++i)
    for (int j = 0; j < g.geometry.cols; ++j) {
      const Eigen::Vector2d c = g.geometry.cellCenter(i, j);
      g.elevation[g.geometry.index(i, j)] = static_cast<float>(height(c.x(), c.y()));
    }
  g.edge.assign(g.geometry.size(), 0.0f);
  return g;
}

BodyState body(double x, double y, double z, double yaw) {
  BodyState s;
  s.position = Eigen::Vector3d(x, y, z);
  s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return s;
}

}  // namespace

TEST(MapError, FlatMapOffsetByTwoCentimetres) {
  const hexapod_sim::Terrain flat = hexapod_sim::flatTerrain();
  const auto truth = [&](double x, double y) { return hexapod_sim::terrainHeightAt(flat, x, y); };
  const TerrainGrid map = makeMap(0.3, 0.0, [](double, double) { return 0.02; });
  const BodyState pose = body(0.0, 0.0, 0.25, 0.0);
  MapErrorStats s;
  accumulateMapError(map, pose, pose, truth, MapErrorOptions{}, s);
  EXPECT_NEAR(s.rmse(), 0.02, 1e-6);
  EXPECT_NEAR(s.bias(), 0.02, 1e-6);
  // the footprint |x| < 0.5, |y| < 0.4 around the body: x in [-0.5, 0.5) of the map's [-0.7, 1.3) are
  // 50 rows, y in [-0.4, 0.4) 40 columns
  EXPECT_EQ(s.cells, 50u * 40u);
  EXPECT_EQ(s.maps, 1u);
}

TEST(MapError, UnknownCellsAreNotCompared) {
  const hexapod_sim::Terrain flat = hexapod_sim::flatTerrain();
  const auto truth = [&](double x, double y) { return hexapod_sim::terrainHeightAt(flat, x, y); };
  TerrainGrid map = makeMap(0.3, 0.0, [](double, double) { return 0.0; });
  for (std::size_t k = 0; k < map.elevation.size(); k += 2) map.elevation[k] = std::numeric_limits<float>::quiet_NaN();
  MapErrorStats s;
  accumulateMapError(map, body(0, 0, 0.25, 0), body(0, 0, 0.25, 0), truth, MapErrorOptions{}, s);
  EXPECT_EQ(s.cells, 50u * 40u / 2);
  EXPECT_NEAR(s.rmse(), 0.0, 1e-9);
}

TEST(MapError, StripEdgesAreSkippedAndTheStripIsCompared) {
  const hexapod_sim::Terrain strip = stripTerrain();
  const auto truth = [&](double x, double y) { return hexapod_sim::terrainHeightAt(strip, x, y); };
  // the body at x = 0.8: the footprint x in [0.3, 1.3) covers the strip [0.9, 1.1] and both its edges
  const BodyState pose = body(0.8, 0.0, 0.35, 0.0);
  // a map that is right everywhere except in the cells next to the edges, which hold a 5 cm error
  const TerrainGrid map = makeMap(1.1, 0.0, [&](double x, double y) {
    const bool next_to_edge = std::abs(x - 0.9) < 0.02 || std::abs(x - 1.1) < 0.02;
    return truth(x, y) + (next_to_edge ? 0.05 : 0.0);
  });
  MapErrorStats s;
  accumulateMapError(map, pose, pose, truth, MapErrorOptions{}, s);
  EXPECT_NEAR(s.rmse(), 0.0, 1e-6) << "an edge cell was compared";
  // rows of the footprint: x centres 0.31 .. 1.29 (50); the edge rows are those whose centre or a
  // neighbour at +-2 cm is on the other side of x = 0.9 or 1.1: centres 0.89, 0.91, 1.09, 1.11 (4 rows)
  EXPECT_EQ(s.cells, (50u - 4u) * 40u);

  // a map 1 cm too low on the strip top (x in [0.92, 1.08]: 8 rows of 46) and right elsewhere
  const TerrainGrid low = makeMap(1.1, 0.0, [&](double x, double y) {
    return truth(x, y) - (x > 0.9 && x < 1.1 ? 0.01 : 0.0);
  });
  MapErrorStats s2;
  accumulateMapError(low, pose, pose, truth, MapErrorOptions{}, s2);
  EXPECT_NEAR(s2.rmse(), 0.01 * std::sqrt(8.0 / 46.0), 1e-6);
}

namespace {
// The map's edge layer as the span of its own 3x3 elevation neighbourhood, moved `shift` rows along +x.
void setEdgesFromElevation(TerrainGrid& map, int shift) {
  const auto& g = map.geometry;
  map.edge.assign(g.size(), 0.0f);
  for (int i = 1; i + 1 < g.rows; ++i)
    for (int j = 1; j + 1 < g.cols; ++j) {
      float lo = 1e9f, hi = -1e9f;
      for (int di = -1; di <= 1; ++di)
        for (int dj = -1; dj <= 1; ++dj) {
          lo = std::min(lo, map.elevation[g.index(i + di, j + dj)]);
          hi = std::max(hi, map.elevation[g.index(i + di, j + dj)]);
        }
      if (g.inside(i + shift, j)) map.edge[g.index(i + shift, j)] = hi - lo;
    }
}
}  // namespace

TEST(MapError, EdgesFoundWithinOneCell) {
  const hexapod_sim::Terrain strip = stripTerrain();
  const auto truth = [&](double x, double y) { return hexapod_sim::terrainHeightAt(strip, x, y); };
  const BodyState pose = body(0.8, 0.0, 0.35, 0.0);
  TerrainGrid map = makeMap(1.1, 0.0, truth);
  // true edge rows (3x3 span 0.1 m >= 0.06): centres 0.89, 0.91, 1.09, 1.11, 40 cells each
  setEdgesFromElevation(map, 0);
  MapErrorStats exact;
  accumulateMapError(map, pose, pose, truth, MapErrorOptions{}, exact);
  EXPECT_EQ(exact.true_edges, 4u * 40u);
  EXPECT_EQ(exact.edges_found, exact.true_edges);
  EXPECT_EQ(exact.edges_detected, 4u * 40u);
  EXPECT_DOUBLE_EQ(exact.edgeRecall(), 1.0);
  EXPECT_DOUBLE_EQ(exact.edgePrecision(), 1.0);

  setEdgesFromElevation(map, 1);  // one cell off: still found, still right
  MapErrorStats one;
  accumulateMapError(map, pose, pose, truth, MapErrorOptions{}, one);
  EXPECT_DOUBLE_EQ(one.edgeRecall(), 1.0);
  EXPECT_DOUBLE_EQ(one.edgePrecision(), 1.0);

  setEdgesFromElevation(map, 3);  // three cells off: missed, and every detection is false
  MapErrorStats three;
  accumulateMapError(map, pose, pose, truth, MapErrorOptions{}, three);
  EXPECT_EQ(three.true_edges, 4u * 40u);
  EXPECT_DOUBLE_EQ(three.edgeRecall(), 0.0);
  EXPECT_DOUBLE_EQ(three.edgePrecision(), 0.0);

  map.edge.assign(map.geometry.size(), 0.0f);  // no edges in the map
  MapErrorStats none;
  accumulateMapError(map, pose, pose, truth, MapErrorOptions{}, none);
  EXPECT_DOUBLE_EQ(none.edgeRecall(), 0.0);
  EXPECT_EQ(none.edges_detected, 0u);
  EXPECT_TRUE(std::isnan(none.edgePrecision()));
}

TEST(MapError, TheEstimatesDriftIsCompensated) {
  const hexapod_sim::Terrain strip = stripTerrain();
  const auto truth = [&](double x, double y) { return hexapod_sim::terrainHeightAt(strip, x, y); };
  // truth: body at (0.8, 0.1, 0.35), yaw 0. The estimate has drifted: it believes (0.75, 0.12, 0.33) with
  // a yaw of 3 degrees, and its map (built on the estimate) is exact in the estimate's frame.
  const BodyState tr = body(0.8, 0.1, 0.35, 0.0);
  const BodyState es = body(0.75, 0.12, 0.33, 3.0 * M_PI / 180.0);
  const Eigen::Rotation2Dd true_to_est(3.0 * M_PI / 180.0);
  const auto est_height = [&](double x, double y) {  // the true terrain seen in the estimate's frame
    const Eigen::Vector2d pt = tr.position.head<2>() + true_to_est.inverse() * (Eigen::Vector2d(x, y) - es.position.head<2>());
    return truth(pt.x(), pt.y()) + (es.position.z() - tr.position.z());
  };
  const TerrainGrid map = makeMap(1.05, 0.12, est_height);
  MapErrorStats s;
  accumulateMapError(map, es, tr, truth, MapErrorOptions{}, s);
  EXPECT_GT(s.cells, 1000u);
  EXPECT_NEAR(s.rmse(), 0.0, 1e-6) << "the estimate's error was not compensated";

  // not compensating (pretending the estimate were the truth) leaves the 2 cm height error and misplaced strips
  MapErrorStats raw;
  accumulateMapError(map, es, es, truth, MapErrorOptions{}, raw);
  EXPECT_GT(raw.rmse(), 0.019);
}

TEST(EstimatorError, DriftAndRmsFromKnownErrors) {
  EstimatorErrorMetrics m;
  for (int k = 0; k < 100; ++k) {
    StatePair s;
    s.truth = body(0.01 * k, 0.0, 0.25, 0.0);
    s.truth.velocity = Eigen::Vector3d(0.15, 0, 0);
    s.estimate = body(0.01 * k + 0.03, 0.04, 0.26, 0.5 * M_PI / 180.0);
    // roll error alternating +-1 degree, pitch error 0
    s.estimate.orientation = s.estimate.orientation * Eigen::AngleAxisd((k % 2 ? 1.0 : -1.0) * M_PI / 180.0, Eigen::Vector3d::UnitX());
    s.estimate.velocity = Eigen::Vector3d(0.15, 0.02, 0);
    m.add(s);
  }
  const auto t = m.totals();
  EXPECT_EQ(t.samples, 100u);
  EXPECT_NEAR(t.pos_drift_m, 0.05, 1e-9);  // hypot(0.03, 0.04)
  EXPECT_NEAR(t.z_err_m, 0.01, 1e-9);
  EXPECT_NEAR(t.yaw_drift_deg, 0.5, 1e-6);
  EXPECT_NEAR(t.roll_rms_deg, 1.0, 1e-6);
  EXPECT_NEAR(t.pitch_rms_deg, 0.0, 1e-6);
  EXPECT_NEAR(t.rp_rms_deg, std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(t.vel_rms, 0.02, 1e-9);
}

TEST(EstimatorError, YawErrorWrapsAround) {
  EstimatorErrorMetrics m;
  StatePair s;
  s.truth = body(0, 0, 0, M_PI - 0.01);
  s.estimate = body(0, 0, 0, -M_PI + 0.01);
  m.add(s);
  EXPECT_NEAR(m.totals().yaw_drift_deg, 0.02 * 180.0 / M_PI, 1e-6);
}

TEST(StampPairer, PairsNearestWithinToleranceInEitherOrder) {
  StampPairer p(0.005);
  std::vector<std::pair<double, double>> got;  // (truth stamp, estimate stamp)
  const auto out = [&](const StatePair& s) { got.emplace_back(s.truth.stamp, s.estimate.stamp); };
  auto at = [](double t) {
    BodyState b;
    b.stamp = t;
    return b;
  };
  // truth first, then the estimate of the same stamp
  p.addTruth(at(1.000), out);
  EXPECT_TRUE(got.empty());
  p.addEstimate(at(1.000), out);
  ASSERT_EQ(got.size(), 1u);
  // estimate first, 1 ms late relative to the truth
  p.addEstimate(at(1.006), out);
  p.addTruth(at(1.005), out);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_DOUBLE_EQ(got[1].second, 1.006);
  // an estimate before the truth waits for a later one, which is nearer
  p.addEstimate(at(1.008), out);
  p.addTruth(at(1.010), out);
  EXPECT_EQ(got.size(), 2u);
  p.addEstimate(at(1.0105), out);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_DOUBLE_EQ(got[2].second, 1.0105);
  // a truth sample with no estimate within 5 ms is dropped and counted
  p.addTruth(at(1.100), out);
  p.addEstimate(at(1.200), out);
  EXPECT_EQ(got.size(), 3u);
  EXPECT_EQ(p.unpaired(), 1u);
  EXPECT_EQ(p.paired(), 3u);
  EXPECT_NEAR(p.maxStampDifference(), 0.001, 1e-9);  // the pair (1.005, 1.006)
}
