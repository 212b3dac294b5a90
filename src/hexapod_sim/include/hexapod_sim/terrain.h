// ROS-free terrain model of the simulator: primitives in the odom frame, read from YAML files
// (docs/terrain_format.md). Generators (strips, stairs, stepping stones, random blocks, slope) are
// expanded into boxes at load time with a seeded RNG, so a file always yields the same world.
#pragma once

#include "hexapod_description/grid.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexapod_sim {

/// Thrown for a missing or malformed terrain file; the message names the file and the problem.
class TerrainError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A solid box. Sharp terrain (strips, stairs, stones, blocks) is built from boxes, because a
/// heightfield turns a vertical edge into a ramp one cell wide.
struct TerrainBox {
  Eigen::Vector3d size = Eigen::Vector3d::Ones();     ///< edge lengths along the box axes [m]
  Eigen::Vector3d position = Eigen::Vector3d::Zero(); ///< centre in odom [m]
  double yaw = 0.0;    ///< rotation about z [rad]
  double pitch = 0.0;  ///< rotation about the (yawed) y axis [rad], applied after yaw (slopes)
  /// odom <- box frame (R = Rz(yaw) * Ry(pitch)).
  Eigen::Isometry3d pose() const;
};

/// A regular height grid, triangulated (each cell split along its (i,j)-(i+1,j+1) diagonal) and
/// closed by vertical skirts down to `base_z`. Row i runs along x, column j along y (ElevationMap).
struct TerrainHeightmap {
  double resolution = 0.02;                       ///< vertex spacing [m]
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< odom (x, y) of vertex (0, 0) [m]
  double base_z = 0.0;                            ///< bottom of the skirts [m]
  Eigen::MatrixXd heights;                        ///< vertex heights [m], rows along x, cols along y
};

/// The whole world: an optional infinite ground plane plus primitives.
struct Terrain {
  std::string name;             ///< from the file (or the file name)
  std::string source;           ///< file path the terrain came from ("" if built in code)
  bool ground_plane = true;     ///< infinite horizontal plane at ground_z
  double ground_z = 0.0;        ///< [m]
  double friction = -1.0;       ///< ground friction coefficient; < 0: use SimConfig::ground_friction
  std::vector<TerrainBox> boxes;
  std::vector<TerrainHeightmap> heightmaps;
};

/// Loads a terrain YAML file (docs/terrain_format.md); throws TerrainError naming the file.
Terrain loadTerrainFile(const std::string& path);
/// Parses terrain YAML text; `source_name` is used in error messages; relative image paths resolve
/// against `base_dir`.
Terrain parseTerrainYaml(const std::string& yaml_text, const std::string& source_name = "<string>",
                         const std::string& base_dir = ".");
/// A flat ground plane at height z.
Terrain flatTerrain(double z = 0.0);

/// Exports the true height of a terrain over [x_min, x_max) x [y_min, y_max) with cell size `resolution` [m],
/// on the stack's grid (hexapod_description/grid.h, the layout of hexapod_msgs/ElevationMap): value(i, j) is
/// the terrain height at the centre of cell (i, j) (the highest surface hit by a vertical ray from above);
/// NaN where nothing is hit.
hexapod_description::GridLayer exportHeightGrid(const Terrain& terrain, double resolution, double x_min, double x_max, double y_min,
                            double y_max);

/// Height of the highest surface at (x, y) [m] (exact, analytic ray from above); NaN if none.
double terrainHeightAt(const Terrain& terrain, double x, double y);

}  // namespace hexapod_sim
