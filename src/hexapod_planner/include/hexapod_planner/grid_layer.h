/**
 * @file grid_layer.h
 * @brief A single-layer, axis-aligned 2-D grid (elevation or edge layer) and its bilinear height lookup.
 *
 * Grid convention (identical to hexapod_msgs/ElevationMap.msg): cell (i, j) covers
 *   x in [origin.x + i*resolution, origin.x + (i+1)*resolution),  i = 0..rows-1   (row i along x)
 *   y in [origin.y + j*resolution, origin.y + (j+1)*resolution),  j = 0..cols-1   (column j along y)
 * values are row-major, value(i, j) = data[i*cols + j], and NaN means unknown.
 * No ROS in this header.
 */
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace hexapod_planner {

/// Geometry of an axis-aligned grid (see the file comment for the convention).
struct GridGeometry {
  double resolution = 0.02;                      ///< cell edge [m], > 0
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< lower corner (min x, min y) of cell (0, 0) [m]
  int rows = 0;                                  ///< cells along x
  int cols = 0;                                  ///< cells along y

  /// Centre of cell (i, j) [m] (x_ij, y_ij of Eq. 1).
  Eigen::Vector2d cellCenter(int i, int j) const {
    return {origin.x() + (i + 0.5) * resolution, origin.y() + (j + 0.5) * resolution};
  }
  /// True if p lies in the map's rectangle [origin, origin + (rows, cols) * resolution).
  bool contains(const Eigen::Vector2d& p) const;
  /// Throws std::invalid_argument naming the field, its value and the allowed range.
  void validate() const;
};

/// One layer of values on a GridGeometry. NaN = unknown.
class GridLayer {
 public:
  GridLayer() = default;
  /// A layer filled with @p fill. Throws std::invalid_argument on an invalid geometry.
  GridLayer(const GridGeometry& geometry, float fill);
  /// A layer over @p data (row-major, size rows*cols). Throws std::invalid_argument on a size mismatch.
  GridLayer(const GridGeometry& geometry, std::vector<float> data);

  const GridGeometry& geometry() const { return geometry_; }
  int rows() const { return geometry_.rows; }
  int cols() const { return geometry_.cols; }
  double resolution() const { return geometry_.resolution; }
  float& at(int i, int j) { return data_[static_cast<std::size_t>(i) * geometry_.cols + j]; }
  float at(int i, int j) const { return data_[static_cast<std::size_t>(i) * geometry_.cols + j]; }
  const std::vector<float>& data() const { return data_; }
  std::vector<float>& data() { return data_; }

 private:
  GridGeometry geometry_;
  std::vector<float> data_;
};

/**
 * @brief Terrain height at a continuous point by bilinear interpolation between cell centres.
 *
 * NaN handling: the interpolation weights of unknown (NaN) corner cells are dropped and the remaining
 * weights renormalised, so a point next to a hole still gets the height of its known neighbours; NaN
 * only if all contributing cells are unknown. Between the outermost cell centres and the map border the
 * border cells' values are used (clamped); outside the map rectangle the result is NaN.
 * @param layer elevation layer [m]
 * @param p horizontal point in the layer's frame [m]
 * @return height [m], or NaN if unknown / outside the map.
 */
double interpolateHeight(const GridLayer& layer, const Eigen::Vector2d& p);

}  // namespace hexapod_planner
