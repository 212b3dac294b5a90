/// Fault rostest: the nodelets (launch/perception.launch) fed by this test with synthetic clouds
/// (test/support/synthetic_depth_camera.h) and TF, through: normal operation, all-NaN clouds, empty
/// clouds, clouds in an unknown frame, TF arriving 100 ms late, the camera stopping for 2 s. The
/// nodelets must keep running, report each fault on /diagnostics, and the map must recover.
#include <hexapod_description/ros/rostest_main.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <map>
#include <mutex>
#include <thread>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <hexapod_msgs/ElevationMap.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "support/synthetic_depth_camera.h"

using namespace hexapod_perception;

namespace {

/// kZeroStep: width points claimed, point_step 0 and no data (a layout that once crashed the whole manager).
enum class CloudMode { kNormal, kAllNan, kEmpty, kUnknownFrame, kStopped, kZeroStep };

class Harness {
 public:
  Harness() {
    scene_.boxes.push_back({Eigen::Vector3d(0.5, -0.1, 0.0), Eigen::Vector3d(0.7, 0.1, 0.12)});
    cam_.width = 96;
    cam_.height = 72;
    base_T_opt_ = test::robotCameraPose(Eigen::Vector3d::Zero(), 0.0);
    const Eigen::Isometry3d world_T_opt = test::robotCameraPose(kBase, 0.0);
    floor_cloud_ = test::render(scene_, cam_, world_T_opt);
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("/camera/depth/points", 5);
    map_sub_ = nh_.subscribe("/elevation_map", 50, &Harness::onMap, this);
    diag_sub_ = nh_.subscribe("/diagnostics", 50, &Harness::onDiag, this);
    geometry_msgs::TransformStamped s = tf2::eigenToTransform(base_T_opt_);
    s.header.stamp = ros::Time::now();
    s.header.frame_id = "base_link";
    s.child_frame_id = "camera_depth_optical_frame";
    static_tf_.sendTransform(s);
    tf_thread_ = std::thread([this] { tfLoop(); });
    cloud_thread_ = std::thread([this] { cloudLoop(); });
  }
  ~Harness() {
    running_ = false;
    tf_thread_.join();
    cloud_thread_.join();
  }

  std::atomic<CloudMode> mode{CloudMode::kNormal};
  std::atomic<double> tf_delay{0.0};

  struct Snapshot {
    std::size_t maps = 0;
    hexapod_msgs::ElevationMapConstPtr last;
    std::map<std::string, double> fusion, elevation;
    std::map<std::string, int> fusion_level_count;
    std::string fusion_message;
  };
  Snapshot snapshot() {
    std::lock_guard<std::mutex> l(mutex_);
    return snap_;
  }
  void waitWall(double s) { ros::WallDuration(s).sleep(); }
  /// Sends `fault` clouds for `seconds`, then normal ones for `recover` seconds; the snapshot after that.
  Snapshot faultThenRecover(CloudMode fault, double seconds, double recover = 1.5) {
    mode = fault;
    waitWall(seconds);
    mode = CloudMode::kNormal;
    waitWall(recover);
    return snapshot();
  }

  static const Eigen::Vector3d kBase;

 private:
  void tfLoop() {
    tf2_ros::TransformBroadcaster br;
    ros::WallRate rate(100.0);
    while (running_ && ros::ok()) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = kBase;
      geometry_msgs::TransformStamped t = tf2::eigenToTransform(T);
      t.header.stamp = ros::Time::now() - ros::Duration(tf_delay.load());
      t.header.frame_id = "odom";
      t.child_frame_id = "base_link";
      br.sendTransform(t);
      rate.sleep();
    }
  }
  void cloudLoop() {
    ros::WallRate rate(30.0);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    while (running_ && ros::ok()) {
      const CloudMode m = mode.load();
      if (m != CloudMode::kStopped) {
        sensor_msgs::PointCloud2Ptr msg(new sensor_msgs::PointCloud2);
        msg->header.stamp = ros::Time::now();
        msg->header.frame_id = m == CloudMode::kUnknownFrame ? "ghost_frame" : "camera_depth_optical_frame";
        msg->fields.resize(3);
        const char* names[3] = {"x", "y", "z"};
        for (int a = 0; a < 3; ++a) {
          msg->fields[a].name = names[a];
          msg->fields[a].offset = 4 * a;
          msg->fields[a].datatype = sensor_msgs::PointField::FLOAT32;
          msg->fields[a].count = 1;
        }
        msg->point_step = 16;
        msg->is_dense = false;
        if (m == CloudMode::kEmpty) {
          msg->width = 0;
          msg->height = 0;
        } else {
          msg->width = floor_cloud_.width;
          msg->height = floor_cloud_.height;
          msg->data.resize(floor_cloud_.size() * 16);
          for (std::size_t i = 0; i < floor_cloud_.size(); ++i) {
            float xyz[4] = {floor_cloud_[i].x, floor_cloud_[i].y, floor_cloud_[i].z, 0.f};
            if (m == CloudMode::kAllNan) xyz[0] = xyz[1] = xyz[2] = nan;
            std::memcpy(&msg->data[i * 16], xyz, sizeof(xyz));
          }
        }
        if (m == CloudMode::kZeroStep) {
          msg->point_step = 0;
          msg->data.clear();
        }
        msg->row_step = msg->width * msg->point_step;
        cloud_pub_.publish(sensor_msgs::PointCloud2ConstPtr(msg));
      }
      rate.sleep();
    }
  }
  void onMap(const hexapod_msgs::ElevationMapConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    ++snap_.maps;
    snap_.last = m;
  }
  void onDiag(const diagnostic_msgs::DiagnosticArrayConstPtr& a) {
    std::lock_guard<std::mutex> l(mutex_);
    for (const auto& st : a->status) {
      std::map<std::string, double>* target = nullptr;
      if (st.name == "hexapod_perception: cloud_fusion") {
        target = &snap_.fusion;
        ++snap_.fusion_level_count[std::to_string(static_cast<int>(st.level))];
        snap_.fusion_message = st.message;
      } else if (st.name == "hexapod_perception: elevation_map") {
        target = &snap_.elevation;
      }
      if (target == nullptr) continue;
      for (const auto& kv : st.values) (*target)[kv.key] = std::atof(kv.value.c_str());
    }
  }

  ros::NodeHandle nh_;
  ros::Publisher cloud_pub_;
  ros::Subscriber map_sub_, diag_sub_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  test::Scene scene_;
  test::CameraModel cam_;
  Eigen::Isometry3d base_T_opt_;
  Cloud floor_cloud_;
  std::atomic<bool> running_{true};
  std::thread tf_thread_, cloud_thread_;
  std::mutex mutex_;
  Snapshot snap_;
};
const Eigen::Vector3d Harness::kBase(0.0, 0.0, 0.25);

/// Box top and floor heights read back from a map message.
void expectMapMatchesScene(const hexapod_msgs::ElevationMap& m) {
  ASSERT_EQ(m.rows, 100u);
  ASSERT_EQ(m.cols, 50u);
  auto at = [&](double x, double y) {
    const int i = static_cast<int>(std::floor((x - m.origin.x) / m.resolution));
    const int j = static_cast<int>(std::floor((y - m.origin.y) / m.resolution));
    return m.elevation[static_cast<std::size_t>(i) * m.cols + j];
  };
  EXPECT_NEAR(at(0.6, 0.0), 0.12, 0.005);
  EXPECT_NEAR(at(0.4, 0.0), 0.0, 0.005);
  EXPECT_NEAR(at(0.6, 0.25), 0.0, 0.005);
}

}  // namespace

TEST(PerceptionFaults, KeepRunningReportAndRecover) {
  Harness h;
  // Wait for the nodelets: maps flowing.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
  while (h.snapshot().maps < 10 && ros::WallTime::now() < deadline) h.waitWall(0.1);
  ASSERT_GE(h.snapshot().maps, 10u) << "no /elevation_map from the nodelets";
  h.waitWall(1.5);
  Harness::Snapshot s0 = h.snapshot();
  ASSERT_TRUE(s0.last);
  expectMapMatchesScene(*s0.last);
  ASSERT_GE(s0.fusion.count("clouds_fused"), 1u) << "no cloud_fusion diagnostics";

  // All-NaN clouds: fused as empty, reported, maps keep coming.
  h.mode = CloudMode::kAllNan;
  h.waitWall(1.0);
  h.mode = CloudMode::kEmpty;  // then empty clouds
  h.waitWall(1.0);
  h.mode = CloudMode::kNormal;
  h.waitWall(1.5);
  Harness::Snapshot s1 = h.snapshot();
  EXPECT_GE(s1.fusion["clouds_empty"] - s0.fusion["clouds_empty"], 40.0);
  EXPECT_GE(s1.maps - s0.maps, 80u);  // ~30 Hz throughout, empty clouds included
  expectMapMatchesScene(*s1.last);

  // Clouds whose header claims points the buffer does not hold: dropped whole, counted, WARNed; the
  // nodelet (and its manager) stay up and the map recovers at the camera rate.
  Harness::Snapshot s1a = h.snapshot();
  Harness::Snapshot s1b = h.faultThenRecover(CloudMode::kZeroStep, 1.0);
  EXPECT_GE(s1b.fusion["clouds_malformed"] - s1a.fusion["clouds_malformed"], 20.0);
  EXPECT_GE(s1b.maps - s1a.maps, 30u);
  expectMapMatchesScene(*s1b.last);
  EXPECT_LT((ros::Time::now() - s1b.last->header.stamp).toSec(), 0.5);

  // Unknown frame: held by the tf2 filter, then dropped and counted.
  Harness::Snapshot s2 = h.faultThenRecover(CloudMode::kUnknownFrame, 1.5);
  EXPECT_GE(s2.fusion["clouds_dropped"] - s1.fusion["clouds_dropped"], 20.0);
  EXPECT_GE(s2.fusion_level_count["1"], 1) << "no WARN reported";
  expectMapMatchesScene(*s2.last);
  EXPECT_LT((ros::Time::now() - s2.last->header.stamp).toSec(), 0.5);

  // TF 100 ms late: every cloud waits for its transform and is fused, none dropped.
  h.tf_delay = 0.1;
  // Clouds now wait ~3 deep in the tf2 queue, which pushes out the last ghost_frame clouds still
  // held from the previous phase (counted as drops); diagnostics lag up to 1 s: settle first.
  h.waitWall(2.0);
  Harness::Snapshot s3a = h.snapshot();
  h.waitWall(2.0);
  Harness::Snapshot s3 = h.snapshot();
  EXPECT_EQ(s3.fusion["clouds_dropped"], s3a.fusion["clouds_dropped"]);
  EXPECT_GE(s3.fusion["clouds_fused"] - s3a.fusion["clouds_fused"], 45.0);
  EXPECT_GE(s3.fusion["tf_wait_ms_max"], 80.0);  // the clouds did wait for their TF
  expectMapMatchesScene(*s3.last);
  h.tf_delay = 0.0;
  h.waitWall(0.5);

  // Camera stops for 2 s: the map is still re-published (idle rate), stale camera reported.
  Harness::Snapshot s4a = h.snapshot();
  h.mode = CloudMode::kStopped;
  h.waitWall(2.0);
  Harness::Snapshot s4 = h.snapshot();
  EXPECT_GE(s4.maps - s4a.maps, 2u);
  EXPECT_GE(s4.elevation["maps_idle"] - s4a.elevation["maps_idle"], 2.0);
  EXPECT_GE(s4.fusion["seconds_since_cloud"], 0.5);
  EXPECT_NE(s4.fusion_message.find("no cloud"), std::string::npos) << s4.fusion_message;
  expectMapMatchesScene(*s4.last);
  // ... and recovers at the camera rate.
  h.mode = CloudMode::kNormal;
  h.waitWall(1.5);
  Harness::Snapshot s5 = h.snapshot();
  EXPECT_GE(s5.maps - s4.maps, 30u);
  EXPECT_LT((ros::Time::now() - s5.last->header.stamp).toSec(), 0.3);
  expectMapMatchesScene(*s5.last);
  EXPECT_LT(s5.fusion["seconds_since_cloud"], 0.5);
}

int main(int argc, char** argv) { return hexapod_description::runRostest(argc, argv, "perception_faults_rostest", 2); }
