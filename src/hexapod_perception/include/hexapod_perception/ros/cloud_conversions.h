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

/// Why `msg` cannot be read as x, y, z points ("" if it can): little-endian float32 x, y and z fields that
/// lie inside a point of point_step > 0 bytes, rows of exactly width * point_step bytes (what
/// PointCloud2ConstIterator walks), and a buffer holding all height rows. A cloud that fails is dropped
/// whole: nothing reads outside its buffer, whatever its header claims.
inline std::string checkCloud(const sensor_msgs::PointCloud2& msg) {
  const std::size_t n = static_cast<std::size_t>(msg.width) * msg.height;
  if (n == 0) return "";
  if (msg.is_bigendian) return "big-endian data";
  if (msg.point_step == 0) return "point_step = 0";
  for (const char* name : {"x", "y", "z"}) {
    const sensor_msgs::PointField* field = nullptr;
    for (const auto& f : msg.fields)
      if (f.name == name) field = &f;
    if (field == nullptr || field->datatype != sensor_msgs::PointField::FLOAT32 || field->count == 0)
      return std::string("no float32 field ") + name;
    if (static_cast<std::size_t>(field->offset) + sizeof(float) > msg.point_step)
      return std::string("field ") + name + " at offset " + std::to_string(field->offset) +
             " does not fit in point_step = " + std::to_string(msg.point_step);
  }
  const std::size_t row = static_cast<std::size_t>(msg.width) * msg.point_step;
  if (msg.row_step != row)
    return "row_step = " + std::to_string(msg.row_step) + ", width * point_step = " + std::to_string(row) +
           " (padded or overlapping rows)";
  if (msg.data.size() < row * msg.height)
    return "truncated data (" + std::to_string(msg.data.size()) + " bytes, " + std::to_string(row * msg.height) +
           " expected)";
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
