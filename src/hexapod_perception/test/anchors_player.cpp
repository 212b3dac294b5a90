/// hexapod_perception_anchors: plays one recorded walk to one elevation-mapping pipeline over ROS and
/// measures it (make bench-anchors, src/launch_configs/scripts/bench_anchors.sh, docs/perception.md).
///
/// Recording: the simulator's robot (hexapod_sim, stance pose) moved along +x over strips.yaml at
/// --speed (0.15 m/s), its head camera (hexapod_sim::DepthCamera, Embree, the robot's legs in view)
/// rendered at 30 Hz at --width x --height (160 x 120: 19k points, 320 x 240: 76k). All clouds are
/// rendered and packed (PointCloud2, float32 x y z, 16-byte points) before the play starts.
///
/// Play (wall clock, 30 Hz): per cloud k, first odom -> base_link on /tf and the pose on
/// /ground_truth/pose (PoseWithCovarianceStamped, for elevation_mapping) stamped --tf-ahead (50 ms)
/// after the cloud, then the cloud on /camera/depth/points. The legs and the camera are on
/// /tf_static (base_link -> every URDF link, the stance pose). Maps arriving on /elevation_map
/// (ours, hexapod_msgs/ElevationMap) or /elevation_mapping/elevation_map_raw (grid_map_msgs/GridMap,
/// read without grid_map through topic_tools::ShapeShifter) are matched to their cloud by stamp:
/// latency = map arrival - cloud publication (the pipeline's whole per-cloud path, both ROS hops).
/// Accuracy: 30 maps spread over the walk against hexapod_sim::exportHeightGrid of the terrain,
/// cells known in the map and more than 2 cells from a height step of the truth.
///
/// Prints one line: RUN pipeline=... clouds=... maps=... dropped=... median_ms=... p95_ms=...
/// rmse_mm=... off2cm_pct=... cpu_pct=... (cpu of --pid over the play, % of one core).
#include <ros/package.h>
#include <ros/ros.h>
#include <ros/serialization.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_msgs/Float32MultiArray.h>
#include <std_msgs/Header.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>
#include <topic_tools/shape_shifter.h>
#include <urdf_model/model.h>

#include <hexapod_description/robot_description.h>
#include <hexapod_description/statistics.h>
#include <hexapod_msgs/ElevationMap.h>
#include <hexapod_sim/depth_camera.h>
#include <hexapod_sim/simulator.h>
#include <hexapod_sim/terrain.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

struct Options {
  std::string pipeline = "ours";  ///< ours | em
  int width = 160, height = 120;
  int clouds = 600;
  double speed = 0.15;     ///< [m/s]
  double tf_ahead = 0.05;  ///< [s]
  int pid = 0;             ///< pipeline process, for its CPU time
  std::string terrain;     ///< terrain YAML (default: hexapod_sim's strips.yaml)
};

/// A map as read back: a grid of cell centres and heights in odom.
struct MapSample {
  std::vector<double> x, y, h;
};

double procCpuSeconds(int pid) {
  if (pid <= 0) return 0.0;
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::size_t close = s.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::istringstream in(s.substr(close + 2));
  std::string tok;
  double ut = 0, st = 0;
  for (int field = 3; in >> tok; ++field) {
    if (field == 14) ut = std::stod(tok);
    if (field == 15) {
      st = std::stod(tok);
      break;
    }
  }
  return (ut + st) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

/// The "elevation" layer of a serialized grid_map_msgs/GridMap as cell centres (grid_map's layout:
/// column-major data, index (0, 0) at the +x +y corner, circular buffer from the start indices).
bool decodeGridMap(const topic_tools::ShapeShifter& msg, ros::Time& stamp, MapSample& out) {
  std::vector<std::uint8_t> buf(msg.size());
  ros::serialization::OStream os(buf.data(), static_cast<std::uint32_t>(buf.size()));
  msg.write(os);
  ros::serialization::IStream in(buf.data(), static_cast<std::uint32_t>(buf.size()));
  std_msgs::Header header;
  double resolution, length_x, length_y;
  geometry_msgs::Pose pose;
  std::vector<std::string> layers, basic;
  std::vector<std_msgs::Float32MultiArray> data;
  std::uint16_t outer = 0, inner = 0;
  ros::serialization::deserialize(in, header);
  ros::serialization::deserialize(in, resolution);
  ros::serialization::deserialize(in, length_x);
  ros::serialization::deserialize(in, length_y);
  ros::serialization::deserialize(in, pose);
  ros::serialization::deserialize(in, layers);
  ros::serialization::deserialize(in, basic);
  ros::serialization::deserialize(in, data);
  ros::serialization::deserialize(in, outer);
  ros::serialization::deserialize(in, inner);
  stamp = header.stamp;
  const auto it = std::find(layers.begin(), layers.end(), "elevation");
  if (it == layers.end() || data.size() != layers.size()) return false;
  const std_msgs::Float32MultiArray& a = data[static_cast<std::size_t>(it - layers.begin())];
  if (a.layout.dim.size() != 2) return false;
  const int cols = static_cast<int>(a.layout.dim[0].size), rows = static_cast<int>(a.layout.dim[1].size);
  if (static_cast<std::size_t>(rows) * cols != a.data.size()) return false;
  for (int c = 0; c < cols; ++c)
    for (int r = 0; r < rows; ++r) {
      const float v = a.data[static_cast<std::size_t>(c) * rows + r];
      if (!std::isfinite(v)) continue;
      const int ur = ((r - outer) % rows + rows) % rows, uc = ((c - inner) % cols + cols) % cols;
      out.x.push_back(pose.position.x + 0.5 * length_x - (ur + 0.5) * resolution);
      out.y.push_back(pose.position.y + 0.5 * length_y - (uc + 0.5) * resolution);
      out.h.push_back(v);
    }
  return true;
}

MapSample fromOurs(const hexapod_msgs::ElevationMap& m) {
  MapSample s;
  for (std::uint32_t i = 0; i < m.rows; ++i)
    for (std::uint32_t j = 0; j < m.cols; ++j) {
      const float v = m.elevation[static_cast<std::size_t>(i) * m.cols + j];
      if (!std::isfinite(v)) continue;
      s.x.push_back(m.origin.x + (i + 0.5) * m.resolution);
      s.y.push_back(m.origin.y + (j + 0.5) * m.resolution);
      s.h.push_back(v);
    }
  return s;
}

struct Truth {
  hexapod_description::GridLayer grid;
  std::vector<std::uint8_t> near_edge;
  double x0, y0, res;
  int rows, cols;
  /// Cell of (x, y), -1 outside.
  long cell(double x, double y) const {
    const long i = static_cast<long>(std::floor((x - x0) / res)), j = static_cast<long>(std::floor((y - y0) / res));
    if (i < 0 || j < 0 || i >= rows || j >= cols) return -1;
    return i * cols + j;
  }
};

Truth makeTruth(const hexapod_sim::Terrain& terrain, double x_min, double x_max, double y_min, double y_max) {
  Truth t;
  t.res = 0.02;
  t.x0 = x_min;
  t.y0 = y_min;
  t.grid = hexapod_sim::exportHeightGrid(terrain, t.res, x_min, x_max, y_min, y_max);
  t.rows = t.grid.rows();
  t.cols = t.grid.cols();
  t.near_edge.assign(static_cast<std::size_t>(t.rows) * t.cols, 0);
  const int r = 2;  // cells
  for (int i = 0; i < t.rows; ++i)
    for (int j = 0; j < t.cols; ++j) {
      const float h = t.grid.at(i, j);
      bool edge = !std::isfinite(h);
      for (int a = -r; a <= r && !edge; ++a)
        for (int b = -r; b <= r && !edge; ++b) {
          const int ii = i + a, jj = j + b;
          if (ii < 0 || jj < 0 || ii >= t.rows || jj >= t.cols) continue;
          const float n = t.grid.at(ii, jj);
          edge = !std::isfinite(n) || std::abs(n - h) > 0.005f;
        }
      t.near_edge[static_cast<std::size_t>(i) * t.cols + j] = edge ? 1 : 0;
    }
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "anchors_player", ros::init_options::AnonymousName);
  Options o;
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string k = argv[a], v = argv[a + 1];
    if (k == "--pipeline") o.pipeline = v;
    else if (k == "--width") o.width = std::stoi(v);
    else if (k == "--height") o.height = std::stoi(v);
    else if (k == "--clouds") o.clouds = std::stoi(v);
    else if (k == "--speed") o.speed = std::stod(v);
    else if (k == "--tf-ahead") o.tf_ahead = std::stod(v);
    else if (k == "--pid") o.pid = std::stoi(v);
    else if (k == "--terrain") o.terrain = v;
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  if (o.pipeline != "ours" && o.pipeline != "em") {
    std::fprintf(stderr, "--pipeline ours|em\n");
    return 2;
  }
  const std::string desc_dir = ros::package::getPath("hexapod_description");
  const std::string sim_dir = ros::package::getPath("hexapod_sim");
  if (o.terrain.empty()) o.terrain = sim_dir + "/config/terrains/strips.yaml";

  // ---- Recording.
  const auto desc = hexapod_description::loadRobotDescription(desc_dir + "/urdf/hexapod.urdf", desc_dir + "/config/robot.yaml");
  const hexapod_sim::Terrain terrain = hexapod_sim::loadTerrainFile(o.terrain);
  hexapod_sim::SimConfig sc;
  sc.spawn_q = hexapod_description::stanceJointPositions(desc, 0.24, 0.23);
  hexapod_sim::Simulator sim(desc, terrain, sc);
  const Eigen::Isometry3d start = sim.spawnPose();
  hexapod_sim::CameraConfig cc;
  cc.width = o.width;
  cc.height = o.height;
  // The simulator's camera as shipped (hexapod_sim/config/sim.yaml): sigma(z) = 1 mm + 2 mm z^2, 1 % dropouts.
  cc.noise_sigma0 = 0.001;
  cc.noise_sigma_quadratic = 0.002;
  cc.dropout_probability = 0.01;
  cc.optical_frame = desc.camera_optical_frame.empty() ? cc.optical_frame : desc.camera_optical_frame;
  hexapod_sim::DepthCamera camera(cc);
  auto basePose = [&](double t) {
    Eigen::Isometry3d p = start;
    p.translation().x() += o.speed * t;
    return p;
  };
  // Links relative to base_link (the stance pose: constant while the base is moved).
  sim.resetRobot(start, sc.spawn_q);
  tf2_msgs::TFMessage statics;
  for (const auto& kv : desc.model->links_) {
    if (kv.first == desc.base_link) continue;
    Eigen::Isometry3d T;
    try {
      T = start.inverse() * sim.linkPose(kv.first);
    } catch (const std::exception&) {
      continue;
    }
    geometry_msgs::TransformStamped ts = tf2::eigenToTransform(T);
    ts.header.frame_id = desc.base_link;
    ts.child_frame_id = kv.first;
    statics.transforms.push_back(ts);
  }
  std::vector<sensor_msgs::PointCloud2> clouds(static_cast<std::size_t>(o.clouds));
  std::size_t points = 0;
  for (int k = 0; k < o.clouds; ++k) {
    sim.resetRobot(basePose(k / 30.0), sc.spawn_q);
    const hexapod_sim::DepthFrame f = camera.render(sim);
    sensor_msgs::PointCloud2& m = clouds[static_cast<std::size_t>(k)];
    m.header.frame_id = cc.optical_frame;
    sensor_msgs::PointCloud2Modifier mod(m);
    mod.setPointCloud2FieldsByString(1, "xyz");
    mod.resize(f.points.size());
    sensor_msgs::PointCloud2Iterator<float> x(m, "x"), y(m, "y"), z(m, "z");
    for (const Eigen::Vector3f& p : f.points) {
      *x = p.x(); *y = p.y(); *z = p.z();
      ++x; ++y; ++z;
    }
    points += f.points.size();
  }
  const double x_end = basePose(o.clouds / 30.0).translation().x();
  const Truth truth = makeTruth(terrain, start.translation().x() - 1.0, x_end + 3.0, -1.5, 1.5);

  // ---- Play.
  ros::NodeHandle nh;
  ros::Publisher cloud_pub = nh.advertise<sensor_msgs::PointCloud2>("/camera/depth/points", 2);
  ros::Publisher tf_pub = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
  ros::Publisher static_pub = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);
  ros::Publisher pose_pub = nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("/ground_truth/pose", 100);
  std::mutex mutex;
  std::map<std::uint64_t, double> published_ms;  // cloud stamp [ns] -> publication [ms, steady]
  std::map<std::uint64_t, double> latency_ms;
  std::map<std::uint64_t, MapSample> samples;
  std::uint64_t sample_every_ns = 0;
  std::uint64_t next_sample_ns = 0;
  const auto t_origin = Clock::now();
  auto nowMs = [&] { return std::chrono::duration<double, std::milli>(Clock::now() - t_origin).count(); };
  auto onMap = [&](const ros::Time& stamp, const std::function<MapSample()>& read) {
    const double t = nowMs();
    std::lock_guard<std::mutex> lock(mutex);
    // Match by stamp (elevation_mapping stores it in microseconds): the nearest within 1 ms.
    const std::uint64_t ns = stamp.toNSec();
    auto it = published_ms.lower_bound(ns > 1000000 ? ns - 1000000 : 0);
    if (it == published_ms.end() || it->first > ns + 1000000) return;
    if (latency_ms.count(it->first)) return;
    latency_ms[it->first] = t - it->second;
    if (sample_every_ns > 0 && it->first >= next_sample_ns) {
      samples[it->first] = read();
      next_sample_ns = it->first + sample_every_ns;
    }
  };
  ros::Subscriber sub;
  if (o.pipeline == "ours") {
    sub = nh.subscribe<hexapod_msgs::ElevationMap>("/elevation_map", 50, [&](const hexapod_msgs::ElevationMapConstPtr& m) {
      onMap(m->header.stamp, [&] { return fromOurs(*m); });
    });
  } else {
    sub = nh.subscribe<topic_tools::ShapeShifter>("/elevation_mapping/elevation_map_raw", 50,
                                                  [&](const topic_tools::ShapeShifter::ConstPtr& m) {
                                                    ros::Time stamp;
                                                    MapSample s;
                                                    if (!decodeGridMap(*m, stamp, s)) return;
                                                    onMap(stamp, [&] { return s; });
                                                  });
  }
  ros::AsyncSpinner spinner(1);
  spinner.start();
  for (auto& ts : statics.transforms) ts.header.stamp = ros::Time::now();
  static_pub.publish(statics);

  auto publishState = [&](const ros::Time& stamp, double t) {
    const Eigen::Isometry3d base = basePose(t);
    geometry_msgs::TransformStamped ts = tf2::eigenToTransform(base);
    ts.header.stamp = stamp;
    ts.header.frame_id = "odom";
    ts.child_frame_id = desc.base_link;
    tf2_msgs::TFMessage tfm;
    tfm.transforms.push_back(ts);
    tf_pub.publish(tfm);
    geometry_msgs::PoseWithCovarianceStamped pose;
    pose.header = ts.header;
    pose.pose.pose = tf2::toMsg(base);
    pose_pub.publish(pose);
  };
  // Wait for the pipeline (it subscribes to the clouds and publishes maps), then 2 s of TF only
  // (elevation_mapping sleeps 1 s to fill its TF cache; our self-filter waits for the legs' TF).
  const auto wait_end = Clock::now() + std::chrono::seconds(60);
  while (ros::ok() && Clock::now() < wait_end && (cloud_pub.getNumSubscribers() == 0 || sub.getNumPublishers() == 0))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (cloud_pub.getNumSubscribers() == 0 || sub.getNumPublishers() == 0) {
    std::fprintf(stderr, "anchors_player: the %s pipeline did not connect within 60 s\n", o.pipeline.c_str());
    return 1;
  }
  const ros::Time t0 = ros::Time::now() + ros::Duration(2.0);
  for (int k = -60; k < 0; ++k) {
    publishState(t0 + ros::Duration(k / 30.0 + o.tf_ahead), 0.0);
    std::this_thread::sleep_for(std::chrono::microseconds(33333));
  }
  sample_every_ns = static_cast<std::uint64_t>(o.clouds / 30.0 / 30.0 * 1e9);
  next_sample_ns = t0.toNSec() + static_cast<std::uint64_t>(1e9);  // the first second fills the window
  const double cpu0 = procCpuSeconds(o.pid);
  const auto play0 = Clock::now();
  for (int k = 0; k < o.clouds && ros::ok(); ++k) {
    std::this_thread::sleep_until(play0 + std::chrono::microseconds(static_cast<long>(k * 1e6 / 30.0)));
    const double t = k / 30.0;
    const ros::Time stamp = t0 + ros::Duration(t);
    publishState(stamp + ros::Duration(o.tf_ahead), t + o.tf_ahead);
    sensor_msgs::PointCloud2& m = clouds[static_cast<std::size_t>(k)];
    m.header.stamp = stamp;
    {
      std::lock_guard<std::mutex> lock(mutex);
      published_ms[stamp.toNSec()] = nowMs();
    }
    cloud_pub.publish(m);
  }
  const double play_s = std::chrono::duration<double>(Clock::now() - play0).count();
  const double cpu = procCpuSeconds(o.pid) - cpu0;
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));  // the last maps
  spinner.stop();

  std::lock_guard<std::mutex> lock(mutex);
  {
    // Which clouds got no map, and the slowest ones (stderr, for the log).
    std::fprintf(stderr, "anchors_player %s: no map for clouds:", o.pipeline.c_str());
    int k = 0;
    for (const auto& kv : published_ms) {
      if (!latency_ms.count(kv.first)) std::fprintf(stderr, " %d", k);
      ++k;
    }
    std::fprintf(stderr, "\nanchors_player %s: clouds over 20 ms:", o.pipeline.c_str());
    k = 0;
    for (const auto& kv : published_ms) {
      auto it = latency_ms.find(kv.first);
      if (it != latency_ms.end() && it->second > 20.0) std::fprintf(stderr, " %d (%.0f ms)", k, it->second);
      ++k;
    }
    std::fprintf(stderr, "\n");
  }
  std::vector<double> lat;
  for (const auto& kv : latency_ms) lat.push_back(kv.second);
  double se = 0.0;
  std::size_t n = 0, off = 0;
  for (const auto& kv : samples) {
    const MapSample& s = kv.second;
    for (std::size_t i = 0; i < s.h.size(); ++i) {
      const long c = truth.cell(s.x[i], s.y[i]);
      if (c < 0 || truth.near_edge[static_cast<std::size_t>(c)]) continue;
      const double e = s.h[i] - truth.grid.at(static_cast<int>(c / truth.cols), static_cast<int>(c % truth.cols));
      se += e * e;
      ++n;
      if (std::abs(e) > 0.02) ++off;
    }
  }
  const double median = lat.empty() ? 0.0 : hexapod_description::percentile(lat, 0.5);
  const double p95 = lat.empty() ? 0.0 : hexapod_description::percentile(lat, 0.95);
  std::printf("RUN pipeline=%s clouds=%d points_mean=%.0f maps=%zu dropped=%zu median_ms=%.2f p95_ms=%.2f rmse_mm=%.2f "
              "off2cm_pct=%.3f rmse_cells=%zu rmse_maps=%zu cpu_pct=%.1f\n",
              o.pipeline.c_str(), o.clouds, static_cast<double>(points) / o.clouds, lat.size(),
              static_cast<std::size_t>(o.clouds) - lat.size(), median, p95, n ? 1e3 * std::sqrt(se / n) : 0.0,
              n ? 100.0 * off / n : 0.0, n, samples.size(), 100.0 * cpu / play_s);
  std::fflush(stdout);
  return 0;
}
