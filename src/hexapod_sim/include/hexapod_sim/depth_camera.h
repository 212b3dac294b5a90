// ROS-free simulated depth camera: a pinhole model ray-cast with Embree (packets of 16 coherent rays)
// against the simulator's terrain and the robot's own collision shapes (a leg in view occludes the
// ground, as on a real camera). Points are returned in the camera optical frame (z forward, x right,
// y down). Bullet's own rayTest casts the same rays about 5x slower; the tests use it as the oracle
// (test/bullet_ray_camera.h) and sim_bench times it next to Embree.
#pragma once

#include <hexapod_sim/simulator.h>

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace hexapod_sim {

struct CameraConfig {
  std::string optical_frame = "camera_depth_optical_frame";  ///< URDF link of the optical frame
  int width = 160;                 ///< [px]
  int height = 120;                ///< [px]
  double hfov = 1.5184;            ///< horizontal field of view [rad] (87 deg); vfov follows from the aspect
  double min_range = 0.1;          ///< [m] closer returns are dropped
  double max_range = 4.0;          ///< [m] farther returns are dropped
  /// Depth noise (along the ray's z): sigma(z) = noise_sigma0 + noise_sigma_quadratic * z^2 [m].
  double noise_sigma0 = 0.0;
  double noise_sigma_quadratic = 0.0;
  double dropout_probability = 0.0;  ///< each valid pixel is dropped with this probability
  bool see_robot = true;           ///< include the robot's own links (legs) in the scene
  uint64_t seed = 1;

  /// Throws hexapod_description::ParameterError naming the first bad field; DepthCamera's constructor calls it.
  void validate() const;
};

struct DepthFrame {
  int width = 0;
  int height = 0;
  std::vector<float> depth;           ///< z in the optical frame [m], row-major, NaN = no return
  std::vector<Eigen::Vector3f> points;  ///< valid points in the optical frame [m]
};

/// Pinhole intrinsics from width, height and horizontal FOV (square pixels, centred principal point).
struct PinholeIntrinsics {
  double fx, fy, cx, cy;
  static PinholeIntrinsics fromConfig(const CameraConfig& c);
};

/// Small fast RNG for the per-pixel noise (xoshiro256+, Box-Muller pairs): std::normal_distribution
/// cost 3 ms per 320x240 frame.
class FastRng {
 public:
  explicit FastRng(uint64_t seed);
  double uniform();  ///< [0, 1)
  double normal();   ///< standard normal
 private:
  uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

class DepthCamera {
 public:
  explicit DepthCamera(const CameraConfig& config);
  ~DepthCamera();
  /// Renders a frame of `sim`'s current state (rebuilds the terrain scene if it changed).
  DepthFrame render(const Simulator& sim);
  const CameraConfig& config() const { return config_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  CameraConfig config_;
  FastRng rng_;
};

}  // namespace hexapod_sim
