#pragma once
/// @file cloud_filter.h
/// @brief Depth-cloud pre-processing of paper Section 3.2 ("spliced and filtered ... compressed,
///        sampled"): NaN removal, depth-range limit, transform into the map frame, crop to the map
///        region and height band around the robot, removal of the robot's own legs (self-filter,
///        capsules in the map frame), voxel down-sampling at the map resolution.
///        The stages up to the self-filter run in one pass over the points (the semantics of PCL's
///        removeNaNFromPointCloud, PassThrough, CropBox and transformPointCloud, without the copies
///        between them, coordinates bit-identical: test/support/pcl_filter_chain.h is that PCL chain,
///        the test reference); the optional voxel down-sampling is PCL's VoxelGrid. Buffers are
///        reused across clouds.
#include <cstddef>
#include <algorithm>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <hexapod_description/validation.h>

namespace hexapod_perception {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

/// Parameters of CloudFilter. Distances in metres.
struct CloudFilterConfig {
  double min_depth = 0.1;   ///< optical-axis depth below which points are dropped [m] (sensor min range)
  double max_depth = 3.0;   ///< optical-axis depth beyond which points are dropped [m] (noise grows ~ d^2)
  /// PCL VoxelGrid leaf [m]; 0 (default) disables it. If used, equal to the map resolution so one
  /// centroid lands in each OctoMap voxel. Off by default because TerrainMap's clipped carving
  /// already merges the points of a voxel (mean point, one ray per voxel) at lower cost (bench).
  double voxel_size = 0.0;
  /// Throws hexapod_description::ParameterError naming the first bad parameter.
  void validate() const;
};

/// Axis-aligned box in the map frame [m] (the region the map keeps, see TerrainMap::keepBox()).
struct Box3 {
  Eigen::Vector3f min{0, 0, 0};
  Eigen::Vector3f max{0, 0, 0};
  bool contains(const Eigen::Vector3f& p) const {
    return (p.array() >= min.array()).all() && (p.array() < max.array()).all();
  }
};

/// A capsule in the map frame: the segment a-b dilated by `radius` [m]. CloudFilter removes the
/// points inside these (the robot's own legs, which the head camera sees: without this self-filter
/// a standing front foot shows up as a 5 cm bump and a swinging leg as an obstacle).
struct SelfCapsule {
  Eigen::Vector3f a{0, 0, 0};
  Eigen::Vector3f b{0, 0, 0};
  float radius = 0.0f;
  /// True if p is within `radius` of the segment a-b.
  bool contains(const Eigen::Vector3f& p) const {
    const Eigen::Vector3f ab = b - a;
    const float len2 = ab.squaredNorm();
    const float t = len2 > 0.f ? std::min(1.f, std::max(0.f, (p - a).dot(ab) / len2)) : 0.f;
    return (p - (a + t * ab)).squaredNorm() <= radius * radius;
  }
};

/// Point counts after each stage of CloudFilter::apply.
struct FilterCounts {
  std::size_t input = 0;      ///< points in the raw cloud (incl. NaN)
  std::size_t finite = 0;     ///< after NaN removal
  std::size_t in_range = 0;   ///< after the depth limits
  std::size_t in_region = 0;  ///< after the crop to the map region / height band
  std::size_t self = 0;       ///< removed by the self-filter (inside a SelfCapsule)
  std::size_t output = 0;     ///< after voxel down-sampling
};

/// The filter chain. Not thread-safe (reuses internal buffers); one instance per input stream.
class CloudFilter {
 public:
  explicit CloudFilter(const CloudFilterConfig& config);

  /// Filters a cloud given in the sensor's optical frame (z = depth).
  /// @param in            raw cloud, optical frame [m]
  /// @param map_T_sensor  pose of the sensor in the map frame
  /// @param region        keep only points inside this map-frame box (map region x height band)
  /// @param out           filtered, down-sampled cloud in the map frame [m]
  FilterCounts apply(const Cloud& in, const Eigen::Isometry3f& map_T_sensor, const Box3& region,
                     Cloud& out);

  const CloudFilterConfig& config() const { return config_; }
  /// Robot parts (map frame) whose points the next apply() calls remove; empty = no self-filter.
  void setSelfCapsules(const std::vector<SelfCapsule>& capsules) { self_ = capsules; }

 private:
  CloudFilterConfig config_;
  Cloud::Ptr transformed_;  ///< input of the optional VoxelGrid
  std::vector<SelfCapsule> self_;
};

}  // namespace hexapod_perception
