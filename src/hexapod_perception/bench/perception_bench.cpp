/// hexapod_perception_bench: the perception benchmark on the ROS-free core.
///
/// Input as in the anchors: a synthetic 87 x 58 deg depth camera 1 m above the floor,
/// pitched 45 deg down, looking at three 0.2 m wide, 0.12 m high strips, walking forward at
/// 0.1 m/s; clouds at 30 Hz as packed float32 PointCloud2 buffers (16-byte points) of ~25k and
/// ~100k points. A producer thread releases the clouds on a 30 Hz wall clock into a 2-deep queue
/// (a roscpp subscriber queue: the oldest waiting cloud is dropped when a third arrives); the
/// consumer runs the stages of the nodelet's ElevationMapper: unpack (ros/cloud_conversions.h) ->
/// PCL filters -> OctoMap insertion with free-space carving -> elevation grid + edges -> message
/// fill. Latency = release -> map filled.
///
/// The crop + prune of the bounded map runs after the map is filled (TerrainMapConfig::deferred_crop,
/// as the nodelet does); its time is reported as crop_max_ms, not counted in the latency of a
/// cloud, but it delays the next cloud if it overruns the 33 ms gap.
///
/// Part 1 compares insertions offline (same clouds, no clock): the production clipped carve with its
/// options, and OctoMap's insertPointCloud (test/support/octomap_insertion.h) as the reference.
/// Prints BENCH lines; finishes in well under 3 minutes.
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <hexapod_description/statistics.h>

#include "../test/support/octomap_insertion.h"
#include "../test/support/synthetic_depth_camera.h"
#include "hexapod_perception/cloud_fusion.h"
#include "hexapod_perception/ros/cloud_conversions.h"
#include "hexapod_perception/elevation_grid.h"

using namespace hexapod_perception;
using Clock = std::chrono::steady_clock;
constexpr int kDefaultInterleave = 2;  // = config/perception.yaml terrain_map/carve_interleave

namespace {

struct Packed {
  sensor_msgs::PointCloud2 msg;  ///< as a camera driver publishes it: float32 x, y, z, 16-byte points
  std::size_t points = 0;
  Eigen::Isometry3f map_T_sensor;
  Eigen::Vector3f robot;
};

Packed pack(const Cloud& c, const Eigen::Isometry3d& pose, const Eigen::Vector3d& robot) {
  Packed p;
  p.points = c.size();
  sensor_msgs::PointCloud2Modifier mod(p.msg);
  mod.setPointCloud2FieldsByString(1, "xyz");
  mod.resize(c.size());
  sensor_msgs::PointCloud2Iterator<float> x(p.msg, "x"), y(p.msg, "y"), z(p.msg, "z");
  for (std::size_t i = 0; i < c.size(); ++i, ++x, ++y, ++z) {
    *x = c[i].x;
    *y = c[i].y;
    *z = c[i].z;
  }
  p.map_T_sensor = pose.cast<float>();
  p.robot = robot.cast<float>();
  return p;
}

/// `n` clouds 1 cm apart along x (the walk is played back and forth).
const test::Scene& benchScene() {
  static const test::Scene scene = test::stripsScene(0.5, 0.4, 3.0);
  return scene;
}

/// RMSE [mm] of a grid's known cells against the scene's true height, leaving out the cells within
/// two cells of a height step (where the truth at the centre and the map may be on either side).
double rmseOffEdges(const ElevationGrid& g, std::size_t& cells) {
  const test::Scene& scene = benchScene();
  const double r = g.geometry.resolution;
  double se = 0.0;
  cells = 0;
  for (int i = 0; i < g.geometry.rows; ++i)
    for (int j = 0; j < g.geometry.cols; ++j) {
      const float h = g.elevation[g.geometry.index(i, j)];
      if (!std::isfinite(h)) continue;
      const double x = g.geometry.origin.x() + (i + 0.5) * r, y = g.geometry.origin.y() + (j + 0.5) * r;
      const double t = scene.heightAt(x, y);
      bool edge = false;
      for (int a = -2; a <= 2 && !edge; ++a)
        for (int b = -2; b <= 2 && !edge; ++b) edge = std::abs(scene.heightAt(x + a * r, y + b * r) - t) > 0.005;
      if (edge) continue;
      se += (h - t) * (h - t);
      ++cells;
    }
  return cells ? 1e3 * std::sqrt(se / static_cast<double>(cells)) : 0.0;
}

std::vector<Packed> makeClouds(int width, int height, int n) {
  const test::Scene& scene = benchScene();
  test::CameraModel cam;
  cam.width = width;
  cam.height = height;
  cam.max_range = 5.0;
  std::vector<Packed> out;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d robot(0.01 * k, 0.0, 0.25);
    const Eigen::Isometry3d pose = test::opticalPose(Eigen::Vector3d(robot.x(), 0.0, 1.0), 0.0, M_PI / 4);
    out.push_back(pack(test::render(scene, cam, pose), pose, robot));
  }
  return out;
}

/// Nearest-rank quantile, 0 if there are no samples (e.g. no crop in a run).
double quantile(const std::vector<double>& v, double q) { return v.empty() ? 0.0 : hexapod_description::percentile(v, q); }

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec + 1e-6 * u.ru_stime.tv_usec;
}

struct Pipeline {
  TerrainMapConfig map_config;
  CloudFilterConfig filter_config;
  ElevationGridConfig grid_config;
  EdgeDetectorConfig edge_config;
};

struct StageTimes {
  std::vector<double> unpack, filter, insert, crop, grid, total, cpu;
  std::vector<double> hits, free, skipped, steps, hits_skipped;  ///< InsertStats per cloud
};
/// CPU time of the calling thread [ms] (separates the work from waiting for a core on a shared machine).
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

/// The consumer's work for one cloud; returns total ms.
double processOne(const Packed& p, Cloud& scratch, CloudFusion& fusion, TerrainMap& map, const Pipeline& cfg,
                  StageTimes& st, std::size_t* points_out = nullptr) {
  const double c0 = threadCpuMs();
  const auto t0 = Clock::now();
  if (!ros_layer::checkCloud(p.msg).empty()) std::abort();
  ros_layer::fromMessage(p.msg, scratch);
  const auto t1 = Clock::now();
  const FusionStats fs = fusion.process(scratch, p.map_T_sensor, p.robot, map);
  const auto t2 = Clock::now();
  ElevationGrid g;
  buildElevationGrid(map, cfg.grid_config, cfg.edge_config, p.robot.cast<double>(), 0.0, g);
  // Message fill (the nodelet copies both layers into the ElevationMap message).
  std::vector<float> msg_e(g.elevation), msg_d(g.edge);
  const auto t3 = Clock::now();
  auto ms = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  st.unpack.push_back(ms(t0, t1));
  st.filter.push_back(fs.filter_ms);
  st.insert.push_back(fs.insert.insert_ms);
  if (fs.insert.crop_ms > 0.0) st.crop.push_back(fs.insert.crop_ms);
  st.grid.push_back(ms(t2, t3));
  st.total.push_back(ms(t0, t3));
  st.cpu.push_back(threadCpuMs() - c0);
  st.hits.push_back(static_cast<double>(fs.insert.occupied_voxels));
  st.free.push_back(static_cast<double>(fs.insert.free_voxels));
  st.skipped.push_back(static_cast<double>(fs.insert.free_skipped));
  st.steps.push_back(static_cast<double>(fs.insert.ray_steps));
  st.hits_skipped.push_back(static_cast<double>(fs.insert.hits_skipped));
  if (points_out) *points_out = fs.counts.output;
  return ms(t0, t3) + (msg_e.empty() && msg_d.empty() ? 1.0 : 0.0);
}

const Packed& playback(const std::vector<Packed>& clouds, std::size_t k) {
  const std::size_t n = clouds.size(), period = 2 * n - 2;
  const std::size_t r = k % period;
  return clouds[r < n ? r : period - r];
}

void compareModes(const char* size, const std::vector<Packed>& clouds) {
  struct Variant {
    const char* name;
    const char* insertion;  ///< test::makeTerrainMap: the production clipped carve or an OctoMap reference
    int merge;
    double voxel;
    int interleave;
  };
  const Variant variants[] = {
      {"full_rays_raw", "full_rays", 0, 0.0, 1},
      {"full_rays", "full_rays", 0, 0.02, 1},
      {"discretized", "discretized", 0, 0.02, 1},
      {"clipped_carve", "clipped_carve", 0, 0.02, 1},
      {"clipped_carve_merge8", "clipped_carve", 8, 0.02, 1},
      {"clipped_carve_novoxel", "clipped_carve", 0, 0.0, 1},
      {"clipped_carve_novoxel_merge8", "clipped_carve", 8, 0.0, 1},
      {"clipped_carve_novoxel_merge8_interleave2", "clipped_carve", 8, 0.0, 2},
      {"clipped_carve_novoxel_merge8_interleave3", "clipped_carve", 8, 0.0, 3},
  };
  for (const Variant& v : variants) {
    Pipeline cfg;
    cfg.map_config.merge_stop_voxels = v.merge;
    cfg.filter_config.voxel_size = v.voxel;
    cfg.map_config.carve_interleave = v.interleave;
    const std::unique_ptr<TerrainMap> map_ptr = test::makeTerrainMap(v.insertion, cfg.map_config);
    TerrainMap& map = *map_ptr;
    CloudFusion fusion(cfg.filter_config);
    StageTimes st;
    Cloud scratch;
    const int n = (std::string(v.insertion) == "clipped_carve") ? 60 : 20;
    cfg.map_config.deferred_crop = true;
    for (int k = 0; k < n; ++k) {
      const Packed& p = playback(clouds, static_cast<std::size_t>(k));
      processOne(p, scratch, fusion, map, cfg, st);
      map.maintain(p.robot);
    }
    std::printf("BENCH perception.insert_mode.%s.%s filter_median_ms=%.2f insert_median_ms=%.2f insert_p95_ms=%.2f total_median_ms=%.2f\n",
                v.name, size, quantile(st.filter, 0.5), quantile(st.insert, 0.5), quantile(st.insert, 0.95),
                quantile(st.total, 0.5));
    std::fflush(stdout);
  }
}

void realTime(const char* size, const std::vector<Packed>& clouds, int num_clouds, int interleave) {
  Pipeline cfg;
  cfg.map_config.carve_interleave = interleave;
  cfg.map_config.deferred_crop = true;  // as config/perception.yaml: crop after the map is out
  TerrainMap map(cfg.map_config);
  CloudFusion fusion(cfg.filter_config);
  struct Item {
    const Packed* cloud;
    Clock::time_point released;
  };
  std::deque<Item> queue;
  std::mutex mutex;
  std::condition_variable cv;
  bool done = false;
  std::size_t dropped = 0;
  std::vector<int> drop_at;  // release index of the clouds whose arrival pushed one out
  const double cpu0 = cpuSeconds();
  const auto wall0 = Clock::now();
  std::thread producer([&] {
    const auto start = Clock::now();
    for (int k = 0; k < num_clouds; ++k) {
      std::this_thread::sleep_until(start + std::chrono::microseconds(static_cast<long>(k * 1e6 / 30.0)));
      std::lock_guard<std::mutex> lock(mutex);
      if (queue.size() >= 2) {
        queue.pop_front();
        ++dropped;
        drop_at.push_back(k);
      }
      queue.push_back({&playback(clouds, static_cast<std::size_t>(k)), Clock::now()});
      cv.notify_one();
    }
    std::lock_guard<std::mutex> lock(mutex);
    done = true;
    cv.notify_one();
  });
  StageTimes st;
  std::vector<double> latency;
  std::vector<double> pts;
  std::vector<double> rmse;
  std::size_t rmse_cells = 0;
  Cloud scratch;
  for (;;) {
    Item it;
    {
      std::unique_lock<std::mutex> lock(mutex);
      cv.wait(lock, [&] { return done || !queue.empty(); });
      if (queue.empty()) break;
      it = queue.front();
      queue.pop_front();
    }
    std::size_t out = 0;
    processOne(*it.cloud, scratch, fusion, map, cfg, st, &out);
    pts.push_back(static_cast<double>(out));
    latency.push_back(std::chrono::duration<double, std::milli>(Clock::now() - it.released).count());
    if (latency.size() % 20 == 0) {
      // Accuracy of the published grid (outside the timed part).
      ElevationGrid g;
      buildElevationGrid(map, cfg.grid_config, cfg.edge_config, it.cloud->robot.cast<double>(), 0.0, g);
      std::size_t n = 0;
      rmse.push_back(rmseOffEdges(g, n));
      rmse_cells = n;
    }
    // Deferred maintenance, as the ElevationMapNodelet does after publishing.
    const double crop_ms = map.maintain(it.cloud->robot);
    if (crop_ms > 0.0) st.crop.push_back(crop_ms);
  }
  producer.join();
  const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();
  const double cpu = 100.0 * (cpuSeconds() - cpu0) / wall;
  std::printf("BENCH perception.latency.%s median_ms=%.2f p95_ms=%.2f dropped=%zu clouds=%d dropped_pct=%.1f cpu_pct=%.0f "
              "points_in=%zu points_out_median=%.0f carve_interleave=%d rmse_mm=%.2f rmse_max_mm=%.2f rmse_cells=%zu\n",
              size, quantile(latency, 0.5), quantile(latency, 0.95), dropped, num_clouds,
              100.0 * static_cast<double>(dropped) / num_clouds, cpu, clouds.front().points, quantile(pts, 0.5),
              interleave, quantile(rmse, 0.5), quantile(rmse, 1.0), rmse_cells);
  std::printf("BENCH perception.stages.%s unpack_median_ms=%.2f filter_median_ms=%.2f filter_p95_ms=%.2f "
              "insert_median_ms=%.2f insert_p95_ms=%.2f crop_max_ms=%.2f grid_median_ms=%.2f total_p95_ms=%.2f "
              "cpu_median_ms=%.2f cpu_p95_ms=%.2f map_nodes=%zu map_mb=%.1f\n",
              size, quantile(st.unpack, 0.5), quantile(st.filter, 0.5), quantile(st.filter, 0.95),
              quantile(st.insert, 0.5), quantile(st.insert, 0.95), quantile(st.crop, 1.0), quantile(st.grid, 0.5),
              quantile(st.total, 0.95), quantile(st.cpu, 0.5), quantile(st.cpu, 0.95), map.tree().size(),
              map.memoryBytes() / 1e6);
  std::printf("# %s: per cloud (median) %.0f hit voxels (%.0f clamped occupied: tree skipped), %.0f free voxels of which %.0f skipped (clamped free), %.0f ray steps\n",
              size, quantile(st.hits, 0.5), quantile(st.hits_skipped, 0.5), quantile(st.free, 0.5), quantile(st.skipped, 0.5), quantile(st.steps, 0.5));
  const std::size_t worst = static_cast<std::size_t>(std::max_element(latency.begin(), latency.end()) - latency.begin());
  std::printf("# %s: max latency %.1f ms at processed cloud %zu (total %.1f ms, insert %.1f ms); drops at releases:",
              size, latency[worst], worst, st.total[worst], st.insert[worst]);
  for (int k : drop_at) std::printf(" %d", k);
  std::printf("\n");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  for (int a = 1; a < argc; ++a) quick = quick || std::string(argv[a]) == "--quick";
  const int num = quick ? 150 : 600;
  // Same as config/perception.yaml (terrain_map/carve_interleave); "--interleave N" overrides.
  int interleave = kDefaultInterleave;
  for (int a = 1; a + 1 < argc; ++a)
    if (std::string(argv[a]) == "--interleave") interleave = std::stoi(argv[a + 1]);
  // 192 x 130 = 24,960 and 384 x 260 = 99,840 pixels.
  const std::vector<Packed> small = makeClouds(192, 130, 40);
  const std::vector<Packed> large = makeClouds(384, 260, 40);
  bool modes = true;  // "--no-modes": only the real-time part (for profiling)
  for (int a = 1; a < argc; ++a) modes = modes && std::string(argv[a]) != "--no-modes";
  if (modes) {
    compareModes("25k", small);
    compareModes("100k", large);
  }
  realTime("25k", small, num, interleave);
  realTime("100k", large, num, interleave);
  return 0;
}
