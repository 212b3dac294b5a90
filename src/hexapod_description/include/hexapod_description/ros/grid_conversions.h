/**
 * @file grid_conversions.h
 * @brief The one conversion between the ROS-free TerrainGrid (grid.h) and hexapod_msgs/ElevationMap
 *        (header-only; the layouts are the same, so this is a checked copy).
 */
#pragma once

#include "hexapod_description/grid.h"

#include <hexapod_msgs/ElevationMap.h>

#include <cmath>
#include <string>

namespace hexapod_description {

/// Fills msg's geometry and layers from grid (header left to the caller).
inline void toMessage(const TerrainGrid& grid, hexapod_msgs::ElevationMap& msg) {
  msg.resolution = grid.geometry.resolution;
  msg.rows = static_cast<uint32_t>(grid.geometry.rows);
  msg.cols = static_cast<uint32_t>(grid.geometry.cols);
  msg.origin.x = grid.geometry.origin.x();
  msg.origin.y = grid.geometry.origin.y();
  msg.origin.z = 0.0;
  msg.robot.x = grid.robot.x();
  msg.robot.y = grid.robot.y();
  msg.robot.z = grid.robot.z();
  msg.elevation = grid.elevation;
  msg.edge = grid.edge;
}

/// Why msg cannot be read as a grid (empty when it can): a bad resolution or origin, a size that does not
/// match rows*cols, or more than 2^16 cells a side.
inline std::string checkMessage(const hexapod_msgs::ElevationMap& msg) {
  if (!(std::isfinite(msg.resolution) && msg.resolution > 0.0))
    return "resolution = " + validation::toText(msg.resolution) + " (must be finite and > 0)";
  if (msg.rows < 1 || msg.cols < 1 || msg.rows > (1u << 16) || msg.cols > (1u << 16))
    return "rows x cols = " + validation::toText(msg.rows) + " x " + validation::toText(msg.cols) +
           " (each must be in [1, 65536])";
  if (!(std::isfinite(msg.origin.x) && std::isfinite(msg.origin.y))) return "origin is not finite";
  const std::size_t n = static_cast<std::size_t>(msg.rows) * msg.cols;
  if (msg.elevation.size() != n)
    return "elevation has " + validation::toText(msg.elevation.size()) + " values, rows*cols = " + validation::toText(n);
  if (!msg.edge.empty() && msg.edge.size() != n)
    return "edge has " + validation::toText(msg.edge.size()) + " values, rows*cols = " + validation::toText(n);
  return "";
}

/// Reads msg into grid; false (grid untouched) with the reason in `error` when checkMessage fails.
/// An empty edge layer becomes all-unknown.
inline bool fromMessage(const hexapod_msgs::ElevationMap& msg, TerrainGrid& grid, std::string* error = nullptr) {
  const std::string why = checkMessage(msg);
  if (!why.empty()) {
    if (error) *error = why;
    return false;
  }
  grid.geometry.resolution = msg.resolution;
  grid.geometry.rows = static_cast<int>(msg.rows);
  grid.geometry.cols = static_cast<int>(msg.cols);
  grid.geometry.origin = Eigen::Vector2d(msg.origin.x, msg.origin.y);
  grid.robot = Eigen::Vector3d(msg.robot.x, msg.robot.y, msg.robot.z);
  grid.elevation = msg.elevation;
  if (msg.edge.empty())
    grid.edge.assign(grid.geometry.size(), std::numeric_limits<float>::quiet_NaN());
  else
    grid.edge = msg.edge;
  return true;
}

}  // namespace hexapod_description
