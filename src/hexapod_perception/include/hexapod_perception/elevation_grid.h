#pragma once
/// @file elevation_grid.h
/// @brief Robot-centric elevation grid ("heightmap", 100x50 cells of 2 cm in paper Section 3.2) read
///        from the TerrainMap's column index, and the height-difference (edge) map computed from it.
///
/// The grid is hexapod_description::TerrainGrid (its GridGeometry holds the convention: axis-aligned
/// in the map frame, row i along x, row-major, NaN = unknown). The origin is snapped to multiples of
/// the resolution so a cell is the same world square whatever the robot's position.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include <hexapod_description/grid.h>
#include <hexapod_description/validation.h>
#include "hexapod_perception/terrain_map.h"

namespace hexapod_perception {

/// Window and height band of the elevation grid.
struct ElevationGridConfig {
  int rows = 100;             ///< cells along x (paper: 100)
  int cols = 50;              ///< cells along y (paper: 50)
  double resolution = 0.02;   ///< cell edge [m]; an integer multiple of the map resolution
  double offset_ahead = 0.3;  ///< window centre ahead of base_link along its heading [m]
  double band_min = -0.5;     ///< lowest accepted terrain height relative to base_link [m]
  double band_max = 0.2;     ///< highest accepted terrain height relative to base_link [m]
  /// Throws hexapod_description::ParameterError naming the first bad parameter; map_resolution checks the multiple.
  void validate(double map_resolution) const;
};

/// Height-difference detector.
struct EdgeDetectorConfig {
  /// Neighbourhood radius in cells: edge(i,j) = max |h(n) - h(i,j)| over the (2r+1)^2 square.
  int radius = 1;
  void validate() const;
};

/// One extracted grid with both layers: the stack's one grid type (hexapod_description/grid.h), the
/// content of hexapod_msgs/ElevationMap.
using ElevationGrid = hexapod_description::TerrainGrid;

/// Lower corner of the window centred `offset_ahead` ahead of `robot` (heading `yaw` [rad]),
/// snapped to the cell lattice (multiples of the resolution).
void windowOrigin(const ElevationGridConfig& config, const Eigen::Vector3d& robot, double yaw,
                  double& origin_x, double& origin_y);

/// Highest occupied voxel per cell within robot.z + [band_min, band_max], from the column index:
/// O(rows*cols*k^2) hash look-ups for k = grid/map resolution, independent of the tree's size.
/// Fills `grid.elevation` for a window with `margin` extra cells on every side (used by the edge
/// detector so border cells get a full neighbourhood); grid.rows/cols include the margin.
void extractElevation(const TerrainMap& map, const ElevationGridConfig& config,
                      const Eigen::Vector3d& robot, double yaw, int margin, ElevationGrid& grid);

/// Height-difference map (the paper's "edge detection"): morphological gradient
/// edge(i,j) = max_{n in N(i,j)} |h(n) - h(i,j)| over the (2r+1)^2 neighbourhood, NaN if the cell or
/// any neighbour is unknown or outside the grid. Writes grid.edge.
void computeEdges(const EdgeDetectorConfig& config, ElevationGrid& grid);

/// Removes `margin` cells on every side (both layers), shifting the origin.
void cropMargin(int margin, ElevationGrid& grid);

/// extractElevation with a margin of config.radius, computeEdges, cropMargin: the published grid.
void buildElevationGrid(const TerrainMap& map, const ElevationGridConfig& grid_config,
                        const EdgeDetectorConfig& edge_config, const Eigen::Vector3d& robot,
                        double yaw, ElevationGrid& grid);

}  // namespace hexapod_perception
