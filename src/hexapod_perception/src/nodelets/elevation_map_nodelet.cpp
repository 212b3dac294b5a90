/// ElevationMapNodelet: shared TerrainMap -> /elevation_map (hexapod_msgs/ElevationMap) once
/// per fused cloud (i.e. at the camera rate), centred on base_link; rviz views (coloured
/// PointCloud2, edge OccupancyGrid, occupied-voxel MarkerArray, all rate-limited); ~clear_map.
/// When the camera stops, it keeps publishing at idle_publish_rate with the window following the
/// latest base_link TF, and the stamp stays the newest fused cloud's so consumers can see the age.
#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <hexapod_msgs/ElevationMap.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_msgs/Header.h>
#include <std_srvs/Empty.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "hexapod_perception/cloud_fusion.h"
#include "hexapod_perception/elevation_grid.h"
#include "hexapod_perception/ros/map_registry.h"
#include "hexapod_perception/ros/diagnostics.h"
#include "hexapod_perception/ros/params.h"

namespace hexapod_perception {

namespace {
using ros_layer::keyValue;
/// Jet colour map of t in [0, 1] packed as PCL's float rgb.
float jet(double t) {
  t = std::min(1.0, std::max(0.0, t));
  auto c = [](double v) { return static_cast<std::uint32_t>(255.0 * std::min(1.0, std::max(0.0, v))); };
  const std::uint32_t r = c(1.5 - std::abs(4 * t - 3)), g = c(1.5 - std::abs(4 * t - 2)), b = c(1.5 - std::abs(4 * t - 1));
  const std::uint32_t rgb = (r << 16) | (g << 8) | b;
  float f;
  std::memcpy(&f, &rgb, sizeof(f));
  return f;
}
}  // namespace

class ElevationMapNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      params_ = ros_layer::loadParams(pnh);
      shared_ = ros_layer::acquireSharedMap(params_.map_name, params_.map);
    } catch (const std::exception& e) {
      NODELET_FATAL("elevation_map: invalid parameters: %s", e.what());
      throw;
    }
    tf_buffer_ = ros_layer::acquireTfBuffer(nh);  // shared with the other perception nodelet of this process
    map_pub_ = nh.advertise<hexapod_msgs::ElevationMap>("/elevation_map", 5);
    points_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("points", 2);
    edges_pub_ = pnh.advertise<nav_msgs::OccupancyGrid>("edges", 2);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("/octomap/occupied", 1);
    diag_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
    clear_srv_ = pnh.advertiseService("clear_map", &ElevationMapNodelet::onClear, this);
    update_sub_ = nh.subscribe(params_.update_topic, 10, &ElevationMapNodelet::onUpdate, this);
    idle_timer_ = nh.createWallTimer(ros::WallDuration(1.0 / params_.idle_publish_rate), &ElevationMapNodelet::onIdle, this);
    diag_timer_ = nh.createWallTimer(ros::WallDuration(1.0 / params_.diagnostics_rate),
                                     &ElevationMapNodelet::publishDiagnostics, this);
    NODELET_INFO("elevation_map: %dx%d cells of %.3f m, %.2f m ahead of %s, in %s", params_.grid.rows,
                 params_.grid.cols, params_.grid.resolution, params_.grid.offset_ahead, params_.robot_frame.c_str(),
                 params_.map_frame.c_str());
  }

  void onUpdate(const std_msgs::HeaderConstPtr&) {
    last_update_ = ros::WallTime::now();
    const RobotSnapshot r = snapshot();
    publish(r.position, r.yaw, r.stamp, false);
    // Deferred map maintenance (crop + prune, 10-20 ms once per crop_distance walked): after the
    // grid of this cloud is out, in the gap before the next cloud, so it is off the latency path.
    if (shared_->map.config().deferred_crop) {
      double ms = 0.0;
      {
        std::unique_lock<std::shared_mutex> lock(shared_->mutex);
        ms = shared_->map.maintain(shared_->robot.cast<float>());
      }
      if (ms > 0.0) maintain_ms_.add(ms);
    }
  }

  void onIdle(const ros::WallTimerEvent&) {
    if (!last_update_.isZero() && (ros::WallTime::now() - last_update_).toSec() < params_.stale_timeout) return;
    // With nothing fused yet this still follows the robot, so consumers get an all-unknown grid.
    const RobotSnapshot r = snapshot();
    Eigen::Vector3d robot = r.position;
    double yaw = r.yaw;
    const ros::Time stamp = r.stamp;
    try {
      const Eigen::Isometry3d T = tf2::transformToEigen(tf_buffer_->lookupTransform(params_.map_frame, params_.robot_frame, ros::Time(0)));
      robot = T.translation();
      yaw = std::atan2(T.linear()(1, 0), T.linear()(0, 0));
    } catch (const tf2::TransformException& e) {
      NODELET_WARN_THROTTLE(5.0, "elevation_map: idle re-publish without %s -> %s: %s", params_.robot_frame.c_str(),
                            params_.map_frame.c_str(), e.what());
      if (stamp.isZero()) return;
    }
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++idle_published_;
    }
    publish(robot, yaw, stamp, true);
  }

  /// The robot pose and stamp of the newest fused cloud, read under the map's lock.
  struct RobotSnapshot {
    Eigen::Vector3d position;
    double yaw;
    ros::Time stamp;
  };
  RobotSnapshot snapshot() const {
    std::shared_lock<std::shared_mutex> lock(shared_->mutex);
    return {shared_->robot, shared_->yaw, shared_->stamp};
  }

  void publish(const Eigen::Vector3d& robot, double yaw, const ros::Time& stamp, bool idle) {
    const ros::WallTime t0 = ros::WallTime::now();
    ElevationGrid grid;
    {
      std::shared_lock<std::shared_mutex> lock(shared_->mutex);
      buildElevationGrid(shared_->map, params_.grid, params_.edge, robot, yaw, grid);
    }
    const ros::WallTime t1 = ros::WallTime::now();
    hexapod_msgs::ElevationMapPtr msg(new hexapod_msgs::ElevationMap);
    msg->header.frame_id = params_.map_frame;
    msg->header.stamp = stamp;
    msg->resolution = grid.resolution;
    msg->rows = static_cast<std::uint32_t>(grid.rows);
    msg->cols = static_cast<std::uint32_t>(grid.cols);
    msg->origin.x = grid.origin_x;
    msg->origin.y = grid.origin_y;
    msg->robot.x = robot.x();
    msg->robot.y = robot.y();
    msg->robot.z = robot.z();
    msg->elevation = grid.elevation;
    msg->edge = grid.edge;
    map_pub_.publish(hexapod_msgs::ElevationMapConstPtr(msg));
    const ros::WallTime t2 = ros::WallTime::now();
    const double latency_ms = stamp.isZero() ? 0.0 : (ros::Time::now() - stamp).toSec() * 1e3;
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++published_;
      extract_ms_.add((t1 - t0).toSec() * 1e3);
      publish_ms_.add((t2 - t0).toSec() * 1e3);
      if (!idle) latency_ms_.add(latency_ms);
      known_fraction_ = static_cast<double>(grid.numKnown()) / static_cast<double>(grid.elevation.size());
    }
    publishViews(grid, robot, stamp);
  }

  void publishViews(const ElevationGrid& g, const Eigen::Vector3d& robot, const ros::Time& stamp) {
    const ros::WallTime now = ros::WallTime::now();
    if (params_.points_rate > 0 && (now - last_points_).toSec() >= 1.0 / params_.points_rate) {
      last_points_ = now;
      if (points_pub_.getNumSubscribers() > 0) {
        sensor_msgs::PointCloud2Ptr pc(new sensor_msgs::PointCloud2);
        pc->header.frame_id = params_.map_frame;
        pc->header.stamp = stamp;
        sensor_msgs::PointCloud2Modifier mod(*pc);
        mod.setPointCloud2Fields(4, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32,
                                 "z", 1, sensor_msgs::PointField::FLOAT32, "rgb", 1, sensor_msgs::PointField::FLOAT32);
        mod.resize(g.numKnown());
        sensor_msgs::PointCloud2Iterator<float> x(*pc, "x"), y(*pc, "y"), z(*pc, "z"), rgb(*pc, "rgb");
        const double lo = robot.z() + params_.grid.band_min, hi = robot.z() + params_.grid.band_max;
        for (int i = 0; i < g.rows; ++i)
          for (int j = 0; j < g.cols; ++j) {
            const float h = g.at(g.elevation, i, j);
            if (!std::isfinite(h)) continue;
            *x = static_cast<float>(g.origin_x + (i + 0.5) * g.resolution);
            *y = static_cast<float>(g.origin_y + (j + 0.5) * g.resolution);
            *z = h;
            *rgb = jet((h - lo) / (hi - lo));
            ++x, ++y, ++z, ++rgb;
          }
        points_pub_.publish(sensor_msgs::PointCloud2ConstPtr(pc));
      }
      if (edges_pub_.getNumSubscribers() > 0) {
        nav_msgs::OccupancyGridPtr og(new nav_msgs::OccupancyGrid);
        og->header.frame_id = params_.map_frame;
        og->header.stamp = stamp;
        og->info.map_load_time = stamp;
        og->info.resolution = static_cast<float>(g.resolution);
        og->info.width = static_cast<std::uint32_t>(g.rows);   // x
        og->info.height = static_cast<std::uint32_t>(g.cols);  // y
        og->info.origin.position.x = g.origin_x;
        og->info.origin.position.y = g.origin_y;
        og->info.origin.position.z = robot.z() + params_.grid.band_min;
        og->info.origin.orientation.w = 1.0;
        og->data.assign(static_cast<std::size_t>(g.rows) * g.cols, -1);
        // 100 = a height difference of 0.1 m or more.
        for (int i = 0; i < g.rows; ++i)
          for (int j = 0; j < g.cols; ++j) {
            const float e = g.at(g.edge, i, j);
            if (std::isfinite(e))
              og->data[static_cast<std::size_t>(j) * g.rows + i] = static_cast<std::int8_t>(std::min(100.0, e * 1000.0));
          }
        edges_pub_.publish(nav_msgs::OccupancyGridConstPtr(og));
      }
    }
    if (params_.markers_rate > 0 && (now - last_markers_).toSec() >= 1.0 / params_.markers_rate) {
      last_markers_ = now;
      if (markers_pub_.getNumSubscribers() > 0) {
        visualization_msgs::MarkerArrayPtr arr(new visualization_msgs::MarkerArray);
        visualization_msgs::Marker m;
        m.header.frame_id = params_.map_frame;
        m.header.stamp = stamp;
        m.ns = "occupied";
        m.id = 0;
        m.type = visualization_msgs::Marker::CUBE_LIST;
        m.action = visualization_msgs::Marker::ADD;
        m.pose.orientation.w = 1.0;
        {
          std::shared_lock<std::shared_mutex> lock(shared_->mutex);
          const TerrainMap& map = shared_->map;
          m.scale.x = m.scale.y = m.scale.z = map.resolution();
          map.columns().forEach([&](std::uint16_t kx, std::uint16_t ky, const ColumnCell& c) {
            geometry_msgs::Point p;
            p.x = map.keyToCoord(kx);
            p.y = map.keyToCoord(ky);
            p.z = map.keyToCoord(c.kz);
            m.points.push_back(p);
          });
        }
        m.color.r = 0.2f;
        m.color.g = 0.6f;
        m.color.b = 1.0f;
        m.color.a = 0.8f;
        arr->markers.push_back(m);
        markers_pub_.publish(visualization_msgs::MarkerArrayConstPtr(arr));
      }
    }
  }

  bool onClear(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    {
      std::unique_lock<std::shared_mutex> lock(shared_->mutex);
      shared_->map.clear();
      ++shared_->clears;
    }
    NODELET_INFO("elevation_map: map cleared");
    return true;
  }

  void publishDiagnostics(const ros::WallTimerEvent&) {
    diagnostic_msgs::DiagnosticArrayPtr arr(new diagnostic_msgs::DiagnosticArray);
    arr->header.stamp = ros::Time::now();
    diagnostic_msgs::DiagnosticStatus st;
    st.name = "hexapod_perception: elevation_map";
    st.hardware_id = "/elevation_map";
    const double since = last_update_.isZero() ? -1.0 : (ros::WallTime::now() - last_update_).toSec();
    std::lock_guard<std::mutex> lock(stats_mutex_);
    const bool stale = since < 0 || since > params_.stale_timeout;
    st.level = stale ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
    st.message = stale ? "no map update for " + std::to_string(std::max(0.0, since)) + " s: re-publishing at the idle rate"
                       : "publishing at the camera rate";
    st.values = {keyValue("maps_published", published_), keyValue("maps_idle", idle_published_),
                 keyValue("seconds_since_update", since), keyValue("extract_ms_median", extract_ms_.quantile(0.5)),
                 keyValue("extract_ms_p95", extract_ms_.quantile(0.95)), keyValue("publish_ms_p95", publish_ms_.quantile(0.95)),
                 keyValue("latency_ms_median", latency_ms_.quantile(0.5)), keyValue("latency_ms_p95", latency_ms_.quantile(0.95)),
                 keyValue("known_fraction", known_fraction_), keyValue("clears", shared_->clears.load()),
                 keyValue("crops", static_cast<double>(maintain_ms_.count())), keyValue("crop_ms_max", maintain_ms_.max())};
    arr->status.push_back(st);
    diag_pub_.publish(diagnostic_msgs::DiagnosticArrayConstPtr(arr));
  }

  ros_layer::PerceptionParams params_;
  std::shared_ptr<ros_layer::SharedMap> shared_;
  std::shared_ptr<tf2_ros::Buffer> tf_buffer_;
  ros::Publisher map_pub_, points_pub_, edges_pub_, markers_pub_, diag_pub_;
  ros::ServiceServer clear_srv_;
  ros::Subscriber update_sub_;
  ros::WallTimer idle_timer_, diag_timer_;
  ros::WallTime last_update_, last_points_, last_markers_;

  std::mutex stats_mutex_;
  std::size_t published_ = 0, idle_published_ = 0;
  double known_fraction_ = 0.0;
  RollingStats extract_ms_, publish_ms_, latency_ms_, maintain_ms_;
};

}  // namespace hexapod_perception

PLUGINLIB_EXPORT_CLASS(hexapod_perception::ElevationMapNodelet, nodelet::Nodelet)
