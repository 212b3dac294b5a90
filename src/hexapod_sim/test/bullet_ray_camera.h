// The depth camera's oracle: the same pinhole rays as hexapod_sim::DepthCamera, cast one at a time with
// Bullet's btCollisionWorld::rayTest (Simulator::rayTest) against the physics world itself, without the
// sensor model (no noise, no dropouts). camera_test compares the Embree camera against it; sim_bench
// times it next to the Embree camera (BENCH sim.camera.<W>x<H>.bullet).
#pragma once

#include <hexapod_sim/depth_camera.h>
#include <hexapod_sim/simulator.h>

#include <cmath>
#include <limits>

namespace hexapod_sim_test {

/// Ideal depth frame of `sim`'s current state for camera `c` (its noise and dropout fields are ignored).
inline hexapod_sim::DepthFrame renderWithBulletRayTest(const hexapod_sim::Simulator& sim,
                                                       const hexapod_sim::CameraConfig& c) {
  c.validate();
  const auto k = hexapod_sim::PinholeIntrinsics::fromConfig(c);
  const Eigen::Isometry3d cam = sim.linkPose(c.optical_frame);
  const Eigen::Vector3d o = cam.translation();
  hexapod_sim::DepthFrame f;
  f.width = c.width;
  f.height = c.height;
  f.depth.assign(static_cast<size_t>(c.width) * c.height, std::numeric_limits<float>::quiet_NaN());
  for (int v = 0; v < c.height; ++v) {
    const double yc = (v + 0.5 - k.cy) / k.fy;
    for (int u = 0; u < c.width; ++u) {
      const double xc = (u + 0.5 - k.cx) / k.fx;
      const Eigen::Vector3d d = cam.linear() * Eigen::Vector3d(xc, yc, 1.0);
      const double fr = sim.rayTest(o + c.min_range * d, o + c.max_range * d, nullptr, c.see_robot);
      if (fr > 1.0) continue;
      const double z = c.min_range + fr * (c.max_range - c.min_range);
      f.depth[static_cast<size_t>(v) * c.width + u] = static_cast<float>(z);
      f.points.emplace_back(static_cast<float>(z * xc), static_cast<float>(z * yc), static_cast<float>(z));
    }
  }
  return f;
}

}  // namespace hexapod_sim_test
