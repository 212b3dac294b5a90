/**
 * @file grid.h
 * @brief The stack's one 2-D grid type (ROS-free, header-only): perception's elevation grid, the planner's
 *        costmap layers, the controller's Eq. 3 terrain heights and the simulator's ground-truth height
 *        export all use it, and `ros/grid_conversions.h` is its one conversion to and from
 *        hexapod_msgs/ElevationMap.
 *
 * Convention (identical to hexapod_msgs/ElevationMap.msg): the grid is axis-aligned in its frame; cell (i, j)
 * covers
 *   x in [origin.x + i*resolution, origin.x + (i+1)*resolution),  i = 0..rows-1   (row i along x)
 *   y in [origin.y + j*resolution, origin.y + (j+1)*resolution),  j = 0..cols-1   (column j along y)
 * layers are row-major, value(i, j) = layer[i*cols + j], and NaN means unknown.
 */
#pragma once

#include "hexapod_description/validation.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace hexapod_description {

/// Geometry of an axis-aligned grid (see the file comment for the convention).
struct GridGeometry {
  double resolution = 0.02;                          ///< cell edge [m], > 0
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< lower corner (min x, min y) of cell (0, 0) [m]
  int rows = 0;                                      ///< cells along x
  int cols = 0;                                      ///< cells along y

  std::size_t size() const { return static_cast<std::size_t>(std::max(rows, 0)) * std::max(cols, 0); }
  /// Row-major index of cell (i, j).
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(i) * cols + j; }
  bool inside(int i, int j) const { return i >= 0 && j >= 0 && i < rows && j < cols; }
  /// Centre of cell (i, j) [m] (x_ij, y_ij of the paper's Eq. 1).
  Eigen::Vector2d cellCenter(int i, int j) const {
    return {origin.x() + (i + 0.5) * resolution, origin.y() + (j + 0.5) * resolution};
  }
  /// The cell containing p; false (i, j untouched beyond the floor) when p is outside the grid.
  bool cellOf(const Eigen::Vector2d& p, int& i, int& j) const {
    const double u = std::floor((p.x() - origin.x()) / resolution);
    const double v = std::floor((p.y() - origin.y()) / resolution);
    if (!(u >= 0.0 && v >= 0.0 && u < rows && v < cols)) return false;  // also rejects NaN
    i = static_cast<int>(u);
    j = static_cast<int>(v);
    return true;
  }
  /// True if p lies in the grid's rectangle [origin, origin + (rows, cols) * resolution).
  bool contains(const Eigen::Vector2d& p) const {
    const double u = (p.x() - origin.x()) / resolution;
    const double v = (p.y() - origin.y()) / resolution;
    return u >= 0.0 && v >= 0.0 && u < rows && v < cols;
  }
  /// Throws ParameterError naming the field (prefixed by `name`), its value and the allowed range.
  void validate(const std::string& name = "grid") const {
    validation::requirePositive(name + ".resolution", resolution, "m");
    validation::requireRange(name + ".rows", rows, 1, 1 << 16);
    validation::requireRange(name + ".cols", cols, 1, 1 << 16);
    validation::requireFinite(name + ".origin.x", origin.x(), "m");
    validation::requireFinite(name + ".origin.y", origin.y(), "m");
  }
};

/**
 * @brief Value at a continuous point by bilinear interpolation between cell centres.
 *
 * NaN handling: the weights of unknown (NaN) corner cells are dropped and the remaining weights
 * renormalised, so a point next to a hole still gets the value of its known neighbours; NaN only if every
 * contributing cell is unknown. Between the outermost cell centres and the grid border the border cells'
 * values are used (clamped); outside the grid rectangle the result is NaN.
 * @param data row-major layer of g.size() values
 */
inline double interpolateBilinear(const GridGeometry& g, const std::vector<float>& data, const Eigen::Vector2d& p) {
  if (!g.contains(p) || data.size() < g.size()) return std::numeric_limits<double>::quiet_NaN();
  const double u = std::clamp((p.x() - g.origin.x()) / g.resolution - 0.5, 0.0, double(g.rows - 1));
  const double v = std::clamp((p.y() - g.origin.y()) / g.resolution - 0.5, 0.0, double(g.cols - 1));
  const int i0 = std::min(static_cast<int>(u), std::max(g.rows - 2, 0));
  const int j0 = std::min(static_cast<int>(v), std::max(g.cols - 2, 0));
  const int i1 = std::min(i0 + 1, g.rows - 1);
  const int j1 = std::min(j0 + 1, g.cols - 1);
  const double tu = u - i0;
  const double tv = v - j0;
  const int is[4] = {i0, i1, i0, i1};
  const int js[4] = {j0, j0, j1, j1};
  const double ws[4] = {(1 - tu) * (1 - tv), tu * (1 - tv), (1 - tu) * tv, tu * tv};
  double sum = 0.0;
  double wsum = 0.0;
  for (int k = 0; k < 4; ++k) {
    const float value = data[g.index(is[k], js[k])];
    if (std::isfinite(value) && ws[k] > 0.0) {
      sum += ws[k] * value;
      wsum += ws[k];
    }
  }
  if (wsum <= 1e-12) return std::numeric_limits<double>::quiet_NaN();  // only unknown cells contribute
  return sum / wsum;
}

/// Value of the cell containing p, NaN outside the grid or unknown.
inline double nearestValue(const GridGeometry& g, const std::vector<float>& data, const Eigen::Vector2d& p) {
  int i = 0, j = 0;
  if (!g.cellOf(p, i, j) || data.size() < g.size()) return std::numeric_limits<double>::quiet_NaN();
  return data[g.index(i, j)];
}

/// One layer of values on a GridGeometry. NaN = unknown.
class GridLayer {
 public:
  GridLayer() = default;
  /// A layer filled with @p fill. Throws ParameterError on an invalid geometry.
  GridLayer(const GridGeometry& geometry, float fill) : geometry_(geometry) {
    geometry_.validate();
    data_.assign(geometry_.size(), fill);
  }
  /// A layer over @p data (row-major, size rows*cols). Throws ParameterError on a size mismatch.
  GridLayer(const GridGeometry& geometry, std::vector<float> data) : geometry_(geometry), data_(std::move(data)) {
    geometry_.validate();
    if (data_.size() != geometry_.size())
      throw ParameterError("grid layer size", validation::toText(data_.size()),
                           "rows*cols = " + validation::toText(geometry_.size()));
  }

  const GridGeometry& geometry() const { return geometry_; }
  int rows() const { return geometry_.rows; }
  int cols() const { return geometry_.cols; }
  double resolution() const { return geometry_.resolution; }
  float& at(int i, int j) { return data_[geometry_.index(i, j)]; }
  float at(int i, int j) const { return data_[geometry_.index(i, j)]; }
  const std::vector<float>& data() const { return data_; }
  std::vector<float>& data() { return data_; }
  /// Bilinear value at p (see interpolateBilinear).
  double interpolate(const Eigen::Vector2d& p) const { return interpolateBilinear(geometry_, data_, p); }

 private:
  GridGeometry geometry_;
  std::vector<float> data_;
};

/// The robot-centric terrain map of paper Section 3.2 as the stack exchanges it: the elevation and edge
/// (height-difference) layers on one geometry, the content of hexapod_msgs/ElevationMap.
struct TerrainGrid {
  GridGeometry geometry;
  Eigen::Vector3d robot = Eigen::Vector3d::Zero();  ///< base_link position the window was centred on [m]
  std::vector<float> elevation;                     ///< terrain height [m], NaN unknown
  std::vector<float> edge;                          ///< height difference to the neighbourhood [m] >= 0, NaN unknown

  /// Terrain height at p by bilinear interpolation (NaN unknown / outside): what every consumer of the map
  /// (the planner's footholds, the controller's Eq. 3 heights) reads.
  double heightAt(const Eigen::Vector2d& p) const { return interpolateBilinear(geometry, elevation, p); }
  std::size_t numKnown() const {
    return static_cast<std::size_t>(
        std::count_if(elevation.begin(), elevation.end(), [](float v) { return std::isfinite(v); }));
  }
};

}  // namespace hexapod_description
