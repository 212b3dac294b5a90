/// Simulator rostest (issue 6): bullet_sim (hexapod_sim/launch/sim.launch, strips terrain, free
/// running) + robot_state_publisher + launch/perception.launch. The robot stands in front of the
/// paper's strips; the first /elevation_map stamped at or after 1 s of sim time is compared with the
/// simulator's true height grid (hexapod_sim::exportHeightGrid of the same terrain file, sampled at
/// the published grid's cell centres):
///  - RMSE over the cells seen (known in the map and inside the camera footprint) <= ~rmse_max,
///    leaving out the cells a strip edge runs through (their centre-sampled truth is either side
///    of a 12 cm step; those are what the edge criterion judges). The RMSE including them is
///    printed;
///  - >= ~known_min of the footprint's cells known;
///  - the strip edges found within +-1 cell (every observable true edge cell has a detected edge
///    cell within one cell, and every detected edge cell lies within one cell of a true one).
///
/// Camera footprint (independent of the perception code, from the sim's camera parameters and the
/// TF of camera_depth_optical_frame at the map's stamp): a cell belongs to it iff the point at its
/// centre on the true surface, (x_c, y_c, terrainHeightAt(x_c, y_c)),
///  1. lies inside the pinhole frustum (|x/z| <= tan(hfov/2), |y/z| <= (height/width) tan(hfov/2))
///     and within the depth limits [min_range, max_range] on the optical z, and
///  2. is not shadowed: along the segment camera -> point, sampled every 5 mm up to 1 cm before the
///     point, the true surface (terrainHeightAt) stays below the segment.
/// The robot's own legs are not modelled here (they are in the sim's camera): the cells they hide
/// count as footprint cells not known, i.e. against the coverage criterion.
///
/// Edges: a true edge cell is one whose 3x3 neighbourhood on the true grid spans >= edge_threshold
/// (half the strip height); it is observable iff its whole 3x3 neighbourhood is in the footprint
/// (the morphological gradient needs every neighbour; the far side of a strip is in its shadow).
/// A detected edge cell is one whose published edge value is >= edge_threshold.
#include <hexapod_description/ros/rostest_main.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <hexapod_msgs/ElevationMap.h>
#include <hexapod_sim/terrain.h>
#include <ros/ros.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_listener.h>

namespace {

std::mutex g_mutex;
hexapod_msgs::ElevationMapConstPtr g_map;  // first map stamped >= the target time
std::string g_map_publisher;               // the node (= process) that published it
double g_target_time = 1.0;

void onMap(const ros::MessageEvent<const hexapod_msgs::ElevationMap>& event) {
  std::lock_guard<std::mutex> l(g_mutex);
  const hexapod_msgs::ElevationMapConstPtr msg = event.getConstMessage();
  if (!g_map && msg->header.stamp.toSec() >= g_target_time) {
    g_map = msg;
    g_map_publisher = event.getPublisherName();
  }
}

template <typename T>
T param(const std::string& name, const T& fallback) {
  T v = fallback;
  ros::param::get(name, v);
  return v;
}

struct CameraModel {
  double tan_h = 0.0, tan_v = 0.0, min_range = 0.1, max_range = 4.0;
};

/// Footprint test of one surface point (odom) seen from the optical frame odom_T_opt.
bool visible(const hexapod_sim::Terrain& terrain, const Eigen::Isometry3d& odom_T_opt, const CameraModel& cam,
             const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = odom_T_opt.inverse() * p;
  if (q.z() < cam.min_range || q.z() > cam.max_range) return false;
  if (std::abs(q.x() / q.z()) > cam.tan_h || std::abs(q.y() / q.z()) > cam.tan_v) return false;
  const Eigen::Vector3d c = odom_T_opt.translation();
  const double len = (p - c).norm();
  const Eigen::Vector3d d = (p - c) / len;
  for (double s = 0.0; s < len - 0.01; s += 0.005) {
    const Eigen::Vector3d r = c + s * d;
    const double h = hexapod_sim::terrainHeightAt(terrain, r.x(), r.y());
    if (std::isfinite(h) && h > r.z()) return false;
  }
  return true;
}

}  // namespace

TEST(PerceptionSim, StandingBeforeStripsMatchesTruth) {
  ros::NodeHandle nh, pnh("~");
  const std::string terrain_file = param<std::string>("~terrain_file", "");
  const double rmse_max = param("~rmse_max", 0.01);
  const double known_min = param("~known_min", 0.9);
  const double edge_threshold = param("~edge_threshold", 0.06);
  g_target_time = param("~map_time", 1.0);
  ASSERT_FALSE(terrain_file.empty());
  const hexapod_sim::Terrain terrain = hexapod_sim::loadTerrainFile(terrain_file);

  CameraModel cam;
  const double hfov = param("/bullet_sim/camera/hfov_deg", 87.0) * M_PI / 180.0;
  const int width = param("/bullet_sim/camera/width", 160), height = param("/bullet_sim/camera/height", 120);
  cam.tan_h = std::tan(0.5 * hfov);
  cam.tan_v = cam.tan_h * height / width;
  cam.min_range = param("/bullet_sim/camera/min_range", 0.1);
  cam.max_range = param("/bullet_sim/camera/max_range", 4.0);
  const std::string optical_frame =
      param<std::string>("/bullet_sim/camera/optical_frame", "camera_depth_optical_frame");
  std::printf("camera noise sigma0=%.4f quadratic=%.4f dropout=%.3f; thresholds rmse<=%.4f known>=%.2f\n",
              param("/bullet_sim/camera/noise_sigma0", -1.0), param("/bullet_sim/camera/noise_sigma_quadratic", -1.0),
              param("/bullet_sim/camera/dropout_probability", -1.0), rmse_max, known_min);

  tf2_ros::Buffer tf_buffer(ros::Duration(30.0));
  tf2_ros::TransformListener tf_listener(tf_buffer);
  ros::Subscriber sub = nh.subscribe("/elevation_map", 10, onMap);

  hexapod_msgs::ElevationMapConstPtr map;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(90.0);
  while (ros::ok() && ros::WallTime::now() < deadline) {
    {
      std::lock_guard<std::mutex> l(g_mutex);
      map = g_map;
    }
    if (map) break;
    ros::WallDuration(0.02).sleep();
  }
  ASSERT_TRUE(map) << "no /elevation_map stamped >= " << g_target_time << " s within 90 s wall time";
  const double stamp = map->header.stamp.toSec();
  EXPECT_LT(stamp, g_target_time + 0.1) << "the map lags the sim clock";
  EXPECT_EQ(map->header.frame_id, "odom");
  // Each node is a process of its own: a map published by a node other than the simulator's was
  // built from clouds and TF that crossed a process boundary.
  const std::string expected_publisher = param<std::string>("~map_publisher", "");
  std::string publisher;
  {
    std::lock_guard<std::mutex> l(g_mutex);
    publisher = g_map_publisher;
  }
  std::printf("/elevation_map published by %s\n", publisher.c_str());
  EXPECT_NE(publisher, "/bullet_sim");
  if (!expected_publisher.empty()) {
    EXPECT_EQ(publisher, expected_publisher);
  }

  geometry_msgs::TransformStamped tf_msg;
  try {
    tf_msg = tf_buffer.lookupTransform("odom", optical_frame, map->header.stamp, ros::Duration(5.0));
  } catch (const tf2::TransformException& e) {
    FAIL() << "no TF odom -> " << optical_frame << " at the map's stamp: " << e.what();
  }
  const Eigen::Isometry3d odom_T_opt = tf2::transformToEigen(tf_msg);

  const int rows = static_cast<int>(map->rows), cols = static_cast<int>(map->cols);
  const double res = map->resolution;
  ASSERT_EQ(map->elevation.size(), static_cast<size_t>(rows * cols));
  ASSERT_EQ(map->edge.size(), static_cast<size_t>(rows * cols));
  const hexapod_description::GridLayer truth = hexapod_sim::exportHeightGrid(
      terrain, res, map->origin.x, map->origin.x + rows * res, map->origin.y, map->origin.y + cols * res);
  ASSERT_EQ(truth.rows(), rows);
  ASSERT_EQ(truth.cols(), cols);

  auto idx = [cols](int i, int j) { return static_cast<size_t>(i) * cols + j; };
  std::vector<char> foot(rows * cols, 0);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      const Eigen::Vector2d c = truth.geometry().cellCenter(i, j);
      const double h = truth.at(i, j);
      foot[idx(i, j)] = std::isfinite(h) && visible(terrain, odom_T_opt, cam, Eigen::Vector3d(c.x(), c.y(), h));
    }

  auto trueEdgeAt = [&](int i, int j) {
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= rows || b >= cols) continue;
        lo = std::min(lo, truth.at(a, b));
        hi = std::max(hi, truth.at(a, b));
      }
    return hi - lo >= edge_threshold;
  };
  auto trueEdge = trueEdgeAt;
  ASSERT_GT(rows * cols, 0);
  // Cells whose square, dilated by a quarter cell (5 mm = 3 sigma of the depth noise on a strip
  // face 0.6 m away), holds a height discontinuity (a strip edge crosses or touches them): the
  // truth sampled at the centre is then either side of the step, while the map reports the highest
  // surface seen in the cell (a face on a cell border scatters into both cells); these cells are
  // judged by the edge criterion, not by the RMSE.
  std::vector<char> straddles(rows * cols, 0);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      double lo = 1e9, hi = -1e9;
      for (int a = 0; a <= 6; ++a)
        for (int b = 0; b <= 6; ++b) {
          const double h = hexapod_sim::terrainHeightAt(terrain, map->origin.x + (i - 0.25 + 0.25 * a) * res,
                                                        map->origin.y + (j - 0.25 + 0.25 * b) * res);
          lo = std::min(lo, h);
          hi = std::max(hi, h);
        }
      straddles[idx(i, j)] = hi - lo > 0.01;
    }
  // Coverage and RMSE.
  std::size_t n_foot = 0, n_known_foot = 0, n_known = 0, n_known_outside = 0, n_rmse = 0;
  double sq = 0.0, max_err = 0.0, sq_all = 0.0;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      const float e = map->elevation[idx(i, j)];
      const bool known = std::isfinite(e);
      n_known += known;
      if (!foot[idx(i, j)]) {
        n_known_outside += known;
        continue;
      }
      ++n_foot;
      if (!known) continue;
      ++n_known_foot;
      const double err = e - truth.at(i, j);
      sq_all += err * err;
      if (straddles[idx(i, j)]) continue;
      if (std::abs(err) > 0.02)
        std::printf("large error at (%d, %d): elev %.3f truth %.3f\n", i, j, e, truth.at(i, j));
      ++n_rmse;
      sq += err * err;
      max_err = std::max(max_err, std::abs(err));
    }
  ASSERT_GT(n_foot, 500u) << "camera footprint implausibly small";
  const double rmse = std::sqrt(sq / std::max<std::size_t>(1, n_rmse));
  const double rmse_all = std::sqrt(sq_all / std::max<std::size_t>(1, n_known_foot));
  const double known_frac = static_cast<double>(n_known_foot) / n_foot;

  // Edges.
  auto detected = [&](int i, int j) {
    const float v = map->edge[idx(i, j)];
    return std::isfinite(v) && v >= edge_threshold;
  };
  auto near = [&](int i, int j, auto&& pred) {
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        const int a = i + di, b = j + dj;
        if (a >= 0 && b >= 0 && a < rows && b < cols && pred(a, b)) return true;
      }
    return false;
  };
  std::size_t n_obs_edges = 0, n_found = 0, n_detected = 0, n_detected_true = 0;
  for (int i = 1; i + 1 < rows; ++i)
    for (int j = 1; j + 1 < cols; ++j) {
      if (detected(i, j)) {
        ++n_detected;
        if (near(i, j, trueEdge)) ++n_detected_true;
        else std::printf("false edge at (%d, %d): edge %.3f elev %.3f truth %.3f\n", i, j, map->edge[idx(i, j)],
                         map->elevation[idx(i, j)], truth.at(i, j));
      }
      if (!trueEdge(i, j)) continue;
      bool observable = true;
      for (int di = -1; di <= 1; ++di)
        for (int dj = -1; dj <= 1; ++dj) observable = observable && foot[idx(i + di, j + dj)];
      if (!observable) continue;
      ++n_obs_edges;
      if (near(i, j, detected)) ++n_found;
      else std::printf("missed edge at (%d, %d): truth %.3f elev %.3f\n", i, j, truth.at(i, j),
                       map->elevation[idx(i, j)]);
    }

  std::printf(
      "map stamp %.3f s, robot (%.3f %.3f %.3f), origin (%.3f %.3f), %dx%d @ %.3f m\n"
      "footprint %zu cells, known in footprint %zu (%.1f %%), known outside %zu, known total %zu\n"
      "RMSE %.4f m, max |err| %.4f m over %zu seen cells without an edge inside; RMSE incl. edge cells %.4f m\n"
      "edges: observable true %zu, found within 1 cell %zu; detected %zu, near a true edge %zu\n",
      stamp, map->robot.x, map->robot.y, map->robot.z, map->origin.x, map->origin.y, rows, cols, res, n_foot,
      n_known_foot, 100.0 * known_frac, n_known_outside, n_known, rmse, max_err, n_rmse, rmse_all, n_obs_edges, n_found,
      n_detected, n_detected_true);

  EXPECT_LE(rmse, rmse_max);
  EXPECT_GE(known_frac, known_min);
  EXPECT_GT(n_obs_edges, 50u) << "the strips' edges should be in view";
  EXPECT_EQ(n_found, n_obs_edges) << "true strip edges without a detected edge within 1 cell";
  EXPECT_EQ(n_detected_true, n_detected) << "detected edges more than 1 cell from a true edge";
}

int main(int argc, char** argv) { return hexapod_description::runRostest(argc, argv, "perception_sim_rostest", 2); }
