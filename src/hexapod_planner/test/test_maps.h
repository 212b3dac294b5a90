// Shared synthetic inputs for the planner's unit tests.
#pragma once

#include "hexapod_planner/grid_layer.h"
#include "hexapod_planner/synthetic_terrain.h"

#include <Eigen/Core>

#include <cmath>
#include <random>
#include <vector>

namespace hexapod_planner {
namespace test {

/// 100 x 50 cells of 2 cm at the origin (the paper's map size).
inline GridGeometry paperGeometry() {
  GridGeometry g;
  g.resolution = 0.02;
  g.origin = {0.0, 0.0};
  g.rows = 100;
  g.cols = 50;
  return g;
}

/// A strips map built from a few 0.12 m boxes: elevation, then edge = max |height difference| to the
/// 8 neighbours.
struct StripsMap {
  GridLayer elevation;
  GridLayer edge;
};
inline StripsMap stripsMap() {
  const GridGeometry g = paperGeometry();
  std::vector<TerrainBox> boxes(4);
  boxes[0].center = {0.40, 0.50}; boxes[0].length = 0.20; boxes[0].width = 1.2;
  boxes[1].center = {0.85, 0.45}; boxes[1].length = 0.18; boxes[1].width = 0.8; boxes[1].yaw = 0.2;
  boxes[2].center = {1.30, 0.55}; boxes[2].length = 0.22; boxes[2].width = 1.0; boxes[2].yaw = -0.15;
  boxes[3].center = {1.72, 0.50}; boxes[3].length = 0.20; boxes[3].width = 1.2;
  StripsMap m;
  m.elevation = makeBoxElevation(g, boxes);
  m.edge = edgeMapFromElevation(m.elevation);
  return m;
}

/// Nominal tripod footholds (the launch convention's stance: foot 0.24 m from the hip along the leg's
/// mounting direction) for a body at @p body with yaw @p yaw; group 0 = legs {0, 2, 4}, 1 = {1, 3, 5}.
inline std::vector<Eigen::Vector3d> tripodFootholds(const Eigen::Vector2d& body, double yaw, int group) {
  static const double legs[6][3] = {{0.22, -0.10, -M_PI / 4}, {0.00, -0.14, -M_PI / 2}, {-0.22, -0.10, -3 * M_PI / 4},
                                    {-0.22, 0.10, 3 * M_PI / 4}, {0.00, 0.14, M_PI / 2}, {0.22, 0.10, M_PI / 4}};
  std::vector<Eigen::Vector3d> feet;
  for (int k = group; k < 6; k += 2) {
    const Eigen::Vector2d local(legs[k][0] + 0.24 * std::cos(legs[k][2]), legs[k][1] + 0.24 * std::sin(legs[k][2]));
    const Eigen::Vector2d world = body + Eigen::Vector2d(std::cos(yaw) * local.x() - std::sin(yaw) * local.y(),
                                                         std::sin(yaw) * local.x() + std::cos(yaw) * local.y());
    feet.emplace_back(world.x(), world.y(), 0.0);
  }
  return feet;
}

/// A random tripod inside @p g with every foot's box (+-margin) inside the map.
inline std::vector<Eigen::Vector3d> randomTripod(const GridGeometry& g, std::mt19937& rng, double margin) {
  std::uniform_real_distribution<double> ux(g.origin.x(), g.origin.x() + g.rows * g.resolution);
  std::uniform_real_distribution<double> uy(g.origin.y(), g.origin.y() + g.cols * g.resolution);
  std::uniform_real_distribution<double> uyaw(-0.3, 0.3);
  while (true) {
    const auto feet = tripodFootholds({ux(rng), uy(rng)}, uyaw(rng), static_cast<int>(rng() % 2));
    bool inside = true;
    for (const auto& p : feet) {
      for (double dx : {-margin, margin}) {
        for (double dy : {-margin, margin}) {
          if (!g.contains(p.head<2>() + Eigen::Vector2d(dx, dy))) inside = false;
        }
      }
    }
    if (inside) return feet;
  }
}

}  // namespace test
}  // namespace hexapod_planner
