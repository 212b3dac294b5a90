/// CloudFusionNodelet: /camera/depth/points + TF -> shared TerrainMap (paper Section 3.2, "spliced
/// and filtered"). A tf2 MessageFilter holds each cloud until odom <- optical frame is known at its
/// stamp; clouds whose transform never arrives fall off its queue and are counted as dropped.
#include <mutex>
#include <sstream>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <message_filters/subscriber.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_listener.h>

#include "hexapod_perception/cloud_fusion.h"
#include "hexapod_perception/ros/map_registry.h"
#include "hexapod_perception/ros/diagnostics.h"
#include "hexapod_perception/ros/params.h"

namespace hexapod_perception {

namespace {
using ros_layer::keyValue;
const char* reasonName(tf2_ros::FilterFailureReason r) {
  switch (r) {
    case tf2_ros::filter_failure_reasons::OutTheBack: return "older than the TF buffer";
    case tf2_ros::filter_failure_reasons::EmptyFrameID: return "empty frame_id";
    default: return "transform never arrived (queue overflow)";
  }
}
}  // namespace

class CloudFusionNodelet : public nodelet::Nodelet {
 private:
  using Filter = tf2_ros::MessageFilter<sensor_msgs::PointCloud2>;

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      params_ = ros_layer::loadParams(pnh);
      shared_ = ros_layer::acquireSharedMap(params_.map_name, params_.map);
    } catch (const std::exception& e) {
      NODELET_FATAL("cloud_fusion: invalid parameters: %s", e.what());
      throw;
    }
    fusion_ = std::make_unique<CloudFusion>(params_.filter);
    tf_buffer_ = ros_layer::acquireTfBuffer(nh);  // shared with the other perception nodelet of this process
    sub_.subscribe(nh, params_.cloud_topic, 5);
    sub_.registerCallback(&CloudFusionNodelet::onReceived, this);
    filter_ = std::make_unique<Filter>(sub_, *tf_buffer_, params_.map_frame,
                                       static_cast<std::uint32_t>(params_.cloud_queue_size), nh);
    filter_->registerCallback(&CloudFusionNodelet::onCloud, this);
    filter_->registerFailureCallback(
        boost::bind(&CloudFusionNodelet::onDropped, this, boost::placeholders::_1, boost::placeholders::_2));
    update_pub_ = nh.advertise<std_msgs::Header>(params_.update_topic, 10);
    diag_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
    diag_timer_ = nh.createWallTimer(ros::WallDuration(1.0 / params_.diagnostics_rate),
                                     &CloudFusionNodelet::publishDiagnostics, this);
    NODELET_INFO("cloud_fusion: %s -> map '%s' in %s (mode %s, %.3f m, keep +-%.2f m)", params_.cloud_topic.c_str(),
                 params_.map_name.c_str(), params_.map_frame.c_str(), toString(params_.map.mode).c_str(),
                 params_.map.resolution, params_.map.keep_half_size);
  }

  void onReceived(const sensor_msgs::PointCloud2ConstPtr&) {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++received_;
    last_received_ = ros::WallTime::now();
  }

  void onDropped(const sensor_msgs::PointCloud2ConstPtr& msg, tf2_ros::FilterFailureReason reason) {
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++dropped_;
    }
    NODELET_WARN_THROTTLE(1.0, "cloud_fusion: dropped cloud stamped %.3f: no transform %s -> %s (%s); %zu dropped so far",
                          msg->header.stamp.toSec(), msg->header.frame_id.c_str(), params_.map_frame.c_str(),
                          reasonName(reason), dropped_);
  }

  /// Byte offsets of float32 x, y, z; false if the cloud lacks them.
  static bool xyzOffsets(const sensor_msgs::PointCloud2& msg, std::size_t off[3]) {
    const char* names[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      bool found = false;
      for (const auto& f : msg.fields)
        if (f.name == names[a] && f.datatype == sensor_msgs::PointField::FLOAT32) {
          off[a] = f.offset;
          found = true;
        }
      if (!found) return false;
    }
    return true;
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
      NODELET_WARN_THROTTLE(1.0, "cloud_fusion: dropped cloud: %s", e.what());
      return;
    }
    try {
      map_T_robot = tf2::transformToEigen(
          tf_buffer_->lookupTransform(params_.map_frame, params_.robot_frame, msg->header.stamp));
    } catch (const tf2::TransformException& e) {
      NODELET_WARN_THROTTLE(1.0, "cloud_fusion: no %s -> %s at the cloud stamp (%s); centring the map on the sensor",
                            params_.robot_frame.c_str(), params_.map_frame.c_str(), e.what());
      map_T_robot = map_T_sensor;
    }
    std::size_t off[3] = {0, 4, 8};
    const std::size_t n = static_cast<std::size_t>(msg->width) * msg->height;
    if (n > 0 && (!xyzOffsets(*msg, off) || msg->data.size() < n * msg->point_step)) {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++malformed_;
      NODELET_WARN_THROTTLE(1.0, "cloud_fusion: cloud in %s lacks float32 x/y/z or is truncated; ignored",
                            msg->header.frame_id.c_str());
      return;
    }
    if (n > 0) unpackXYZ(msg->data.data(), n, msg->point_step, off[0], off[1], off[2], cloud_);
    else cloud_.clear();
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
    const Eigen::Vector3d robot = map_T_robot.translation();
    const Eigen::Vector3d heading = map_T_robot.linear().col(0);
    FusionStats fs;
    {
      std::unique_lock<std::shared_mutex> lock(shared_->mutex);
      fs = fusion_->process(cloud_, map_T_sensor.cast<float>(), robot.cast<float>(), shared_->map);
      shared_->stamp = msg->header.stamp;
      shared_->robot = robot;
      shared_->yaw = std::atan2(heading.y(), heading.x());
      shared_->has_data = true;
    }
    std_msgs::HeaderPtr update(new std_msgs::Header);
    update->stamp = msg->header.stamp;
    update->frame_id = params_.map_frame;
    update_pub_.publish(std_msgs::HeaderConstPtr(update));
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
      NODELET_WARN_THROTTLE(5.0, "cloud_fusion: cloud waited %.0f ms for %s -> %s", tf_wait * 1e3,
                            msg->header.frame_id.c_str(), params_.map_frame.c_str());
  }

  /// Leg capsules in the map frame at `stamp` (the latest TF if the stamp is not yet available, e.g.
  /// robot_state_publisher lagging the camera by a tick); legs without TF are skipped (counted).
  /// Returns false if a leg's TF is missing (and no complete set was ever seen).
  bool updateSelfFilter(const ros::Time& stamp) {
    if (!params_.self_filter) return true;
    capsules_.clear();
    std::size_t missing = 0;
    for (const std::string& leg : params_.self_filter_legs) {
      Eigen::Vector3f prev;
      for (std::size_t k = 0; k < params_.self_filter_chain.size(); ++k) {
        const std::string frame = leg + params_.self_filter_chain[k];
        Eigen::Vector3f p;
        try {
          const ros::Time t = tf_buffer_->canTransform(params_.map_frame, frame, stamp) ? stamp : ros::Time(0);
          p = tf2::transformToEigen(tf_buffer_->lookupTransform(params_.map_frame, frame, t)).translation().cast<float>();
        } catch (const tf2::TransformException& e) {
          ++missing;
          NODELET_WARN_ONCE("cloud_fusion: self-filter without %s (%s); that leg is not filtered", frame.c_str(),
                            e.what());
          break;
        }
        if (k > 0) capsules_.push_back({prev, p, static_cast<float>(params_.self_filter_radius)});
        prev = p;
      }
    }
    fusion_->setSelfCapsules(capsules_);
    if (missing == 0) self_complete_once_ = true;
    std::lock_guard<std::mutex> lock(stats_mutex_);
    self_missing_ = missing;
    return missing == 0 || self_complete_once_;
  }

  void publishDiagnostics(const ros::WallTimerEvent&) {
    diagnostic_msgs::DiagnosticArrayPtr arr(new diagnostic_msgs::DiagnosticArray);
    arr->header.stamp = ros::Time::now();
    diagnostic_msgs::DiagnosticStatus st;
    st.name = "hexapod_perception: cloud_fusion";
    st.hardware_id = params_.cloud_topic;
    std::size_t tree_nodes = 0, mem = 0;
    {
      std::shared_lock<std::shared_mutex> lock(shared_->mutex);
      tree_nodes = shared_->map.tree().size();
      mem = shared_->map.memoryBytes();
    }
    std::lock_guard<std::mutex> lock(stats_mutex_);
    const double since = last_received_.isZero() ? -1.0 : (ros::WallTime::now() - last_received_).toSec();
    const bool stale = since < 0 || since > params_.stale_timeout;
    const bool new_drops = dropped_ > dropped_reported_, new_empty = empty_ > empty_reported_;
    st.level = (stale || new_drops || new_empty || malformed_ > malformed_reported_) ? diagnostic_msgs::DiagnosticStatus::WARN
                                                                                   : diagnostic_msgs::DiagnosticStatus::OK;
    std::ostringstream msg;
    if (stale) msg << "no cloud for " << (since < 0 ? 0.0 : since) << " s; ";
    if (new_drops) msg << (dropped_ - dropped_reported_) << " clouds dropped (no TF); ";
    if (new_empty) msg << (empty_ - empty_reported_) << " clouds empty after filtering; ";
    if (st.level == diagnostic_msgs::DiagnosticStatus::OK) msg << "fusing";
    st.message = msg.str();
    dropped_reported_ = dropped_;
    empty_reported_ = empty_;
    malformed_reported_ = malformed_;
    st.values = {keyValue("clouds_received", received_), keyValue("clouds_fused", fused_), keyValue("clouds_dropped", dropped_),
                 keyValue("clouds_empty", empty_), keyValue("clouds_malformed", malformed_),
                 keyValue("seconds_since_cloud", since), keyValue("points_in", points_in_), keyValue("points_out", points_out_),
                 keyValue("points_self_filtered", points_self_), keyValue("self_filter_frames_missing", self_missing_),
                 keyValue("clouds_waiting_for_self_filter_tf", waiting_self_),
                 keyValue("unpack_ms_median", unpack_ms_.quantile(0.5)), keyValue("filter_ms_median", filter_ms_.quantile(0.5)),
                 keyValue("filter_ms_p95", filter_ms_.quantile(0.95)), keyValue("insert_ms_median", insert_ms_.quantile(0.5)),
                 keyValue("insert_ms_p95", insert_ms_.quantile(0.95)), keyValue("crop_ms_max", crop_ms_.max()),
                 keyValue("fusion_ms_p95", total_ms_.quantile(0.95)), keyValue("tf_wait_ms_median", tf_wait_ms_.quantile(0.5)),
                 keyValue("tf_wait_ms_max", tf_wait_ms_.max()), keyValue("map_nodes", static_cast<double>(tree_nodes)),
                 keyValue("map_bytes", static_cast<double>(mem))};
    arr->status.push_back(st);
    diag_pub_.publish(diagnostic_msgs::DiagnosticArrayConstPtr(arr));
  }

  ros_layer::PerceptionParams params_;
  std::shared_ptr<ros_layer::SharedMap> shared_;
  std::unique_ptr<CloudFusion> fusion_;
  Cloud cloud_;
  std::shared_ptr<tf2_ros::Buffer> tf_buffer_;
  message_filters::Subscriber<sensor_msgs::PointCloud2> sub_;
  std::unique_ptr<Filter> filter_;
  ros::Publisher update_pub_, diag_pub_;
  ros::WallTimer diag_timer_;

  std::mutex stats_mutex_;
  std::size_t received_ = 0, fused_ = 0, dropped_ = 0, empty_ = 0, malformed_ = 0;
  std::size_t dropped_reported_ = 0, empty_reported_ = 0, malformed_reported_ = 0;
  std::size_t points_in_ = 0, points_out_ = 0, points_self_ = 0, self_missing_ = 0;
  std::vector<SelfCapsule> capsules_;
  bool self_complete_once_ = false;
  ros::Time first_cloud_;
  std::size_t waiting_self_ = 0;
  ros::WallTime last_received_;
  RollingStats unpack_ms_, filter_ms_, insert_ms_, crop_ms_, total_ms_, tf_wait_ms_;
};

}  // namespace hexapod_perception

PLUGINLIB_EXPORT_CLASS(hexapod_perception::CloudFusionNodelet, nodelet::Nodelet)
