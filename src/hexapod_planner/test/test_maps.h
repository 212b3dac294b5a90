// Shared synthetic inputs and checks for the planner's unit tests.
#pragma once

#include "hexapod_planner/ndci_costmap.h"
#include "hexapod_planner/synthetic_terrain.h"

#include <hexapod_description/validation.h>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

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

/// Expects @p f to throw hexapod_description::ParameterError whose message contains each of @p parts
/// (the parameter's name, its value, the allowed range).
template <typename F>
void expectParameterError(F f, std::initializer_list<const char*> parts) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const hexapod_description::ParameterError& e) {
    const std::string what = e.what();
    for (const char* part : parts) EXPECT_NE(what.find(part), std::string::npos) << what;
  }
}

}  // namespace test
}  // namespace hexapod_planner
