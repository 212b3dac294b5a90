/// ElevationMappingNodelet: the ROS layer over ElevationMapper (paper Section 3.2).
///  - /camera/depth/points + TF -> ElevationMapper::insert, on a callback queue and thread of its own.
///    A tf2 MessageFilter holds each cloud until odom <- optical frame is known at its stamp; clouds
///    whose transform never arrives fall off its queue and are counted as dropped.
///  - after each fused cloud, /elevation_map (hexapod_msgs/ElevationMap) centred on base_link, on the
///    nodelet's own queue (so a slow insertion never delays the grid of the previous cloud), then the
///    deferred crop; when the camera stops, re-publishes at idle_publish_rate with the window following
///    the latest base_link TF (the stamp stays the newest fused cloud's, so consumers see the age).
///  - rviz views (coloured PointCloud2, edge OccupancyGrid, occupied-voxel MarkerArray, rate-limited),
///    ~clear_map, /diagnostics (diagnostic_updater, at diagnostics_rate of wall time).
/// Runs in any nodelet manager or standalone: the map lives in this nodelet's ElevationMapper.
#include <hexapod_description/ros/nodelet_init.h>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <functional>
#include <initializer_list>
#include <memory>
#include <mutex>
#include <sstream>
#include <utility>

#include <diagnostic_updater/diagnostic_updater.h>
#include <hexapod_description/robot_description.h>
#include <hexapod_description/ros/grid_conversions.h>
#include <hexapod_msgs/ElevationMap.h>
#include <message_filters/subscriber.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/callback_queue.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_srvs/Empty.h>
#include <tf2_eigen/tf2_eigen.h>
#include <urdf_model/model.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "hexapod_perception/elevation_mapper.h"
#include "hexapod_perception/ros/cloud_conversions.h"
#include "hexapod_perception/ros/params.h"

namespace hexapod_perception {

namespace {
const char* reasonName(tf2_ros::FilterFailureReason r) {
  switch (r) {
    case tf2_ros::filter_failure_reasons::OutTheBack: return "older than the TF buffer";
    case tf2_ros::filter_failure_reasons::EmptyFrameID: return "empty frame_id";
    default: return "transform never arrived (queue overflow)";
  }
}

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

/// A function queued on a ros::CallbackQueue (the grid publication after a fused cloud).
class FunctionCallback : public ros::CallbackInterface {
 public:
  explicit FunctionCallback(std::function<void()> f) : f_(std::move(f)) {}
  CallResult call() override {
    f_();
    return Success;
  }

 private:
  std::function<void()> f_;
};

/// One diagnostic value per (key, number).
void addValues(diagnostic_updater::DiagnosticStatusWrapper& st,
               std::initializer_list<std::pair<const char*, double>> values) {
  for (const auto& kv : values) st.add(kv.first, kv.second);
}

/// base_link heading [rad] of a map <- robot transform.
double yawOf(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

/// Self-filter TF chains from the robot description: per leg, thigh -> shank -> foot link origins.
std::vector<std::vector<std::string>> selfFilterChains(const hexapod_description::RobotDescription& robot) {
  std::vector<std::vector<std::string>> chains;
  for (const hexapod_description::Leg& leg : robot.legs) {
    std::vector<std::string> chain;
    for (int k = 1; k < 3; ++k) {
      const auto joint = robot.model ? robot.model->getJoint(leg.joints[k].name) : nullptr;
      if (!joint) throw std::runtime_error("robot description: no joint " + leg.joints[k].name);
      chain.push_back(joint->child_link_name);
    }
    chain.push_back(leg.foot_link);
    chains.push_back(chain);
  }
  return chains;
}
}  // namespace

class ElevationMappingNodelet : public nodelet::Nodelet {
 public:
  ~ElevationMappingNodelet() override {
    if (cloud_spinner_) cloud_spinner_->stop();
    if (publish_queue_ != nullptr) publish_queue_->removeByID(reinterpret_cast<std::uint64_t>(this));
  }

 private:
  using Filter = tf2_ros::MessageFilter<sensor_msgs::PointCloud2>;

  void onInit() override { hexapod_description::initNodelet(getName(), [this] { init(); }); }

  void init() {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    params_ = ros_layer::loadParams(pnh);  // throws ParameterError naming the parameter
    mapper_ = std::make_unique<ElevationMapper>(params_.mapper);
    if (params_.self_filter) self_chains_ = selfFilterChains(loadRobot(nh, pnh));
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(10.0));
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh, true);

    // Insertion: its own queue and thread (the manager's workers keep serving extraction and views).
    ros::NodeHandle cloud_nh(nh);
    cloud_nh.setCallbackQueue(&cloud_queue_);
    sub_.subscribe(cloud_nh, params_.cloud_topic, 5);
    sub_.registerCallback(&ElevationMappingNodelet::onReceived, this);
    filter_ = std::make_unique<Filter>(sub_, *tf_buffer_, params_.map_frame,
                                       static_cast<std::uint32_t>(params_.cloud_queue_size), cloud_nh);
    filter_->registerCallback(&ElevationMappingNodelet::onCloud, this);
    filter_->registerFailureCallback(boost::bind(&ElevationMappingNodelet::onDropped, this, boost::placeholders::_1,
                                                 boost::placeholders::_2));
    publish_queue_ = nh.getCallbackQueue();

    map_pub_ = nh.advertise<hexapod_msgs::ElevationMap>("/elevation_map", 5);
    points_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("points", 2);
    edges_pub_ = pnh.advertise<nav_msgs::OccupancyGrid>("edges", 2);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("/octomap/occupied", 1);
    // Status names "hexapod_perception: cloud_fusion" / ": elevation_map", whatever process hosts the nodelet.
    diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, "/hexapod_perception");
    diagnostics_->setHardwareID("none");
    diagnostics_->add("cloud_fusion", this, &ElevationMappingNodelet::fusionStatus);
    diagnostics_->add("elevation_map", this, &ElevationMappingNodelet::mapStatus);
    clear_srv_ = pnh.advertiseService("clear_map", &ElevationMappingNodelet::onClear, this);
    idle_timer_ = nh.createWallTimer(ros::WallDuration(1.0 / params_.idle_publish_rate),
                                     &ElevationMappingNodelet::onIdle, this);
    diag_timer_ = nh.createWallTimer(ros::WallDuration(1.0 / params_.diagnostics_rate),
                                     [this](const ros::WallTimerEvent&) { diagnostics_->force_update(); });
    cloud_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &cloud_queue_);
    cloud_spinner_->start();
    const ElevationMapperConfig& c = params_.mapper;
    NODELET_INFO("elevation_mapping: %s -> /elevation_map %dx%d cells of %.3f m, %.2f m ahead of %s, in %s "
                 "(map %.3f m, keep +-%.2f m, self-filter %zu legs)",
                 params_.cloud_topic.c_str(), c.grid.rows, c.grid.cols, c.grid.resolution, c.grid.offset_ahead,
                 params_.robot_frame.c_str(), params_.map_frame.c_str(), c.map.resolution, c.map.keep_half_size,
                 self_chains_.size());
  }

  /// The robot description for the self-filter: ~urdf_path, else /robot_description, else the package's URDF.
  static hexapod_description::RobotDescription loadRobot(const ros::NodeHandle& nh, const ros::NodeHandle& pnh) {
    const std::string share = ros::package::getPath("hexapod_description");
    const std::string robot_yaml = pnh.param<std::string>("robot_yaml", share + "/config/robot.yaml");
    std::string urdf_path = pnh.param<std::string>("urdf_path", ""), xml;
    if (urdf_path.empty() && nh.getParam("/robot_description", xml))
      return hexapod_description::loadRobotDescriptionFromString(xml, robot_yaml);
    if (urdf_path.empty()) urdf_path = share + "/urdf/hexapod.urdf";
    return hexapod_description::loadRobotDescription(urdf_path, robot_yaml);
  }

  // ---------------------------------------------------------------- insertion (cloud thread)

  void onReceived(const sensor_msgs::PointCloud2ConstPtr&) {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++received_;
    last_received_ = ros::WallTime::now();
  }

  void onDropped(const sensor_msgs::PointCloud2ConstPtr& msg, tf2_ros::FilterFailureReason reason) {
    std::size_t dropped;
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      dropped = ++dropped_;
    }
    NODELET_WARN_THROTTLE(1.0, "elevation_mapping: dropped cloud stamped %.3f: no transform %s -> %s (%s); %zu dropped so far",
                          msg->header.stamp.toSec(), msg->header.frame_id.c_str(), params_.map_frame.c_str(),
                          reasonName(reason), dropped);
  }

  void onCloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
    const ros::WallTime t0 = ros::WallTime::now();
    const double tf_wait = (ros::Time::now() - msg->header.stamp).toSec();
    Eigen::Isometry3d map_T_sensor, map_T_robot;
    try {
      map_T_sensor = tf2::transformToEigen(
          tf_buffer_->lookupTransform(params_.map_frame, msg->header.frame_id, msg->header.stamp));
    } catch (const tf2::TransformException& e) {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++dropped_;
      NODELET_WARN_THROTTLE(1.0, "elevation_mapping: dropped cloud: %s", e.what());
      return;
    }
    try {
      map_T_robot = tf2::transformToEigen(
          tf_buffer_->lookupTransform(params_.map_frame, params_.robot_frame, msg->header.stamp));
    } catch (const tf2::TransformException& e) {
      NODELET_WARN_THROTTLE(1.0, "elevation_mapping: no %s -> %s at the cloud stamp (%s); centring the map on the sensor",
                            params_.robot_frame.c_str(), params_.map_frame.c_str(), e.what());
      map_T_robot = map_T_sensor;
    }
    const std::string bad = ros_layer::checkCloud(*msg);
    if (!bad.empty()) {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++malformed_;
      NODELET_WARN_THROTTLE(1.0, "elevation_mapping: cloud in %s ignored: %s", msg->header.frame_id.c_str(), bad.c_str());
      return;
    }
    ros_layer::fromMessage(*msg, cloud_);
    if (!updateSelfFilter(msg->header.stamp)) {
      // The legs' TF (robot_state_publisher) is not there yet: a leg seen now would stay in the
      // map (nothing carves a voxel the camera only sees from the front), so wait for it, at most
      // self_filter/wait of ROS time after the first cloud, then fuse without those legs.
      if (first_cloud_.isZero()) first_cloud_ = msg->header.stamp;
      if ((msg->header.stamp - first_cloud_).toSec() < params_.self_filter_wait) {
        std::lock_guard<std::mutex> lock(stats_mutex_);
        ++waiting_self_;
        return;
      }
    }
    const ros::WallTime t1 = ros::WallTime::now();
    const RobotPose robot{map_T_robot.translation(), yawOf(map_T_robot), msg->header.stamp.toNSec()};
    const FusionStats fs = mapper_->insert(cloud_, map_T_sensor.cast<float>(), robot, capsules_);
    requestPublish();
    const ros::WallTime t2 = ros::WallTime::now();
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++fused_;
    if (fs.counts.output == 0) ++empty_;
    points_in_ = fs.counts.input;
    points_out_ = fs.counts.output;
    points_self_ = fs.counts.self;
    unpack_ms_.add((t1 - t0).toSec() * 1e3);
    filter_ms_.add(fs.filter_ms);
    insert_ms_.add(fs.insert.insert_ms);
    crop_ms_.add(fs.insert.crop_ms);
    total_ms_.add((t2 - t0).toSec() * 1e3);
    tf_wait_ms_.add(tf_wait * 1e3);
    if (tf_wait > params_.tf_wait_warn)
      NODELET_WARN_THROTTLE(5.0, "elevation_mapping: cloud waited %.0f ms for %s -> %s", tf_wait * 1e3,
                            msg->header.frame_id.c_str(), params_.map_frame.c_str());
  }

  /// Leg capsules in the map frame at `stamp` (the latest TF if the stamp is not yet available, e.g.
  /// robot_state_publisher lagging the camera by a tick); legs without TF are skipped (counted).
  /// Returns false if a leg's TF is missing (and no complete set was ever seen).
  bool updateSelfFilter(const ros::Time& stamp) {
    if (!params_.self_filter) return true;
    capsules_.clear();
    std::size_t missing = 0;
    for (const std::vector<std::string>& chain : self_chains_) {
      Eigen::Vector3f prev;
      for (std::size_t k = 0; k < chain.size(); ++k) {
        Eigen::Vector3f p;
        try {
          const ros::Time t = tf_buffer_->canTransform(params_.map_frame, chain[k], stamp) ? stamp : ros::Time(0);
          p = tf2::transformToEigen(tf_buffer_->lookupTransform(params_.map_frame, chain[k], t)).translation().cast<float>();
        } catch (const tf2::TransformException& e) {
          ++missing;
          NODELET_WARN_ONCE("elevation_mapping: self-filter without %s (%s); that leg is not filtered", chain[k].c_str(),
                            e.what());
          break;
        }
        if (k > 0) capsules_.push_back({prev, p, static_cast<float>(params_.self_filter_radius)});
        prev = p;
      }
    }
    if (missing == 0) self_complete_once_ = true;
    std::lock_guard<std::mutex> lock(stats_mutex_);
    self_missing_ = missing;
    return missing == 0 || self_complete_once_;
  }

  /// Queues one grid publication on the nodelet's queue (coalesced: at most one pending).
  void requestPublish() {
    if (publish_pending_.exchange(true)) return;
    publish_queue_->addCallback(boost::make_shared<FunctionCallback>([this] { onFused(); }),
                                reinterpret_cast<std::uint64_t>(this));
  }

  // ---------------------------------------------------------------- extraction (nodelet queue)

  void onFused() {
    publish_pending_ = false;
    last_update_ = ros::WallTime::now();
    RobotPose robot;  // pose and stamp of one cloud, read under one lock
    mapper_->latestPose(robot);
    publish(robot, stampOf(robot), false);
    // Deferred map maintenance (crop + prune, 10-20 ms once per crop_distance walked): after the
    // grid of this cloud is out, in the gap before the next cloud, so it is off the latency path.
    if (params_.mapper.map.deferred_crop) {
      const double ms = mapper_->maintain();
      std::lock_guard<std::mutex> lock(stats_mutex_);
      if (ms > 0.0) maintain_ms_.add(ms);
    }
  }

  static ros::Time stampOf(const RobotPose& robot) { return ros::Time().fromNSec(robot.stamp_ns); }

  void onIdle(const ros::WallTimerEvent&) {
    if (!last_update_.isZero() && (ros::WallTime::now() - last_update_).toSec() < params_.stale_timeout) return;
    // With nothing fused yet this still follows the robot, so consumers get an all-unknown grid.
    RobotPose robot;
    mapper_->latestPose(robot);
    const ros::Time stamp = stampOf(robot);
    try {
      const Eigen::Isometry3d T =
          tf2::transformToEigen(tf_buffer_->lookupTransform(params_.map_frame, params_.robot_frame, ros::Time(0)));
      robot = {T.translation(), yawOf(T)};
    } catch (const tf2::TransformException& e) {
      NODELET_WARN_THROTTLE(5.0, "elevation_mapping: idle re-publish without %s -> %s: %s", params_.robot_frame.c_str(),
                            params_.map_frame.c_str(), e.what());
      if (stamp.isZero()) return;
    }
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++idle_published_;
    }
    publish(robot, stamp, true);
  }

  void publish(const RobotPose& robot, const ros::Time& stamp, bool idle) {
    const ros::WallTime t0 = ros::WallTime::now();
    const ElevationGrid grid = mapper_->extract(robot);
    const ros::WallTime t1 = ros::WallTime::now();
    hexapod_msgs::ElevationMapPtr msg(new hexapod_msgs::ElevationMap);
    msg->header.frame_id = params_.map_frame;
    msg->header.stamp = stamp;
    hexapod_description::toMessage(grid, *msg);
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
    publishViews(grid, robot.position, stamp);
  }

  void publishViews(const ElevationGrid& g, const Eigen::Vector3d& robot, const ros::Time& stamp) {
    const ros::WallTime now = ros::WallTime::now();
    const ElevationGridConfig& gc = params_.mapper.grid;
    if (params_.points_rate > 0 && (now - last_points_).toSec() >= 1.0 / params_.points_rate) {
      last_points_ = now;
      if (points_pub_.getNumSubscribers() > 0) publishPoints(g, robot.z() + gc.band_min, robot.z() + gc.band_max, stamp);
      if (edges_pub_.getNumSubscribers() > 0) publishEdges(g, robot.z() + gc.band_min, stamp);
    }
    if (params_.markers_rate > 0 && (now - last_markers_).toSec() >= 1.0 / params_.markers_rate) {
      last_markers_ = now;
      if (markers_pub_.getNumSubscribers() > 0) publishMarkers(stamp);
    }
  }

  /// Known cells as a PointCloud2 coloured by height over [lo, hi] [m].
  void publishPoints(const ElevationGrid& g, double lo, double hi, const ros::Time& stamp) {
    sensor_msgs::PointCloud2Ptr pc(new sensor_msgs::PointCloud2);
    pc->header.frame_id = params_.map_frame;
    pc->header.stamp = stamp;
    sensor_msgs::PointCloud2Modifier mod(*pc);
    mod.setPointCloud2Fields(4, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32,
                             "z", 1, sensor_msgs::PointField::FLOAT32, "rgb", 1, sensor_msgs::PointField::FLOAT32);
    mod.resize(g.numKnown());
    sensor_msgs::PointCloud2Iterator<float> x(*pc, "x"), y(*pc, "y"), z(*pc, "z"), rgb(*pc, "rgb");
    for (int i = 0; i < g.geometry.rows; ++i)
      for (int j = 0; j < g.geometry.cols; ++j) {
        const float h = g.elevation[g.geometry.index(i, j)];
        if (!std::isfinite(h)) continue;
        *x = static_cast<float>(g.geometry.origin.x() + (i + 0.5) * g.geometry.resolution);
        *y = static_cast<float>(g.geometry.origin.y() + (j + 0.5) * g.geometry.resolution);
        *z = h;
        *rgb = jet((h - lo) / (hi - lo));
        ++x, ++y, ++z, ++rgb;
      }
    points_pub_.publish(sensor_msgs::PointCloud2ConstPtr(pc));
  }

  /// The edge layer as an OccupancyGrid at height z [m]: 100 = a height difference of 0.1 m or more.
  void publishEdges(const ElevationGrid& g, double z, const ros::Time& stamp) {
    nav_msgs::OccupancyGridPtr og(new nav_msgs::OccupancyGrid);
    og->header.frame_id = params_.map_frame;
    og->header.stamp = stamp;
    og->info.map_load_time = stamp;
    og->info.resolution = static_cast<float>(g.geometry.resolution);
    og->info.width = static_cast<std::uint32_t>(g.geometry.rows);   // x
    og->info.height = static_cast<std::uint32_t>(g.geometry.cols);  // y
    og->info.origin.position.x = g.geometry.origin.x();
    og->info.origin.position.y = g.geometry.origin.y();
    og->info.origin.position.z = z;
    og->info.origin.orientation.w = 1.0;
    og->data.assign(static_cast<std::size_t>(g.geometry.rows) * g.geometry.cols, -1);
    for (int i = 0; i < g.geometry.rows; ++i)
      for (int j = 0; j < g.geometry.cols; ++j) {
        const float e = g.edge[g.geometry.index(i, j)];
        if (std::isfinite(e))
          og->data[static_cast<std::size_t>(j) * g.geometry.rows + i] = static_cast<std::int8_t>(std::min(100.0, e * 1000.0));
      }
    edges_pub_.publish(nav_msgs::OccupancyGridConstPtr(og));
  }

  /// Occupied voxels as one CUBE_LIST marker.
  void publishMarkers(const ros::Time& stamp) {
    visualization_msgs::MarkerArrayPtr arr(new visualization_msgs::MarkerArray);
    visualization_msgs::Marker m;
    m.header.frame_id = params_.map_frame;
    m.header.stamp = stamp;
    m.ns = "occupied";
    m.id = 0;
    m.type = visualization_msgs::Marker::CUBE_LIST;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = m.scale.z = params_.mapper.map.resolution;
    mapper_->forEachOccupied([&](const Eigen::Vector3d& c) {
      geometry_msgs::Point p;
      p.x = c.x();
      p.y = c.y();
      p.z = c.z();
      m.points.push_back(p);
    });
    m.color.r = 0.2f;
    m.color.g = 0.6f;
    m.color.b = 1.0f;
    m.color.a = 0.8f;
    arr->markers.push_back(m);
    markers_pub_.publish(visualization_msgs::MarkerArrayConstPtr(arr));
  }

  bool onClear(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    mapper_->clear();
    ++clears_;
    NODELET_INFO("elevation_mapping: map cleared");
    return true;
  }

  // ---------------------------------------------------------------- diagnostics

  /// Insertion health.
  void fusionStatus(diagnostic_updater::DiagnosticStatusWrapper& st) {
    const MapSize size = mapper_->size();
    std::lock_guard<std::mutex> lock(stats_mutex_);
    st.hardware_id = params_.cloud_topic;
    const double since = last_received_.isZero() ? -1.0 : (ros::WallTime::now() - last_received_).toSec();
    const bool stale = since < 0 || since > params_.stale_timeout;
    const bool new_drops = dropped_ > dropped_reported_, new_empty = empty_ > empty_reported_;
    const bool warn = stale || new_drops || new_empty || malformed_ > malformed_reported_;
    std::ostringstream msg;
    if (stale) msg << "no cloud for " << (since < 0 ? 0.0 : since) << " s; ";
    if (new_drops) msg << (dropped_ - dropped_reported_) << " clouds dropped (no TF); ";
    if (new_empty) msg << (empty_ - empty_reported_) << " clouds empty after filtering; ";
    if (!warn) msg << "fusing";
    st.summary(warn ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK, msg.str());
    dropped_reported_ = dropped_;
    empty_reported_ = empty_;
    malformed_reported_ = malformed_;
    addValues(st, {{"clouds_received", received_}, {"clouds_fused", fused_}, {"clouds_dropped", dropped_},
                   {"clouds_empty", empty_}, {"clouds_malformed", malformed_}, {"seconds_since_cloud", since},
                   {"points_in", points_in_}, {"points_out", points_out_}, {"points_self_filtered", points_self_},
                   {"self_filter_frames_missing", self_missing_}, {"clouds_waiting_for_self_filter_tf", waiting_self_},
                   {"unpack_ms_median", unpack_ms_.quantile(0.5)}, {"filter_ms_median", filter_ms_.quantile(0.5)},
                   {"filter_ms_p95", filter_ms_.quantile(0.95)}, {"insert_ms_median", insert_ms_.quantile(0.5)},
                   {"insert_ms_p95", insert_ms_.quantile(0.95)}, {"crop_ms_max", crop_ms_.max()},
                   {"fusion_ms_p95", total_ms_.quantile(0.95)}, {"tf_wait_ms_median", tf_wait_ms_.quantile(0.5)},
                   {"tf_wait_ms_max", tf_wait_ms_.max()}, {"map_nodes", size.tree_nodes}, {"map_bytes", size.bytes}});
  }

  /// Publication health.
  void mapStatus(diagnostic_updater::DiagnosticStatusWrapper& st) {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    st.hardware_id = "/elevation_map";
    const double since = last_update_.isZero() ? -1.0 : (ros::WallTime::now() - last_update_).toSec();
    if (since < 0 || since > params_.stale_timeout)
      st.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "no map update for %f s: re-publishing at the idle rate",
                  std::max(0.0, since));
    else
      st.summary(diagnostic_msgs::DiagnosticStatus::OK, "publishing at the camera rate");
    addValues(st, {{"maps_published", published_}, {"maps_idle", idle_published_}, {"seconds_since_update", since},
                   {"extract_ms_median", extract_ms_.quantile(0.5)}, {"extract_ms_p95", extract_ms_.quantile(0.95)},
                   {"publish_ms_p95", publish_ms_.quantile(0.95)}, {"latency_ms_median", latency_ms_.quantile(0.5)},
                   {"latency_ms_p95", latency_ms_.quantile(0.95)}, {"known_fraction", known_fraction_},
                   {"clears", clears_.load()}, {"crops", maintain_ms_.count()}, {"crop_ms_max", maintain_ms_.max()}});
  }

  ros_layer::PerceptionParams params_;
  std::unique_ptr<ElevationMapper> mapper_;
  std::vector<std::vector<std::string>> self_chains_;  ///< per leg: TF frames of the capsule chain
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::CallbackQueue cloud_queue_;
  message_filters::Subscriber<sensor_msgs::PointCloud2> sub_;
  std::unique_ptr<Filter> filter_;
  ros::CallbackQueueInterface* publish_queue_ = nullptr;
  std::atomic<bool> publish_pending_{false};
  ros::Publisher map_pub_, points_pub_, edges_pub_, markers_pub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::ServiceServer clear_srv_;
  ros::WallTimer idle_timer_, diag_timer_;

  // Cloud thread only.
  Cloud cloud_;
  std::vector<SelfCapsule> capsules_;
  bool self_complete_once_ = false;
  ros::Time first_cloud_;


  // Nodelet queue only.
  ros::WallTime last_update_, last_points_, last_markers_;

  std::mutex stats_mutex_;
  std::size_t received_ = 0, fused_ = 0, dropped_ = 0, empty_ = 0, malformed_ = 0;
  std::size_t dropped_reported_ = 0, empty_reported_ = 0, malformed_reported_ = 0;
  std::size_t points_in_ = 0, points_out_ = 0, points_self_ = 0, self_missing_ = 0;
  std::size_t waiting_self_ = 0, published_ = 0, idle_published_ = 0;
  std::atomic<unsigned> clears_{0};
  double known_fraction_ = 0.0;
  ros::WallTime last_received_;
  RollingStats unpack_ms_, filter_ms_, insert_ms_, crop_ms_, total_ms_, tf_wait_ms_;
  RollingStats extract_ms_, publish_ms_, latency_ms_, maintain_ms_;

  // Last: stopped first in the destructor, before the members its callbacks use.
  std::unique_ptr<ros::AsyncSpinner> cloud_spinner_;
};

}  // namespace hexapod_perception

PLUGINLIB_EXPORT_CLASS(hexapod_perception::ElevationMappingNodelet, nodelet::Nodelet)
