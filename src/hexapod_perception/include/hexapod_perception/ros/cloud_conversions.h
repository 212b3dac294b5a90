#pragma once
/// @file cloud_conversions.h
/// @brief sensor_msgs/PointCloud2 -> the core's Cloud, with the layout checks a camera driver's
///        cloud must pass (used by ElevationMappingNodelet and the bench, so both measure the same code).
#include <cstddef>
#include <string>

#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include "hexapod_perception/cloud_filter.h"

namespace hexapod_perception {
namespace ros_layer {

/// Why `msg` cannot be read as x, y, z points ("" if it can): float32 x, y and z fields, and a
/// buffer holding width * height points of point_step bytes.
inline std::string checkCloud(const sensor_msgs::PointCloud2& msg) {
  const std::size_t n = static_cast<std::size_t>(msg.width) * msg.height;
  if (n == 0) return "";
  for (const char* name : {"x", "y", "z"}) {
    bool found = false;
    for (const auto& f : msg.fields) found = found || (f.name == name && f.datatype == sensor_msgs::PointField::FLOAT32);
    if (!found) return std::string("no float32 field ") + name;
  }
  if (msg.data.size() < n * msg.point_step) return "truncated data";
  return "";
}

/// Copies x, y, z of every point (NaNs kept; CloudFilter removes them). `msg` must pass checkCloud().
inline void fromMessage(const sensor_msgs::PointCloud2& msg, Cloud& out) {
  const std::size_t n = static_cast<std::size_t>(msg.width) * msg.height;
  out.resize(n);
  out.width = static_cast<std::uint32_t>(n);
  out.height = 1;
  out.is_dense = false;
  if (n == 0) return;
  sensor_msgs::PointCloud2ConstIterator<float> x(msg, "x"), y(msg, "y"), z(msg, "z");
  for (std::size_t i = 0; i < n; ++i, ++x, ++y, ++z) {
    pcl::PointXYZ& q = out[i];
    q.x = *x;
    q.y = *y;
    q.z = *z;
  }
}

}  // namespace ros_layer
}  // namespace hexapod_perception
