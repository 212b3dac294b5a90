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
  g.geometry.rows = c.rows + 2 * margin;
  g.geometry.cols = c.cols + 2 * margin;
  g.geometry.resolution = c.resolution;
  g.geometry.origin.x() = ox - margin * c.resolution;
  g.geometry.origin.y() = oy - margin * c.resolution;
  g.robot = robot;
  g.elevation.assign(static_cast<std::size_t>(g.geometry.rows) * g.geometry.cols, kNaN);
  const double mres = map.resolution();
  const int k = static_cast<int>(std::lround(c.resolution / mres));
  // Integer voxel index of the grid origin (origin is a multiple of the map resolution).
  const long ix0 = std::lround(g.geometry.origin.x() / mres), iy0 = std::lround(g.geometry.origin.y() / mres);
  const float zlo = static_cast<float>(robot.z() + c.band_min), zhi = static_cast<float>(robot.z() + c.band_max);
  // Voxel z range of the band (a voxel is accepted if its refined height lies in the band).
  for (int i = 0; i < g.geometry.rows; ++i)
    for (int j = 0; j < g.geometry.cols; ++j) {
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
      if (std::isfinite(best)) g.elevation[g.geometry.index(i, j)] = best;
    }
}

void computeEdges(const EdgeDetectorConfig& c, ElevationGrid& g) {
  g.edge.assign(g.elevation.size(), kNaN);
  const int r = c.radius;
  for (int i = r; i < g.geometry.rows - r; ++i)
    for (int j = r; j < g.geometry.cols - r; ++j) {
      const float h = g.elevation[g.geometry.index(i, j)];
      if (!std::isfinite(h)) continue;
      float m = 0.f;
      bool known = true;
      for (int a = -r; a <= r && known; ++a)
        for (int b = -r; b <= r; ++b) {
          const float n = g.elevation[g.geometry.index(i + a, j + b)];
          if (!std::isfinite(n)) {
            known = false;
            break;
          }
          m = std::max(m, std::abs(n - h));
        }
      if (known) g.edge[g.geometry.index(i, j)] = m;
    }
}

void cropMargin(int margin, ElevationGrid& g) {
  if (margin <= 0) return;
  const int rows = g.geometry.rows - 2 * margin, cols = g.geometry.cols - 2 * margin;
  std::vector<float> e(static_cast<std::size_t>(rows) * cols), d(e.size());
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      const std::size_t src = g.geometry.index(i + margin, j + margin);
      e[static_cast<std::size_t>(i) * cols + j] = g.elevation[src];
      d[static_cast<std::size_t>(i) * cols + j] = g.edge.empty() ? kNaN : g.edge[src];
    }
  g.elevation.swap(e);
  g.edge.swap(d);
  g.geometry.rows = rows;
  g.geometry.cols = cols;
  g.geometry.origin.x() += margin * g.geometry.resolution;
  g.geometry.origin.y() += margin * g.geometry.resolution;
}

void buildElevationGrid(const TerrainMap& map, const ElevationGridConfig& gc, const EdgeDetectorConfig& ec,
                        const Eigen::Vector3d& robot, double yaw, ElevationGrid& grid) {
  extractElevation(map, gc, robot, yaw, ec.radius, grid);
  computeEdges(ec, grid);
  cropMargin(ec.radius, grid);
}

}  // namespace hexapod_perception
