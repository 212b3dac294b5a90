#include "hexapod_perception/cloud_filter.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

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
    : config_(config), transformed_(new Cloud) {
  config_.validate();
}

FilterCounts CloudFilter::apply(const Cloud& in, const Eigen::Isometry3f& map_T_sensor,
                                const Box3& region, Cloud& out) {
  FilterCounts counts;
  counts.input = in.size();
  out.clear();
  if (in.empty()) return counts;
  Cloud& target = config_.voxel_size > 0.0 ? *transformed_ : out;
  target.points.resize(in.size());

  // The stages of PCL's removeNaNFromPointCloud, PassThrough (z in [min_depth, max_depth]), CropBox
  // (map_T_sensor applied, box inclusive) and transformPointCloud in one pass over the points:
  // nothing is copied between stages and the transform is computed once per kept point.
  const Eigen::Matrix4f m = map_T_sensor.matrix();
  const float zmin = static_cast<float>(config_.min_depth), zmax = static_cast<float>(config_.max_depth);
  const float bx0 = region.min.x(), by0 = region.min.y(), bz0 = region.min.z();
  const float bx1 = region.max.x(), by1 = region.max.y(), bz1 = region.max.z();
  // Self-filter: an AABB of the capsules first, so the points away from the legs cost six comparisons.
  Eigen::Vector3f lo = Eigen::Vector3f::Zero(), hi = Eigen::Vector3f::Zero();
  const bool self = !self_.empty();
  if (self) {
    lo = self_[0].a;
    hi = self_[0].a;
    for (const SelfCapsule& c : self_) {
      const Eigen::Vector3f r = Eigen::Vector3f::Constant(c.radius);
      lo = lo.cwiseMin(c.a - r).cwiseMin(c.b - r);
      hi = hi.cwiseMax(c.a + r).cwiseMax(c.b + r);
    }
  }
  std::size_t finite = 0, in_range = 0, in_region = 0, removed = 0, k = 0;
  pcl::PointXYZ* dst = target.points.data();
  for (const pcl::PointXYZ& p : in.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    ++finite;
    if (p.z < zmin || p.z > zmax) continue;
    ++in_range;
    // Summed in the order of PCL's SSE transformPointCloud, so the coordinates are bit-identical to
    // the PCL chain's: a surface lying on a voxel boundary (a floor at z = 0) would otherwise have
    // its points change voxel with the rounding.
    const float x = m(0, 0) * p.x + (m(0, 1) * p.y + (m(0, 2) * p.z + m(0, 3)));
    const float y = m(1, 0) * p.x + (m(1, 1) * p.y + (m(1, 2) * p.z + m(1, 3)));
    const float z = m(2, 0) * p.x + (m(2, 1) * p.y + (m(2, 2) * p.z + m(2, 3)));
    if (x < bx0 || y < by0 || z < bz0 || x > bx1 || y > by1 || z > bz1) continue;
    ++in_region;
    if (self && x >= lo.x() && y >= lo.y() && z >= lo.z() && x <= hi.x() && y <= hi.y() && z <= hi.z()) {
      const Eigen::Vector3f q(x, y, z);
      bool inside = false;
      for (const SelfCapsule& c : self_)
        if (c.contains(q)) {
          inside = true;
          break;
        }
      if (inside) {
        ++removed;
        continue;
      }
    }
    dst[k].x = x;
    dst[k].y = y;
    dst[k].z = z;
    dst[k].data[3] = 1.0f;
    ++k;
  }
  target.points.resize(k);
  target.width = static_cast<std::uint32_t>(k);
  target.height = 1;
  target.is_dense = true;
  counts.finite = finite;
  counts.in_range = in_range;
  counts.in_region = in_region;
  counts.self = removed;

  if (config_.voxel_size > 0.0 && k > 0) {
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
