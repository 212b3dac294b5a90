// Internal (not installed): triangulation shared by the Bullet world, the Embree camera scene and
// the height export, so all three see the same surface.
#pragma once

#include <hexapod_sim/terrain.h>

#include <Eigen/Core>

#include <vector>

namespace hexapod_sim {
namespace detail {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< counter-clockwise seen from outside
};

/// The 12 triangles of a box in odom.
void appendBox(const TerrainBox& box, TriangleMesh* mesh);
/// The surface (2 triangles per cell, diagonal (i,j)-(i+1,j+1)) and skirts down to base_z.
void appendHeightmap(const TerrainHeightmap& hm, TriangleMesh* mesh);
/// Height of a heightmap's surface at (x, y), NaN outside its footprint.
double heightmapHeightAt(const TerrainHeightmap& hm, double x, double y);
/// Top z of a vertical ray from above hitting the box at (x, y), NaN if it misses.
double boxTopAt(const TerrainBox& box, double x, double y);

}  // namespace detail
}  // namespace hexapod_sim
