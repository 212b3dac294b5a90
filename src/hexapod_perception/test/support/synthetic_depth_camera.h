#pragma once
/// @file synthetic_depth_camera.h
/// @brief Pinhole depth camera ray-cast against a ground plane and axis-aligned boxes: the
///        independent ground truth for the core tests and the benchmark's input.
///        Optical frame convention (REP-103): z forward (depth), x right, y down.
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "hexapod_perception/cloud_filter.h"

namespace hexapod_perception {
namespace test {

struct Box {
  Eigen::Vector3d min, max;
};

struct Scene {
  double ground_z = 0.0;
  std::vector<Box> boxes;
  /// True terrain height at (x, y): top of the highest box containing it, else the ground.
  double heightAt(double x, double y) const {
    double h = ground_z;
    for (const auto& b : boxes)
      if (x >= b.min.x() && x <= b.max.x() && y >= b.min.y() && y <= b.max.y()) h = std::max(h, b.max.z());
    return h;
  }
};

struct CameraModel {
  int width = 160, height = 120;
  double hfov = 87.0 * M_PI / 180.0, vfov = 58.0 * M_PI / 180.0;
  double max_range = 6.0;     ///< no return beyond this [m] (NaN pixel)
  double depth_noise = 0.0;   ///< std-dev of additive depth noise [m]
};

/// Pose of the optical frame in the world for a camera_link at `position` with heading `yaw` and
/// pitched `pitch` [rad] down (positive = looking down, as camera_joint's rpy in the URDF).
inline Eigen::Isometry3d opticalPose(const Eigen::Vector3d& position, double yaw, double pitch) {
  Eigen::Isometry3d link = Eigen::Isometry3d::Identity();
  link.translation() = position;
  link.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY())).toRotationMatrix();
  Eigen::Matrix3d link_R_opt;  // columns: optical x, y, z in camera_link axes
  link_R_opt << 0, 0, 1,
               -1, 0, 0,
                0, -1, 0;
  Eigen::Isometry3d opt = link;
  opt.linear() = link.linear() * link_R_opt;
  return opt;
}

/// The robot's head camera mounted as in hexapod.urdf (0.27, 0, 0.06) from base_link, pitched 0.84 rad.
inline Eigen::Isometry3d robotCameraPose(const Eigen::Vector3d& base, double yaw) {
  const Eigen::Vector3d mount = base + Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(0.27, 0, 0.06);
  return opticalPose(mount, yaw, 0.84);
}

/// Ray/box slab test; returns entry distance or +inf.
inline double intersectBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Box& b) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (o[a] < b.min[a] || o[a] > b.max[a]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double ta = (b.min[a] - o[a]) / d[a], tb = (b.max[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0 > 1e-9 ? t0 : std::numeric_limits<double>::infinity();
}

/// Renders an organised cloud in the optical frame (NaN where nothing is hit within max_range).
inline Cloud render(const Scene& scene, const CameraModel& cam, const Eigen::Isometry3d& world_T_opt,
                    std::mt19937* rng = nullptr) {
  Cloud c;
  c.width = static_cast<std::uint32_t>(cam.width);
  c.height = static_cast<std::uint32_t>(cam.height);
  c.is_dense = false;
  c.resize(static_cast<std::size_t>(cam.width) * cam.height);
  const double fx = 0.5 * cam.width / std::tan(0.5 * cam.hfov), fy = 0.5 * cam.height / std::tan(0.5 * cam.vfov);
  const double cx = 0.5 * cam.width - 0.5, cy = 0.5 * cam.height - 0.5;
  const Eigen::Vector3d o = world_T_opt.translation();
  const Eigen::Matrix3d R = world_T_opt.linear();
  std::normal_distribution<double> noise(0.0, cam.depth_noise);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray_opt((u - cx) / fx, (v - cy) / fy, 1.0);  // depth 1 along z
      const Eigen::Vector3d d = R * ray_opt;
      double t = std::numeric_limits<double>::infinity();
      if (d.z() < -1e-9) t = (scene.ground_z - o.z()) / d.z();
      for (const auto& b : scene.boxes) t = std::min(t, intersectBox(o, d, b));
      pcl::PointXYZ& p = c[static_cast<std::size_t>(v) * cam.width + u];
      if (!std::isfinite(t) || t * ray_opt.norm() > cam.max_range) {
        p.x = p.y = p.z = nan;
        continue;
      }
      double depth = t;  // ray_opt has unit z, so t is the depth
      if (rng != nullptr && cam.depth_noise > 0) depth += noise(*rng);
      p.x = static_cast<float>(ray_opt.x() * depth);
      p.y = static_cast<float>(ray_opt.y() * depth);
      p.z = static_cast<float>(depth);
    }
  return c;
}

/// The paper's test terrain as used in the benchmark: three 0.2 m wide, 0.12 m high strips.
inline Scene stripsScene(double first_x = 0.5, double gap = 0.4, double width_y = 2.0) {
  Scene s;
  for (int k = 0; k < 3; ++k) {
    const double x0 = first_x + k * (0.2 + gap);
    s.boxes.push_back({Eigen::Vector3d(x0, -0.5 * width_y, 0.0), Eigen::Vector3d(x0 + 0.2, 0.5 * width_y, 0.12)});
  }
  return s;
}

}  // namespace test
}  // namespace hexapod_perception
