// Eq. 13 cycloid: boundary values, zero velocity at lift-off and touchdown, apex height, velocity = the
// finite-difference derivative, retargeting, downward search; Eq. 14-15 impedance.
#include "hexapod_control/swing_trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

using hexapod_control::SwingImpedance;
using hexapod_control::SwingTrajectory;
using Eigen::Vector3d;

TEST(SwingTrajectory, BoundaryValuesAndVelocities) {
  SwingTrajectory::Config c;
  c.step_height = 0.12;
  SwingTrajectory s(c);
  const Vector3d a(0.1, -0.2, 0.02), b(0.3, -0.1, 0.14);
  s.start(a, b, 0.4);
  Vector3d p, v;
  s.evaluate(0.0, p, v);
  EXPECT_LT((p - a).norm(), 1e-12);
  EXPECT_LT(v.norm(), 1e-12);
  s.evaluate(0.4 - 1e-12, p, v);
  EXPECT_LT((p - b).norm(), 1e-9);
  EXPECT_LT(v.norm(), 1e-8);
  // mid swing: half way horizontally, z = mean + h_z
  s.evaluate(0.2, p, v);
  EXPECT_NEAR(p.x(), 0.2, 1e-12);
  EXPECT_NEAR(p.z(), 0.08 + 0.12, 1e-12);
  // velocity equals the numerical derivative
  for (double t : {0.05, 0.13, 0.27, 0.36}) {
    Vector3d p1, p2, v1;
    s.evaluate(t - 1e-6, p1, v1);
    s.evaluate(t + 1e-6, p2, v1);
    s.evaluate(t, p, v);
    EXPECT_LT((v - (p2 - p1) / 2e-6).norm(), 1e-6);
  }
}

TEST(SwingTrajectory, RetargetKeepsStartAndMovesTheEnd) {
  SwingTrajectory s(SwingTrajectory::Config{});
  s.start(Vector3d::Zero(), Vector3d(0.2, 0, 0), 0.3);
  Vector3d p0, v0, p1, v1;
  s.evaluate(0.05, p0, v0);
  s.retarget(Vector3d(0.25, 0.02, 0));
  s.evaluate(0.05, p1, v1);
  // the change is weighted by (xi - sin xi)/2pi, small early in the swing
  const double xi = 2 * M_PI * 0.05 / 0.3;
  EXPECT_NEAR((p1 - p0).x(), 0.05 * (xi - std::sin(xi)) / (2 * M_PI), 1e-12);
  s.evaluate(0.3 - 1e-12, p1, v1);
  EXPECT_LT((p1 - Vector3d(0.25, 0.02, 0)).norm(), 1e-9);
}

TEST(SwingTrajectory, SearchesDownwardAfterTheSwing) {
  SwingTrajectory::Config c;
  c.search_speed = 1.5;
  c.max_search_depth = 0.2;
  SwingTrajectory s(c);
  s.start(Vector3d::Zero(), Vector3d(0.2, 0, 0), 0.3);
  Vector3d p, v;
  s.evaluate(0.4, p, v);
  EXPECT_NEAR(p.z(), -0.15, 1e-12);
  EXPECT_NEAR(v.z(), -1.5, 1e-12);
  EXPECT_NEAR(p.x(), 0.2, 1e-12);
  s.evaluate(1.0, p, v);
  EXPECT_NEAR(p.z(), -0.2, 1e-12);
  EXPECT_NEAR(v.norm(), 0.0, 1e-12);
}

namespace {
/// Eq. 13 written out independently of SwingTrajectory (the blind path must stay this, bit for bit).
void cycloidReference(const Vector3d& a, const Vector3d& b, double hz, double T, double t, Vector3d& p, Vector3d& v) {
  const double two_pi = 2.0 * M_PI;
  const double xi = two_pi * std::max(t, 0.0) / T;
  const double dxi = two_pi / T;
  const Vector3d d = b - a;
  p = a + d * (xi - std::sin(xi)) / two_pi;
  p.z() += 0.5 * hz * (1.0 - std::cos(xi));
  v = d * (1.0 - std::cos(xi)) / two_pi * dxi;
  v.z() += 0.5 * hz * std::sin(xi) * dxi;
}

constexpr double kRadius = 0.02;  // foot radius of the tests [m]

/// The terrain under a foot sphere centred above (x, y): the highest height within its radius (+1 cm), sampled.
double under(const hexapod_control::HeightFunction& h, double x, double y, double r) {
  double top = -1e9;
  for (double dx = -r; dx <= r + 1e-12; dx += r / 4)
    for (double dy = -r; dy <= r + 1e-12; dy += r / 4)
      if (dx * dx + dy * dy <= r * r + 1e-12) top = std::max(top, h(x + dx, y + dy));
  return top;
}

/// Checks a terrain-aware swing over `h` from a to b: end points, zero end velocities, velocity = derivative,
/// no jump, never below the terrain, and `margin` above it away from the end points.
void checkSwingOver(const hexapod_control::HeightFunction& h, const Vector3d& a, const Vector3d& b,
                    const std::string& what) {
  SwingTrajectory::Config c;
  SwingTrajectory s(c);
  s.setTerrain(h, kRadius);
  const double T = 0.3;
  s.start(a, b, T);
  ASSERT_TRUE(s.terrainPlan().active) << what;
  EXPECT_TRUE(s.terrainPlan().clears) << what;
  Vector3d p, v, prev;
  s.evaluate(0.0, p, v);
  EXPECT_LT((p - a).norm(), 1e-12) << what;
  EXPECT_LT(v.norm(), 1e-12) << what;
  s.evaluate(T - 1e-9, p, v);
  EXPECT_LT((p - b).norm(), 1e-6) << what;
  EXPECT_LT(v.norm(), 1e-3) << what;
  double apex = -1e9;
  const double dil = kRadius + 0.01;
  prev = a;
  for (double t = 0.0; t < T; t += 1e-4) {
    s.evaluate(t, p, v);
    EXPECT_LT((p - prev).norm(), 1e-3) << what << " jump at " << t;  // <= 10 m/s over 0.1 ms
    prev = p;
    apex = std::max(apex, p.z());
    const double ground = under(h, p.x(), p.y(), kRadius);
    EXPECT_GE(p.z(), ground + kRadius - 1e-9) << what << " inside the terrain at t = " << t;
    const double d0 = (p - a).head<2>().norm(), d1 = (p - b).head<2>().norm();
    if (d0 > dil + 0.01 && d1 > dil + 0.01) {
      EXPECT_GE(p.z(), ground + kRadius + c.terrain_margin - 1e-6) << what << " below the margin at t = " << t;
    }
    if (t > 1e-3 && t < T - 1e-3) {  // velocity = central difference
      Vector3d p1, p2, w;
      s.evaluate(t - 1e-6, p1, w);
      s.evaluate(t + 1e-6, p2, w);
      EXPECT_LT((v - (p2 - p1) / 2e-6).norm(), 1e-4) << what << " at " << t;
    }
  }
  EXPECT_GE(apex, s.terrainPlan().profile_max + c.terrain_margin - 1e-9) << what;
  EXPECT_GE(apex, 0.5 * (a.z() + b.z()) + c.step_height - 1e-9) << what;  // never lower than the cycloid's
}
}  // namespace

TEST(TerrainSwing, ClearsARiserAheadOfTheFoot) {
  // a 0.10 m step 2 cm (foot surface 0 cm) and 10 cm ahead of the foot: up, across, down onto the step
  for (const double riser : {0.04, 0.10, 0.2}) {
    auto h = [riser](double x, double) { return x >= riser ? 0.10 : 0.0; };
    checkSwingOver(h, Vector3d(0, 0.05, kRadius), Vector3d(0.3, 0.05, 0.10 + kRadius), "step up, riser at " + std::to_string(riser));
    // and down: from the step to the ground beyond the riser
    auto g = [riser](double x, double) { return x < riser ? 0.10 : 0.0; };
    checkSwingOver(g, Vector3d(0, 0, 0.10 + kRadius), Vector3d(0.3, 0, kRadius), "step down, riser at " + std::to_string(riser));
  }
}

TEST(TerrainSwing, ClearsAStripTallerThanTheCycloidAndStepsOverAPit) {
  // a 0.25 m high strip between two footholds on the ground: the cycloid (apex 0.15 m) would hit it
  auto strip = [](double x, double) { return x > 0.12 && x < 0.18 ? 0.25 : 0.0; };
  checkSwingOver(strip, Vector3d(0, 0, kRadius), Vector3d(0.3, 0, kRadius), "strip");
  {
    SwingTrajectory s(SwingTrajectory::Config{});
    s.setTerrain(strip, kRadius);
    s.start(Vector3d(0, 0, kRadius), Vector3d(0.3, 0, kRadius), 0.3);
    EXPECT_NEAR(s.terrainPlan().apex, 0.25 + kRadius + 0.04, 1e-9);
    EXPECT_NEAR(s.terrainPlan().profile_max, 0.25 + kRadius, 1e-9);
  }
  // stones: from one stone over a pit onto the next, a yawed diagonal step
  auto stones = [](double x, double y) {
    const bool on = (x < 0.08 && y < 0.08) || (x > 0.2 && y > 0.1);
    return on ? 0.14 : 0.0;
  };
  checkSwingOver(stones, Vector3d(0, 0, 0.14 + kRadius), Vector3d(0.28, 0.15, 0.14 + kRadius), "stones");
  // unknown cells (NaN) are ignored: the cycloid's apex over unknown ground
  auto unknown = [](double, double) { return std::numeric_limits<double>::quiet_NaN(); };
  SwingTrajectory s(SwingTrajectory::Config{});
  s.setTerrain(unknown, kRadius);
  s.start(Vector3d::Zero(), Vector3d(0.2, 0, 0.04), 0.3);
  EXPECT_TRUE(s.terrainPlan().active);
  EXPECT_NEAR(s.terrainPlan().apex, 0.02 + 0.15, 1e-12);
}

TEST(TerrainSwing, ApexCappedAndLateRetargetsKeepThePath) {
  SwingTrajectory::Config c;
  c.terrain_max_lift = 0.2;
  SwingTrajectory s(c);
  auto wall = [](double x, double) { return x > 0.1 && x < 0.15 ? 1.0 : 0.0; };
  s.setTerrain(wall, kRadius);
  s.start(Vector3d::Zero(), Vector3d(0.3, 0, 0), 0.3);
  EXPECT_NEAR(s.terrainPlan().apex, 0.2, 1e-12);  // workspace bound
  EXPECT_FALSE(s.terrainPlan().clears);
  // a retarget early in the swing re-plans; a late one only moves the end point
  auto flat = [](double, double) { return 0.0; };
  s.setTerrain(flat, kRadius);
  s.start(Vector3d::Zero(), Vector3d(0.3, 0, 0), 0.3);
  const double apex = s.terrainPlan().apex;
  s.retarget(Vector3d(0.3, 0, 0.1), 0.2);
  EXPECT_EQ(s.terrainPlan().apex, apex);
  Vector3d p, v;
  s.evaluate(0.3 - 1e-9, p, v);
  EXPECT_LT((p - Vector3d(0.3, 0, 0.1)).norm(), 1e-6);
  s.retarget(Vector3d(0.3, 0, 0.1), 0.01);  // early: re-planned for the new end height
  EXPECT_NEAR(s.terrainPlan().apex, 0.5 * 0.1 + 0.15, 1e-12);
  s.retarget(Vector3d(0.3, 0, 0.104), 0.01);  // moved by less than 5 mm: the plan stays
  EXPECT_NEAR(s.terrainPlan().apex, 0.5 * 0.1 + 0.15, 1e-12);
}

TEST(TerrainSwing, BlindPathIsTheCycloidBitForBit) {
  SwingTrajectory::Config c;
  c.step_height = 0.13;
  const Vector3d a(0.1, -0.2, 0.02), b(0.35, -0.1, 0.12);
  SwingTrajectory blind(c), restored(c);
  restored.setTerrain([](double, double) { return 0.5; }, kRadius);
  restored.setTerrain(hexapod_control::HeightFunction(), kRadius);  // back to blind
  blind.start(a, b, 0.3);
  restored.start(a, b, 0.3);
  EXPECT_FALSE(blind.terrainPlan().active);
  EXPECT_FALSE(restored.terrainPlan().active);
  for (double t = 0.0; t < 0.3; t += 0.0007) {
    Vector3d p, v, pr, vr, pe, ve;
    blind.evaluate(t, p, v);
    restored.evaluate(t, pr, vr);
    cycloidReference(a, b, 0.13, 0.3, t, pe, ve);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(p[k], pe[k]);
      EXPECT_EQ(v[k], ve[k]);
      EXPECT_EQ(pr[k], pe[k]);
      EXPECT_EQ(vr[k], ve[k]);
    }
  }
}

TEST(SwingImpedance, Eq14And15) {
  SwingImpedance::Config c;
  c.kp = Vector3d(100, 200, 300);
  c.kd = Vector3d(1, 2, 3);
  SwingImpedance imp(c);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()).toRotationMatrix();
  // foot 0.3 m along world y from the body = 0.3 m along body x; hip at (0.2, 0, 0) in the body
  const Vector3d l = SwingImpedance::targetInLeg(R, Vector3d(1, 1, 0), Vector3d(0.2, 0, 0), Vector3d(1, 1.3, -0.2));
  EXPECT_LT((l - Vector3d(0.1, 0, -0.2)).norm(), 1e-12);
  const Vector3d f = imp.force(Vector3d(0.1, 0, 0), Vector3d(0, 0.01, 0), Vector3d(0, 0, 1), Vector3d::Zero());
  EXPECT_LT((f - Vector3d(10, -2, 3)).norm(), 1e-12);
  // velocity of a world-fixed target seen from a body moving at v: -R^T v
  const Vector3d ld = SwingImpedance::targetVelocityInLeg(R, Vector3d::Zero(), Vector3d(0.1, 0, 0), Vector3d::Zero(),
                                                          Vector3d(1, 0, 0), Vector3d::Zero());
  EXPECT_LT((ld - Vector3d(0, 0.1, 0)).norm(), 1e-12);
}
