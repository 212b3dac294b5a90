#pragma once
/// @file pcl_filter_chain.h
/// @brief The reference CloudFilter is checked against: the same stages as separate PCL filters
///        (removeNaNFromPointCloud -> PassThrough on z -> CropBox with the sensor transform ->
///        transformPointCloud -> self-filter), each copying its output, as the filter ran before its
///        stages were fused into one pass.
#include <vector>

#include <pcl/common/transforms.h>
#include <pcl/filters/crop_box.h>
#include <pcl/filters/filter.h>
#include <pcl/filters/passthrough.h>

#include "hexapod_perception/cloud_filter.h"

namespace hexapod_perception {
namespace test {

/// Filters `in` like CloudFilter::apply without voxel grid; fills `counts` the same way.
inline void pclFilterChain(const CloudFilterConfig& config, const std::vector<SelfCapsule>& self, const Cloud& in,
                           const Eigen::Isometry3f& map_T_sensor, const Box3& region, Cloud& out,
                           FilterCounts& counts) {
  counts = FilterCounts{};
  counts.input = in.size();
  out.clear();
  Cloud::Ptr finite(new Cloud), ranged(new Cloud), cropped(new Cloud);
  std::vector<int> kept;
  pcl::removeNaNFromPointCloud(in, *finite, kept);
  counts.finite = finite->size();
  pcl::PassThrough<pcl::PointXYZ> pass;
  pass.setInputCloud(finite);
  pass.setFilterFieldName("z");
  pass.setFilterLimits(static_cast<float>(config.min_depth), static_cast<float>(config.max_depth));
  pass.filter(*ranged);
  counts.in_range = ranged->size();
  pcl::CropBox<pcl::PointXYZ> crop;
  crop.setInputCloud(ranged);
  crop.setTransform(Eigen::Affine3f(map_T_sensor.matrix()));
  crop.setMin(Eigen::Vector4f(region.min.x(), region.min.y(), region.min.z(), 1.f));
  crop.setMax(Eigen::Vector4f(region.max.x(), region.max.y(), region.max.z(), 1.f));
  crop.filter(*cropped);
  counts.in_region = cropped->size();
  Cloud transformed;
  pcl::transformPointCloud(*cropped, transformed, map_T_sensor.matrix());
  for (const auto& p : transformed.points) {
    bool inside = false;
    for (const SelfCapsule& c : self) inside = inside || c.contains(p.getVector3fMap());
    if (inside)
      ++counts.self;
    else
      out.push_back(p);
  }
  counts.output = out.size();
}

}  // namespace test
}  // namespace hexapod_perception
