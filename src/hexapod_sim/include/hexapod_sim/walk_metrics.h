// Ground-truth walking metrics of the paper's experiment (Section 6, Table 1): slips, touchdowns near
// obstacle edges, roll/pitch variance, falls. Header-only and ROS-free, so the controller's in-process
// closed-loop harness and the ROS experiment runner count with exactly the same rules.
//
// Definitions (docs/experiment.md):
//  - a stance episode of a foot starts at touchdown and ends at lift-off; contact losses shorter than
//    `contact_gap` do not end it (the first contact ticks chatter);
//  - a slip is a stance episode whose sliding distance, the integral of the foot's tangential speed at
//    the contact point from `settle_time` after touchdown on, exceeds `slip_distance`; each episode
//    counts at most once. Rolling of the sphere foot is not sliding (the contact point's material
//    speed is zero), so it does not count;
//  - a touchdown is "near an edge" if the terrain height within `edge_radius` of the first contact point
//    differs from the height under it by more than `edge_height`;
//  - a fall is the body below `fall_height` above the terrain under it, or |roll| or |pitch| above
//    `fall_angle`.
#pragma once

#include <hexapod_sim/terrain.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <vector>

namespace hexapod_sim {

struct WalkMetricsConfig {
  double contact_gap = 0.02;    ///< [s] contact losses shorter than this do not end a stance
  double settle_time = 0.03;    ///< [s] after touchdown before sliding is integrated (impact)
  double slip_distance = 0.02;  ///< [m] sliding within one stance that makes a slip
  double edge_radius = 0.03;    ///< [m] touchdown-to-edge distance that counts as "on an edge"
  double edge_height = 0.03;    ///< [m] height difference that makes an edge
  double fall_height = 0.08;    ///< [m] body origin above the terrain below which the robot has fallen
  double fall_angle = 0.6;      ///< [rad] roll or pitch beyond which the robot has fallen
};

/// True if the terrain within `radius` of (x, y) differs in height by more than `height` from the
/// height at (x, y) (samples on two rings).
inline bool nearTerrainEdge(const Terrain& terrain, const Eigen::Vector2d& p, double radius, double height) {
  const double h0 = terrainHeightAt(terrain, p.x(), p.y());
  if (!std::isfinite(h0)) return true;
  for (double r : {0.5 * radius, radius}) {
    for (int k = 0; k < 16; ++k) {
      const double a = 2.0 * M_PI * k / 16.0;
      const double h = terrainHeightAt(terrain, p.x() + r * std::cos(a), p.y() + r * std::sin(a));
      if (!std::isfinite(h) || std::abs(h - h0) > height) return true;
    }
  }
  return false;
}

/// Accumulates the metrics over one run. Feed it every tick with the feet's contact state and the
/// body pose; `recording` selects the samples that count (e.g. only while walking).
class WalkMetrics {
 public:
  struct Totals {
    int slips = 0;
    int touchdowns = 0;
    int edge_touchdowns = 0;
    bool fell = false;
    double roll_variance = 0.0;   ///< [rad^2]
    double pitch_variance = 0.0;  ///< [rad^2]
    double roll_max = 0.0;        ///< [rad] max |roll|
    double pitch_max = 0.0;       ///< [rad] max |pitch|
    int samples = 0;              ///< attitude samples
    std::vector<int> slips_per_foot;
  };

  WalkMetrics(int num_feet, const Terrain* terrain, const WalkMetricsConfig& config = {})
      : config_(config), terrain_(terrain), feet_(num_feet) {
    totals_.slips_per_foot.assign(num_feet, 0);
  }

  /// One sample. `in_contact`, `slip_speed` [m/s] and `contact_point` (odom) per foot; body pose in odom.
  void update(double t, const std::vector<bool>& in_contact, const std::vector<double>& slip_speed,
              const std::vector<Eigen::Vector3d>& contact_point, const Eigen::Vector3d& body_position,
              const Eigen::Quaterniond& body_orientation, bool recording) {
    const double dt = last_t_ < 0 ? 0.0 : t - last_t_;
    last_t_ = t;
    for (size_t i = 0; i < feet_.size(); ++i) {
      Foot& f = feet_[i];
      if (in_contact[i]) {
        if (!f.in_stance) {  // touchdown
          f.in_stance = true;
          f.touchdown_t = t;
          f.slid = 0.0;
          f.slipped = false;
          if (recording) {
            ++totals_.touchdowns;
            if (terrain_ && nearTerrainEdge(*terrain_, contact_point[i].head<2>(), config_.edge_radius, config_.edge_height))
              ++totals_.edge_touchdowns;
          }
        }
        f.last_contact_t = t;
        if (t - f.touchdown_t >= config_.settle_time) f.slid += slip_speed[i] * dt;
        if (recording && !f.slipped && f.slid > config_.slip_distance) {
          f.slipped = true;
          ++totals_.slips;
          ++totals_.slips_per_foot[i];
        }
      } else if (f.in_stance && t - f.last_contact_t > config_.contact_gap) {
        f.in_stance = false;  // lift-off
      }
    }
    const Eigen::Matrix3d r = body_orientation.toRotationMatrix();
    const double roll = std::atan2(r(2, 1), r(2, 2));
    const double pitch = std::asin(std::max(-1.0, std::min(1.0, -r(2, 0))));
    if (recording) {
      ++n_;
      const double dr = roll - mean_roll_, dp = pitch - mean_pitch_;
      mean_roll_ += dr / n_;
      mean_pitch_ += dp / n_;
      m2_roll_ += dr * (roll - mean_roll_);
      m2_pitch_ += dp * (pitch - mean_pitch_);
      totals_.roll_max = std::max(totals_.roll_max, std::abs(roll));
      totals_.pitch_max = std::max(totals_.pitch_max, std::abs(pitch));
    }
    double ground = terrain_ ? terrainHeightAt(*terrain_, body_position.x(), body_position.y()) : 0.0;
    if (!std::isfinite(ground)) ground = 0.0;
    if (body_position.z() - ground < config_.fall_height || std::abs(roll) > config_.fall_angle ||
        std::abs(pitch) > config_.fall_angle)
      totals_.fell = true;
  }

  Totals totals() const {
    Totals t = totals_;
    t.samples = n_;
    t.roll_variance = n_ > 1 ? m2_roll_ / (n_ - 1) : 0.0;
    t.pitch_variance = n_ > 1 ? m2_pitch_ / (n_ - 1) : 0.0;
    return t;
  }

 private:
  struct Foot {
    bool in_stance = false;
    bool slipped = false;
    double touchdown_t = 0.0;
    double last_contact_t = 0.0;
    double slid = 0.0;
  };
  WalkMetricsConfig config_;
  const Terrain* terrain_;
  std::vector<Foot> feet_;
  Totals totals_;
  double last_t_ = -1.0;
  int n_ = 0;
  double mean_roll_ = 0.0, mean_pitch_ = 0.0, m2_roll_ = 0.0, m2_pitch_ = 0.0;
};

}  // namespace hexapod_sim
