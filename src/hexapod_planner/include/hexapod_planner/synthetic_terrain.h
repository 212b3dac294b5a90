/**
 * @file synthetic_terrain.h
 * @brief Synthetic elevation maps (boxes, the paper's strips) and an edge (height-difference) map, for
 *        tests and benchmarks of the planner without perception. No ROS in this header.
 */
#pragma once

#include "hexapod_planner/ndci_costmap.h"

#include <cstdint>
#include <random>
#include <vector>

namespace hexapod_planner {

/// An upright box on flat ground: footprint a rectangle of size (length, width) centred at @c center,
/// rotated by @c yaw about z; top at @c height.
struct TerrainBox {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< [m]
  double length = 0.2;                               ///< extent along the box's own x axis [m]
  double width = 1.0;                                ///< extent along the box's own y axis [m]
  double yaw = 0.0;                                  ///< [rad]
  double height = 0.12;                              ///< [m]
};

/// Elevation layer: ground at 0, each cell the maximum height of the boxes containing its centre.
GridLayer makeBoxElevation(const GridGeometry& geometry, const std::vector<TerrainBox>& boxes);

/**
 * @brief Edge (height-difference) layer: for each cell the maximum |h_ij - h_kl| over its 8 neighbours
 *        (Section 3.2's edge detection). Unknown (NaN) if the cell itself is unknown; unknown neighbours
 *        and neighbours outside the map are skipped.
 */
GridLayer edgeMapFromElevation(const GridLayer& elevation);

/**
 * @brief The paper's Section 6 terrain: irregularly placed strips about 0.2 m wide and 0.12 m high
 *        across the walking direction (x), with random spacing, width, lateral offset and small yaw.
 * @param geometry grid to cover (e.g. 100 x 50 cells of 0.02 m)
 * @param seed random seed (deterministic)
 * @param max_yaw strips are rotated by a uniform yaw in [-max_yaw, max_yaw] [rad]
 */
std::vector<TerrainBox> makeStrips(const GridGeometry& geometry, std::uint32_t seed, double max_yaw = 0.25);

/// Nominal tripod footholds (the launch convention's stance: foot 0.24 m from the hip along the leg's
/// mounting direction, z = 0) for a body at @p body [m] with yaw @p yaw [rad]; group 0 = legs {0, 2, 4},
/// 1 = {1, 3, 5}. The benchmark's and the tests' requests.
std::vector<Eigen::Vector3d> tripodFootholds(const Eigen::Vector2d& body, double yaw, int group);

/// A random tripod (tripodFootholds at a uniform body position in @p g, yaw in [-0.3, 0.3] rad, random
/// group) with every foot's box (+- @p margin [m]) inside the map.
std::vector<Eigen::Vector3d> randomTripod(const GridGeometry& g, std::mt19937& rng, double margin);

}  // namespace hexapod_planner
