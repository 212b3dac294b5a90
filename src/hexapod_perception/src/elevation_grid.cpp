#include "hexapod_perception/elevation_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hexapod_perception {

namespace validation = hexapod_description::validation;
using hexapod_description::ParameterError;

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
}

void ElevationGridConfig::validate(double map_resolution) const {
  validation::requireRange("elevation_grid.rows", rows, 3, 2000);
  validation::requireRange("elevation_grid.cols", cols, 3, 2000);
  validation::requireRange("elevation_grid.resolution", resolution, map_resolution, 1.0);
  const double k = resolution / map_resolution;
  if (std::abs(k - std::round(k)) > 1e-6)
    throw ParameterError("elevation_grid.resolution", validation::toText(resolution),
                      "an integer multiple of terrain_map.resolution = " + validation::toText(map_resolution));
  validation::requireRange("elevation_grid.offset_ahead", offset_ahead, -5.0, 5.0);
  validation::requireRange("elevation_grid.band_min", band_min, -5.0, 0.0);
  validation::requireRangeOpenLow("elevation_grid.band_max", band_max, band_min, 5.0);
}

void EdgeDetectorConfig::validate() const { validation::requireRange("edge_detector.radius", radius, 1, 5); }

bool ElevationGrid::cellOf(double x, double y, int& i, int& j) const {
  i = static_cast<int>(std::floor((x - origin_x) / resolution));
  j = static_cast<int>(std::floor((y - origin_y) / resolution));
  return i >= 0 && i < rows && j >= 0 && j < cols;
}

std::size_t ElevationGrid::numKnown() const {
  return static_cast<std::size_t>(
      std::count_if(elevation.begin(), elevation.end(), [](float v) { return std::isfinite(v); }));
}

void windowOrigin(const ElevationGridConfig& c, const Eigen::Vector3d& robot, double yaw,
                  double& origin_x, double& origin_y) {
  const double cx = robot.x() + c.offset_ahead * std::cos(yaw);
  const double cy = robot.y() + c.offset_ahead * std::sin(yaw);
  origin_x = std::round(cx / c.resolution - 0.5 * c.rows) * c.resolution;
  origin_y = std::round(cy / c.resolution - 0.5 * c.cols) * c.resolution;
}

void extractElevation(const TerrainMap& map, const ElevationGridConfig& c, const Eigen::Vector3d& robot,
                      double yaw, int margin, ElevationGrid& g) {
  double ox, oy;
  windowOrigin(c, robot, yaw, ox, oy);
  g.rows = c.rows + 2 * margin;
  g.cols = c.cols + 2 * margin;
  g.resolution = c.resolution;
  g.origin_x = ox - margin * c.resolution;
  g.origin_y = oy - margin * c.resolution;
  g.robot = robot;
  g.elevation.assign(static_cast<std::size_t>(g.rows) * g.cols, kNaN);
  const double mres = map.resolution();
  const int k = static_cast<int>(std::lround(c.resolution / mres));
  // Integer voxel index of the grid origin (origin is a multiple of the map resolution).
  const long ix0 = std::lround(g.origin_x / mres), iy0 = std::lround(g.origin_y / mres);
  const float zlo = static_cast<float>(robot.z() + c.band_min), zhi = static_cast<float>(robot.z() + c.band_max);
  // Voxel z range of the band (a voxel is accepted if its refined height lies in the band).
  for (int i = 0; i < g.rows; ++i)
    for (int j = 0; j < g.cols; ++j) {
      float best = -std::numeric_limits<float>::infinity();
      for (int a = 0; a < k; ++a)
        for (int b = 0; b < k; ++b) {
          const long vx = ix0 + static_cast<long>(i) * k + a + 32768;
          const long vy = iy0 + static_cast<long>(j) * k + b + 32768;
          if (vx < 0 || vx > 0xffff || vy < 0 || vy > 0xffff) continue;
          const auto* col = map.columns().column(static_cast<std::uint16_t>(vx), static_cast<std::uint16_t>(vy));
          if (col == nullptr) continue;
          for (const ColumnCell& cell : *col)
            if (cell.z >= zlo && cell.z <= zhi && cell.z > best) best = cell.z;
        }
      if (std::isfinite(best)) g.elevation[static_cast<std::size_t>(i) * g.cols + j] = best;
    }
}

void computeEdges(const EdgeDetectorConfig& c, ElevationGrid& g) {
  g.edge.assign(g.elevation.size(), kNaN);
  const int r = c.radius;
  for (int i = r; i < g.rows - r; ++i)
    for (int j = r; j < g.cols - r; ++j) {
      const float h = g.elevation[static_cast<std::size_t>(i) * g.cols + j];
      if (!std::isfinite(h)) continue;
      float m = 0.f;
      bool known = true;
      for (int a = -r; a <= r && known; ++a)
        for (int b = -r; b <= r; ++b) {
          const float n = g.elevation[static_cast<std::size_t>(i + a) * g.cols + (j + b)];
          if (!std::isfinite(n)) {
            known = false;
            break;
          }
          m = std::max(m, std::abs(n - h));
        }
      if (known) g.edge[static_cast<std::size_t>(i) * g.cols + j] = m;
    }
}

void cropMargin(int margin, ElevationGrid& g) {
  if (margin <= 0) return;
  const int rows = g.rows - 2 * margin, cols = g.cols - 2 * margin;
  std::vector<float> e(static_cast<std::size_t>(rows) * cols), d(e.size());
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      const std::size_t src = static_cast<std::size_t>(i + margin) * g.cols + (j + margin);
      e[static_cast<std::size_t>(i) * cols + j] = g.elevation[src];
      d[static_cast<std::size_t>(i) * cols + j] = g.edge.empty() ? kNaN : g.edge[src];
    }
  g.elevation.swap(e);
  g.edge.swap(d);
  g.rows = rows;
  g.cols = cols;
  g.origin_x += margin * g.resolution;
  g.origin_y += margin * g.resolution;
}

void buildElevationGrid(const TerrainMap& map, const ElevationGridConfig& gc, const EdgeDetectorConfig& ec,
                        const Eigen::Vector3d& robot, double yaw, ElevationGrid& grid) {
  extractElevation(map, gc, robot, yaw, ec.radius, grid);
  computeEdges(ec, grid);
  cropMargin(ec.radius, grid);
}

}  // namespace hexapod_perception
