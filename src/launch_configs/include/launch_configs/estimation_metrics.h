/**
 * @file estimation_metrics.h
 * @brief ROS-free metrics of a walk on the estimated state (header-only), used by the walk_experiment node:
 *        - StampPairer: pairs the estimate (/odometry) with the truth (/ground_truth/odom) by nearest stamp;
 *        - EstimatorErrorMetrics: the estimator's error against truth over a walk (end-of-walk drift, RMS
 *          roll/pitch and velocity errors);
 *        - accumulateMapError: the elevation map's height and edge errors against the true terrain, with the
 *          estimate's error at the map's stamp compensated (the map is robot-centric: the drift of the
 *          estimate's odom frame moves the map with it and is harmless to the robot).
 *
 * Frames: the estimate lives in its own odom frame, which starts at the robot's start pose; the truth lives
 * in the simulator's world frame. Both start together, so estimate minus truth is the estimator's error.
 */
#pragma once

#include <hexapod_description/grid.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

namespace launch_configs {

/// Angle wrapped into (-pi, pi].
inline double wrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

/// Roll, pitch, yaw (ZYX Euler angles, R = Rz(yaw) Ry(pitch) Rx(roll)) of q [rad].
inline Eigen::Vector3d rollPitchYaw(const Eigen::Quaterniond& q_in) {
  const Eigen::Matrix3d R = q_in.normalized().toRotationMatrix();
  const double pitch = std::asin(std::max(-1.0, std::min(1.0, -R(2, 0))));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

/// The body's state at one stamp, in one frame (the estimate's odom, or the truth's world).
struct BodyState {
  double stamp = 0.0;                                          ///< [s]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();          ///< base_link origin [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          ///< base_link velocity in the frame (not body) [m/s]
};

/// An estimate and the truth of (nearly) the same stamp.
struct StatePair {
  BodyState estimate;
  BodyState truth;
};

/**
 * @brief Pairs two streams of BodyState by stamp: each truth sample is paired with the estimate of the
 *        nearest stamp if that is within `tolerance`, as soon as an estimate at or after its stamp has
 *        arrived (so no nearer one can come); otherwise it is dropped and counted as unpaired. Either stream
 *        may arrive first; a sample older than its stream's newest is ignored.
 */
class StampPairer {
 public:
  /// @param tolerance largest stamp difference of a pair [s]; @param max_queue samples held per stream
  explicit StampPairer(double tolerance = 0.005, std::size_t max_queue = 10000)
      : tolerance_(tolerance), max_queue_(max_queue) {}

  /// Adds one sample; every pair it completes is passed to `out`.
  void addEstimate(const BodyState& s, const std::function<void(const StatePair&)>& out) {
    if (!estimates_.empty() && s.stamp < estimates_.back().stamp) return;  // out of order: ignored
    estimates_.push_back(s);
    pairUp(out);
  }
  void addTruth(const BodyState& s, const std::function<void(const StatePair&)>& out) {
    if (!truths_.empty() && s.stamp < truths_.back().stamp) return;
    truths_.push_back(s);
    pairUp(out);
  }
  std::uint64_t paired() const { return paired_; }
  std::uint64_t unpaired() const { return unpaired_; }  ///< truth samples without an estimate within tolerance
  double maxStampDifference() const { return max_dt_; }  ///< largest |stamp difference| of a pair [s]

 private:
  void pairUp(const std::function<void(const StatePair&)>& out) {
    while (!truths_.empty() && !estimates_.empty()) {
      const BodyState& t = truths_.front();
      if (estimates_.back().stamp < t.stamp) break;  // a later estimate may still be nearer: wait
      // keep one estimate at or before t (the candidate from below); the next one is at or after t
      while (estimates_.size() > 1 && estimates_[1].stamp <= t.stamp) estimates_.pop_front();
      const BodyState* e = &estimates_[0];
      if (estimates_.size() > 1 && std::abs(estimates_[1].stamp - t.stamp) < std::abs(e->stamp - t.stamp))
        e = &estimates_[1];
      const double dt = std::abs(e->stamp - t.stamp);
      if (dt <= tolerance_ + 1e-9) {  // 1 ns: stamps that are whole ticks apart but read as doubles
        out(StatePair{*e, t});
        ++paired_;
        max_dt_ = std::max(max_dt_, dt);
      } else {
        ++unpaired_;  // no estimate within tolerance of this stamp
      }
      truths_.pop_front();
    }
    // bound the memory when one stream stops
    while (truths_.size() > max_queue_) truths_.pop_front(), ++unpaired_;
    while (estimates_.size() > max_queue_) estimates_.pop_front();
  }

  double tolerance_;
  std::size_t max_queue_;
  std::deque<BodyState> estimates_, truths_;
  std::uint64_t paired_ = 0, unpaired_ = 0;
  double max_dt_ = 0.0;
};

/// The estimator's error against truth over the samples added (the walk).
class EstimatorErrorMetrics {
 public:
  struct Totals {
    std::uint64_t samples = 0;
    double pos_drift_m = std::numeric_limits<double>::quiet_NaN();      ///< horizontal |p_est - p_true|, last sample
    double yaw_drift_deg = std::numeric_limits<double>::quiet_NaN();    ///< |yaw_est - yaw_true|, last sample
    double z_err_m = std::numeric_limits<double>::quiet_NaN();          ///< |z_est - z_true|, last sample
    double roll_rms_deg = std::numeric_limits<double>::quiet_NaN();     ///< RMS of roll_est - roll_true
    double pitch_rms_deg = std::numeric_limits<double>::quiet_NaN();    ///< RMS of pitch_est - pitch_true
    double rp_rms_deg = std::numeric_limits<double>::quiet_NaN();       ///< RMS over roll and pitch errors together
    double vel_rms = std::numeric_limits<double>::quiet_NaN();          ///< RMS of |v_est - v_true| [m/s]
    double pos_max_m = std::numeric_limits<double>::quiet_NaN();        ///< max horizontal error over the samples
  };

  void add(const StatePair& s) {
    const Eigen::Vector3d rpy_e = rollPitchYaw(s.estimate.orientation);
    const Eigen::Vector3d rpy_t = rollPitchYaw(s.truth.orientation);
    const double er = wrapAngle(rpy_e.x() - rpy_t.x()), ep = wrapAngle(rpy_e.y() - rpy_t.y());
    const Eigen::Vector3d dp = s.estimate.position - s.truth.position;
    roll_sq_ += er * er;
    pitch_sq_ += ep * ep;
    vel_sq_ += (s.estimate.velocity - s.truth.velocity).squaredNorm();
    ++n_;
    last_ = s;
    pos_max_ = std::max(pos_max_, dp.head<2>().norm());
  }

  Totals totals() const {
    Totals t;
    t.samples = n_;
    if (n_ == 0) return t;
    const double rad2deg = 180.0 / M_PI;
    const Eigen::Vector3d dp = last_.estimate.position - last_.truth.position;
    t.pos_drift_m = dp.head<2>().norm();
    t.z_err_m = std::abs(dp.z());
    t.yaw_drift_deg =
        std::abs(wrapAngle(rollPitchYaw(last_.estimate.orientation).z() - rollPitchYaw(last_.truth.orientation).z())) *
        rad2deg;
    t.roll_rms_deg = std::sqrt(roll_sq_ / n_) * rad2deg;
    t.pitch_rms_deg = std::sqrt(pitch_sq_ / n_) * rad2deg;
    t.rp_rms_deg = std::sqrt((roll_sq_ + pitch_sq_) / (2.0 * n_)) * rad2deg;
    t.vel_rms = std::sqrt(vel_sq_ / n_);
    t.pos_max_m = pos_max_;
    return t;
  }

 private:
  std::uint64_t n_ = 0;
  double roll_sq_ = 0, pitch_sq_ = 0, vel_sq_ = 0, pos_max_ = 0;
  StatePair last_;
};

/// Which cells of a map accumulateMapError compares.
struct MapErrorOptions {
  double footprint_half_x = 0.5;  ///< cells within this distance of the body along its heading [m]
  double footprint_half_y = 0.4;  ///< ... and across it [m]
  double edge_tolerance = 0.01;   ///< a cell is near an edge (skipped) if the true height within one cell
                                  ///< (3x3 neighbourhood at the cell spacing) differs from its own by more [m]
  double edge_threshold = 0.06;   ///< a true edge: the true heights of a cell's 3x3 neighbourhood span at
                                  ///< least this; a detected edge: the map's edge value is at least this [m]
                                  ///< (the definitions of hexapod_perception's perception_sim rostest)
};

/// Sums over the compared cells (add maps together, then take rmse() and the edge ratios).
struct MapErrorStats {
  double sum_sq = 0.0;
  double sum = 0.0;
  std::uint64_t cells = 0;  ///< known, flat cells compared for height
  std::uint64_t maps = 0;
  std::uint64_t true_edges = 0;           ///< true edge cells whose 3x3 map neighbourhood is known
  std::uint64_t edges_found = 0;          ///< ... of which a map cell within 1 cell is a detected edge
  std::uint64_t edges_detected = 0;       ///< detected edge cells
  std::uint64_t edges_detected_true = 0;  ///< ... of which a cell within 1 cell is a true edge
  double rmse() const { return cells ? std::sqrt(sum_sq / cells) : std::numeric_limits<double>::quiet_NaN(); }
  double bias() const { return cells ? sum / cells : std::numeric_limits<double>::quiet_NaN(); }  ///< mean map - truth
  /// Share of the true edges found within 1 cell (NaN without true edges).
  double edgeRecall() const {
    return true_edges ? double(edges_found) / true_edges : std::numeric_limits<double>::quiet_NaN();
  }
  /// Share of the detected edges within 1 cell of a true edge (NaN without detected edges).
  double edgePrecision() const {
    return edges_detected ? double(edges_detected_true) / edges_detected : std::numeric_limits<double>::quiet_NaN();
  }
};

/**
 * @brief Adds the height and edge errors of `map` to `stats`.
 *
 * The map is in the estimate's odom frame, built while the robot was at `estimate` (its pose at the map's
 * stamp), whose truth is `truth`. A cell centre c (with its height h) is carried into the truth frame by the
 * rigid motion that takes the estimated body pose onto the true one, translation and yaw only:
 *   c_true = p_true + Rz(yaw_true) Rz(yaw_est)^T (c - p_est),  h_true_frame = h + (z_true - z_est),
 * so the unobservable drift of the estimate (position, yaw) is compensated while a roll/pitch error, which
 * tilts the map, counts. The true heights are sampled at every cell centre so carried (and a 2-cell margin).
 * Only cells within the footprint rectangle (body heading axes, around p_est) count:
 *  - height: the known cells whose true 3x3 neighbourhood is flat within options.edge_tolerance;
 *  - edges: a true edge cell (its true 3x3 neighbourhood spans >= edge_threshold) whose 3x3 map
 *    neighbourhood is known is found if a map cell within 1 cell has edge >= edge_threshold; a detected
 *    edge cell is right if a cell within 1 cell is a true edge.
 * NaN truth heights are treated as unknown truth (the cell is not compared).
 * @param truth_height true terrain height [m] at a truth-frame (x, y)
 */
inline void accumulateMapError(const hexapod_description::TerrainGrid& map, const BodyState& estimate,
                               const BodyState& truth, const std::function<double(double, double)>& truth_height,
                               const MapErrorOptions& options, MapErrorStats& stats) {
  const hexapod_description::GridGeometry& g = map.geometry;
  if (g.rows < 1 || g.cols < 1 || map.elevation.size() < g.size()) return;
  const double yaw_e = rollPitchYaw(estimate.orientation).z();
  const double yaw_t = rollPitchYaw(truth.orientation).z();
  const Eigen::Rotation2Dd heading_e(yaw_e);
  const Eigen::Rotation2Dd est_to_true(yaw_t - yaw_e);
  const Eigen::Vector2d pe = estimate.position.head<2>(), pt = truth.position.head<2>();
  const double dz = truth.position.z() - estimate.position.z();
  const bool have_edge = map.edge.size() >= g.size();
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  // the cells in the footprint, as a row/column range (and a per-cell test)
  const auto in_footprint = [&](int i, int j) {
    const Eigen::Vector2d body = heading_e.inverse() * (g.cellCenter(i, j) - pe);
    return std::abs(body.x()) < options.footprint_half_x && std::abs(body.y()) < options.footprint_half_y;
  };
  int i0 = g.rows, i1 = -1, j0 = g.cols, j1 = -1;
  for (int i = 0; i < g.rows; ++i)
    for (int j = 0; j < g.cols; ++j)
      if (in_footprint(i, j)) i0 = std::min(i0, i), i1 = std::max(i1, i), j0 = std::min(j0, j), j1 = std::max(j1, j);
  ++stats.maps;
  if (i1 < 0) return;

  // true heights at the carried cell centres of rows i0-2 .. i1+2, columns j0-2 .. j1+2
  constexpr int kMargin = 2;
  const int tr = i1 - i0 + 1 + 2 * kMargin, tc = j1 - j0 + 1 + 2 * kMargin;
  std::vector<double> th(static_cast<std::size_t>(tr) * tc);
  for (int a = 0; a < tr; ++a)
    for (int b = 0; b < tc; ++b) {
      const Eigen::Vector2d ct = pt + est_to_true * (g.cellCenter(i0 - kMargin + a, j0 - kMargin + b) - pe);
      th[static_cast<std::size_t>(a) * tc + b] = truth_height(ct.x(), ct.y());
    }
  const auto truthAt = [&](int i, int j) { return th[static_cast<std::size_t>(i - i0 + kMargin) * tc + (j - j0 + kMargin)]; };
  // span of the true 3x3 neighbourhood of (i, j), NaN if a true height is unknown (i, j within 1 of the range)
  const auto span = [&](int i, int j) {
    double lo = 1e300, hi = -1e300;
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        const double v = truthAt(i + di, j + dj);
        if (!std::isfinite(v)) return kNaN;
        lo = std::min(lo, v), hi = std::max(hi, v);
      }
    return hi - lo;
  };
  const auto trueEdge = [&](int i, int j) {
    const double s = span(i, j);
    return std::isfinite(s) && s >= options.edge_threshold;
  };
  const auto known = [&](int i, int j) { return g.inside(i, j) && std::isfinite(map.elevation[g.index(i, j)]); };
  const auto detected = [&](int i, int j) {
    if (!have_edge || !g.inside(i, j)) return false;
    const float v = map.edge[g.index(i, j)];
    return std::isfinite(v) && v >= options.edge_threshold;
  };

  for (int i = i0; i <= i1; ++i) {
    for (int j = j0; j <= j1; ++j) {
      if (!in_footprint(i, j)) continue;
      const double ht = truthAt(i, j);
      if (!std::isfinite(ht)) continue;
      // height
      if (known(i, j)) {
        bool flat = true;
        for (int di = -1; di <= 1 && flat; ++di)
          for (int dj = -1; dj <= 1 && flat; ++dj) {
            const double hn = truthAt(i + di, j + dj);
            flat = std::isfinite(hn) && std::abs(hn - ht) <= options.edge_tolerance;
          }
        if (flat) {
          const double e = (map.elevation[g.index(i, j)] + dz) - ht;
          stats.sum_sq += e * e;
          stats.sum += e;
          ++stats.cells;
        }
      }
      // edges, found and detected within 1 cell
      bool all_known = true, found = false, near_true = false;
      for (int di = -1; di <= 1; ++di)
        for (int dj = -1; dj <= 1; ++dj) {
          all_known = all_known && known(i + di, j + dj);
          found = found || detected(i + di, j + dj);
          near_true = near_true || trueEdge(i + di, j + dj);
        }
      if (trueEdge(i, j) && all_known) {
        ++stats.true_edges;
        if (found) ++stats.edges_found;
      }
      if (detected(i, j)) {
        ++stats.edges_detected;
        if (near_true) ++stats.edges_detected_true;
      }
    }
  }
}

}  // namespace launch_configs
