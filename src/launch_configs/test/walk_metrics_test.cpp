// hexapod_sim::WalkMetrics against hand-made contact histories with known answers.
#include <gtest/gtest.h>

#include <hexapod_sim/walk_metrics.h>

using hexapod_sim::Terrain;
using hexapod_sim::TerrainBox;
using hexapod_sim::WalkMetrics;

namespace {

Terrain boxTerrain() {
  Terrain t;  // ground plane at 0 and a 0.2 m wide, 0.12 m high strip centred at x = 1
  TerrainBox b;
  b.size = Eigen::Vector3d(0.2, 2.0, 0.12);
  b.position = Eigen::Vector3d(1.0, 0.0, 0.06);
  t.boxes.push_back(b);
  return t;
}

struct Trace {
  WalkMetrics m;
  double t = 0;
  Trace(const Terrain* terrain) : m(1, terrain) {}
  void tick(bool contact, double slip, const Eigen::Vector3d& p, double roll = 0, bool rec = true) {
    Eigen::Quaterniond q(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
    m.update(t, {contact}, {slip}, {p}, Eigen::Vector3d(p.x(), p.y(), 0.3), q, rec);
    t += 1e-3;
  }
};

}  // namespace

TEST(WalkMetrics, SlidingStanceIsOneSlip) {
  Terrain flat = hexapod_sim::flatTerrain();
  Trace r(&flat);
  for (int k = 0; k < 100; ++k) r.tick(false, 0, {0, 0, 0});
  // touchdown, 30 ms settle with a large impact speed (ignored), then 0.1 s sliding at 0.5 m/s = 5 cm
  for (int k = 0; k < 30; ++k) r.tick(true, 2.0, {0, 0, 0});
  for (int k = 0; k < 100; ++k) r.tick(true, 0.5, {0, 0, 0});
  for (int k = 0; k < 200; ++k) r.tick(true, 0.0, {0, 0, 0});
  auto t = r.m.totals();
  EXPECT_EQ(t.touchdowns, 1);
  EXPECT_EQ(t.slips, 1);
  EXPECT_EQ(t.edge_touchdowns, 0);
}

TEST(WalkMetrics, SmallSlideAndImpactAreNotSlips) {
  Terrain flat = hexapod_sim::flatTerrain();
  Trace r(&flat);
  for (int k = 0; k < 20; ++k) r.tick(true, 5.0, {0, 0, 0});   // impact inside settle time
  for (int k = 0; k < 30; ++k) r.tick(true, 0.5, {0, 0, 0});   // 1.5 cm < 2 cm
  // a 10 ms contact loss does not start a new stance, so the sliding is not reset but stays below 2 cm
  for (int k = 0; k < 10; ++k) r.tick(false, 0, {0, 0, 0});
  for (int k = 0; k < 8; ++k) r.tick(true, 0.5, {0, 0, 0});    // +0.4 cm
  auto t = r.m.totals();
  EXPECT_EQ(t.touchdowns, 1);
  EXPECT_EQ(t.slips, 0);
}

TEST(WalkMetrics, SlipsCountOncePerStanceAndOnlyWhileRecording) {
  Terrain flat = hexapod_sim::flatTerrain();
  Trace r(&flat);
  for (int step = 0; step < 3; ++step) {
    for (int k = 0; k < 300; ++k) r.tick(true, 0.5, {0, 0, 0}, 0, step != 1);  // 13.5 cm of sliding
    for (int k = 0; k < 100; ++k) r.tick(false, 0, {0, 0, 0}, 0, step != 1);
  }
  auto t = r.m.totals();
  EXPECT_EQ(t.touchdowns, 2);
  EXPECT_EQ(t.slips, 2);
}

TEST(WalkMetrics, TouchdownsNearStripEdgesAreFound) {
  Terrain strip = boxTerrain();
  Trace r(&strip);
  const double xs[] = {0.5, 0.91, 0.88, 1.0, 1.08, 1.115, 0.86};  // strip spans x in [0.9, 1.1]
  const bool near[] = {false, true, true, false, true, true, false};
  int expected = 0;
  for (int k = 0; k < 7; ++k) {
    expected += near[k];
    for (int i = 0; i < 50; ++i) r.tick(true, 0, {xs[k], 0, 0});
    for (int i = 0; i < 50; ++i) r.tick(false, 0, {xs[k], 0, 0});
    EXPECT_EQ(r.m.totals().edge_touchdowns, expected) << "touchdown at x = " << xs[k];
  }
  EXPECT_EQ(r.m.totals().touchdowns, 7);
}

TEST(WalkMetrics, AttitudeVarianceAndFall) {
  Terrain flat = hexapod_sim::flatTerrain();
  Trace r(&flat);
  const double a = 0.05;
  for (int k = 0; k < 10000; ++k) r.tick(false, 0, {0, 0, 0}, a * std::sin(2 * M_PI * k / 1000.0));
  auto t = r.m.totals();
  EXPECT_NEAR(t.roll_variance, a * a / 2, 1e-6);
  EXPECT_NEAR(t.pitch_variance, 0.0, 1e-12);
  EXPECT_NEAR(t.roll_max, a, 1e-4);
  EXPECT_FALSE(t.fell);
  r.tick(false, 0, {0, 0, 0}, 0.8);
  EXPECT_TRUE(r.m.totals().fell);
}
