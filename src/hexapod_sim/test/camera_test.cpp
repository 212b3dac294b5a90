// Depth camera against analytic ray-plane / ray-box intersections, and Embree against the Bullet
// ray-test oracle (bullet_ray_camera.h).
#include "bullet_ray_camera.h"
#include "test_util.h"

#include <hexapod_description/validation.h>
#include <hexapod_sim/depth_camera.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace hexapod_sim;

namespace {

struct Fixture {
  hexapod_description::RobotDescription desc = hexapod_sim_test::loadDesc();
  SimConfig cfg;
  Fixture() {
    cfg.spawn_q = hexapod_description::stanceJointPositions(desc, 0.24, 0.23);
    cfg.spawn_above_terrain = false;
    cfg.spawn_position = Eigen::Vector3d(0, 0, 0.25);
  }
  /// The default camera, blind to the robot's own links.
  static CameraConfig terrainOnlyCamera() {
    CameraConfig c;
    c.see_robot = false;
    return c;
  }
};

/// Analytic depth (optical z) of the ray through pixel (u, v) against the plane z = 0 and an
/// axis-aligned box [lo, hi]; NaN for a miss.
double analyticDepth(const Eigen::Isometry3d& cam, const PinholeIntrinsics& k, int u, int v, const Eigen::Vector3d* lo,
                     const Eigen::Vector3d* hi) {
  const Eigen::Vector3d d = cam.linear() * Eigen::Vector3d((u + 0.5 - k.cx) / k.fx, (v + 0.5 - k.cy) / k.fy, 1.0);
  const Eigen::Vector3d o = cam.translation();
  double best = d.z() < 0 ? -o.z() / d.z() : std::nan("");
  if (lo) {
    double t0 = -1e9, t1 = 1e9;
    for (int a = 0; a < 3; ++a) {
      double ta = ((*lo)[a] - o[a]) / d[a], tb = ((*hi)[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 <= t1 && t0 > 0 && (std::isnan(best) || t0 < best)) best = t0;
  }
  return best;
}

}  // namespace

TEST(DepthCamera, FloorAndBoxDepthMatchGeometry) {
  Fixture fx;
  Terrain t = flatTerrain();
  TerrainBox box;
  box.size = Eigen::Vector3d(0.3, 0.4, 0.2);
  box.position = Eigen::Vector3d(0.9, 0.1, 0.1);
  t.boxes.push_back(box);
  Simulator sim(fx.desc, t, fx.cfg);
  const Eigen::Vector3d lo = box.position - 0.5 * box.size, hi = box.position + 0.5 * box.size;
  CameraConfig cc;
  cc.width = 80;
  cc.height = 60;
  cc.see_robot = false;
  DepthCamera embree(cc);
  for (const std::string backend : {"embree", "bullet oracle"}) {
    const DepthFrame f = backend == "embree" ? embree.render(sim) : hexapod_sim_test::renderWithBulletRayTest(sim, cc);
    const Eigen::Isometry3d pose = sim.linkPose("camera_depth_optical_frame");
    const PinholeIntrinsics k = PinholeIntrinsics::fromConfig(cc);
    int on_box = 0, valid = 0;
    double max_err = 0;
    for (int v = 0; v < cc.height; ++v)
      for (int u = 0; u < cc.width; ++u) {
        const double truth = analyticDepth(pose, k, u, v, &lo, &hi);
        const double floor_only = analyticDepth(pose, k, u, v, nullptr, nullptr);
        const float z = f.depth[v * cc.width + u];
        if (std::isnan(truth) || truth > cc.max_range || truth < cc.min_range) {
          EXPECT_TRUE(std::isnan(z));
          continue;
        }
        ASSERT_FALSE(std::isnan(z)) << u << " " << v;
        max_err = std::max(max_err, std::abs(z - truth));
        ++valid;
        if (truth < floor_only - 1e-6) ++on_box;
      }
    EXPECT_LT(max_err, 1e-3) << "backend " << backend;
    EXPECT_GT(on_box, 100);
    EXPECT_EQ(static_cast<int>(f.points.size()), valid);
  }
}

TEST(DepthCamera, SeesTheRobotsOwnLegAndAgreesWithBullet) {
  Fixture fx;
  Simulator sim(fx.desc, flatTerrain(), fx.cfg);
  // swing the right front leg in front of the camera: hip yaw forward, thigh up
  Eigen::VectorXd q = fx.cfg.spawn_q;
  q[0] = 0.7;
  q[1] = 0.9;
  q[2] = -1.0;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = Eigen::Vector3d(0, 0, 0.25);
  sim.resetRobot(base, q);
  CameraConfig cc;
  cc.width = 160;
  cc.height = 120;
  DepthCamera embree(cc);
  const DepthFrame fe = embree.render(sim), fb = hexapod_sim_test::renderWithBulletRayTest(sim, cc);
  const Eigen::Isometry3d pose = sim.linkPose("camera_depth_optical_frame");
  const PinholeIntrinsics k = PinholeIntrinsics::fromConfig(cc);
  int leg_pixels = 0, agree = 0, both = 0;
  for (int v = 0; v < cc.height; ++v)
    for (int u = 0; u < cc.width; ++u) {
      const float ze = fe.depth[v * cc.width + u], zb = fb.depth[v * cc.width + u];
      const double floor_z = analyticDepth(pose, k, u, v, nullptr, nullptr);
      if (!std::isnan(ze) && ze < floor_z - 0.02) ++leg_pixels;
      if (!std::isnan(ze) && !std::isnan(zb)) {
        ++both;
        if (std::abs(ze - zb) < 2e-3) ++agree;
      }
    }
  EXPECT_GT(leg_pixels, 50);
  EXPECT_GT(both, cc.width * cc.height / 2);
  EXPECT_GT(static_cast<double>(agree) / both, 0.99);  // cylinders are 32-facet meshes in Embree
}

TEST(DepthCamera, NoiseAndDropoutFollowTheModel) {
  Fixture fx;
  Simulator sim(fx.desc, flatTerrain(), fx.cfg);
  CameraConfig cc = Fixture::terrainOnlyCamera();
  DepthCamera clean(cc);
  cc.noise_sigma0 = 0.002;
  cc.noise_sigma_quadratic = 0.005;
  cc.dropout_probability = 0.1;
  cc.seed = 11;
  DepthCamera noisy(cc);
  const DepthFrame a = clean.render(sim), b = noisy.render(sim);
  int n_clean = 0, n_noisy = 0;
  double sum = 0, sum_sq_norm = 0;
  for (size_t i = 0; i < a.depth.size(); ++i) {
    if (std::isnan(a.depth[i])) continue;
    ++n_clean;
    if (std::isnan(b.depth[i])) continue;
    ++n_noisy;
    const double z = a.depth[i], e = b.depth[i] - z, sigma = cc.noise_sigma0 + cc.noise_sigma_quadratic * z * z;
    sum += e / sigma;
    sum_sq_norm += (e / sigma) * (e / sigma);
  }
  ASSERT_GT(n_clean, 10000);
  EXPECT_NEAR(1.0 - static_cast<double>(n_noisy) / n_clean, 0.1, 0.015);
  EXPECT_NEAR(sum / n_noisy, 0.0, 0.05);
  EXPECT_NEAR(std::sqrt(sum_sq_norm / n_noisy), 1.0, 0.05);  // unit-variance normalised error
}

TEST(DepthCamera, PointsAreInTheOpticalFrame) {
  Fixture fx;
  Simulator sim(fx.desc, flatTerrain(), fx.cfg);
  CameraConfig cc = Fixture::terrainOnlyCamera();
  DepthCamera cam(cc);
  const DepthFrame f = cam.render(sim);
  const Eigen::Isometry3d pose = sim.linkPose("camera_depth_optical_frame");
  ASSERT_FALSE(f.points.empty());
  for (size_t i = 0; i < f.points.size(); i += 97) {
    EXPECT_GT(f.points[i].z(), 0.0f);
    EXPECT_NEAR((pose * f.points[i].cast<double>()).z(), 0.0, 1e-4);  // on the floor in odom
  }
}

TEST(DepthCamera, RejectsBadConfig) {
  CameraConfig cc;
  cc.width = 0;
  EXPECT_THROW(DepthCamera{cc}, hexapod_description::ParameterError);
  cc.width = 10;
  cc.max_range = 0.05;
  EXPECT_THROW(DepthCamera{cc}, hexapod_description::ParameterError);
  // each bad field is named, with its value
  auto rejected = [](const CameraConfig& bad) { return hexapod_sim_test::rejectedParameter([&] { bad.validate(); }); };
  CameraConfig c;
  c.height = -3;
  EXPECT_EQ(rejected(c), "CameraConfig.height = -3");
  c = CameraConfig();
  c.hfov = M_PI;
  EXPECT_EQ(rejected(c).rfind("CameraConfig.hfov = 3.14", 0), 0u);
  c = CameraConfig();
  c.dropout_probability = 1.5;
  EXPECT_EQ(rejected(c), "CameraConfig.dropout_probability = 1.5");
  c = CameraConfig();
  c.noise_sigma0 = -0.1;
  EXPECT_EQ(rejected(c), "CameraConfig.noise_sigma0 = -0.1");
  c = CameraConfig();
  c.min_range = 5.0;  // beyond max_range 4
  EXPECT_EQ(rejected(c), "CameraConfig.min_range = 5");
  EXPECT_EQ(rejected(CameraConfig()), "accepted");
}
