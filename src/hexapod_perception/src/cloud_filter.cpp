#include "hexapod_perception/cloud_filter.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <pcl/common/transforms.h>
#include <pcl/filters/crop_box.h>
#include <pcl/filters/filter.h>
#include <pcl/filters/passthrough.h>
#include <pcl/filters/voxel_grid.h>

namespace hexapod_perception {

namespace validation = hexapod_description::validation;
using hexapod_description::ParameterError;

void CloudFilterConfig::validate() const {
  validation::requireRange("cloud_filter.min_depth", min_depth, 0.0, 10.0);
  validation::requireRangeOpenLow("cloud_filter.max_depth", max_depth, min_depth, 20.0);
  if (voxel_size != 0.0) validation::requireRange("cloud_filter.voxel_size", voxel_size, 0.001, 0.5);
}

CloudFilter::CloudFilter(const CloudFilterConfig& config)
    : config_(config),
      finite_(new Cloud),
      ranged_(new Cloud),
      transformed_(new Cloud),
      cropped_(new Cloud) {
  config_.validate();
}

FilterCounts CloudFilter::apply(const Cloud& in, const Eigen::Isometry3f& map_T_sensor,
                                const Box3& region, Cloud& out) {
  FilterCounts counts;
  counts.input = in.size();
  out.clear();
  if (in.empty()) return counts;

  // NaN removal (depth cameras mark invalid pixels with NaN).
  std::vector<int> kept;
  pcl::removeNaNFromPointCloud(in, *finite_, kept);
  counts.finite = finite_->size();
  if (finite_->empty()) return counts;

  // Depth limits along the optical axis; PassThrough also drops any remaining non-finite z.
  pcl::PassThrough<pcl::PointXYZ> pass;
  pass.setInputCloud(finite_);
  pass.setFilterFieldName("z");
  pass.setFilterLimits(static_cast<float>(config_.min_depth), static_cast<float>(config_.max_depth));
  pass.filter(*ranged_);
  counts.in_range = ranged_->size();
  if (ranged_->empty()) return counts;

  // Map region (x, y around the robot) and height band (z), tested in the map frame: CropBox
  // applies map_T_sensor to each point before the box test, so only the kept points are copied.
  pcl::CropBox<pcl::PointXYZ> crop;
  crop.setInputCloud(ranged_);
  crop.setTransform(Eigen::Affine3f(map_T_sensor.matrix()));
  crop.setMin(Eigen::Vector4f(region.min.x(), region.min.y(), region.min.z(), 1.f));
  crop.setMax(Eigen::Vector4f(region.max.x(), region.max.y(), region.max.z(), 1.f));
  crop.filter(*cropped_);
  counts.in_region = cropped_->size();
  if (cropped_->empty()) return counts;
  Cloud& target = config_.voxel_size > 0.0 ? *transformed_ : out;
  pcl::transformPointCloud(*cropped_, target, map_T_sensor.matrix());

  if (!self_.empty()) {
    // Self-filter: drop points on the robot's legs (in place; an AABB test first, so the ground
    // points away from the legs cost two comparisons).
    Eigen::Vector3f lo = self_[0].a, hi = self_[0].a;
    for (const SelfCapsule& c : self_) {
      const Eigen::Vector3f r = Eigen::Vector3f::Constant(c.radius);
      lo = lo.cwiseMin(c.a - r).cwiseMin(c.b - r);
      hi = hi.cwiseMax(c.a + r).cwiseMax(c.b + r);
    }
    std::size_t k = 0;
    for (std::size_t i = 0; i < target.size(); ++i) {
      const Eigen::Vector3f p = target.points[i].getVector3fMap();
      bool inside = false;
      if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all())
        for (const SelfCapsule& c : self_)
          if (c.contains(p)) {
            inside = true;
            break;
          }
      if (!inside) target.points[k++] = target.points[i];
    }
    counts.self = target.size() - k;
    target.points.resize(k);
    target.width = static_cast<std::uint32_t>(k);
    target.height = 1;
  }

  if (config_.voxel_size > 0.0) {
    // One centroid per voxel of the map grid: VoxelGrid indexes floor(p / leaf) in absolute map
    // coordinates, the same lattice as the OctoMap keys when leaf == map resolution.
    pcl::VoxelGrid<pcl::PointXYZ> voxel;
    const float leaf = static_cast<float>(config_.voxel_size);
    voxel.setInputCloud(transformed_);
    voxel.setLeafSize(leaf, leaf, leaf);
    voxel.filter(out);
  }
  counts.output = out.size();
  return counts;
}

}  // namespace hexapod_perception
