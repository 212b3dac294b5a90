/**
 * @file conversions.h
 * @brief Message <-> core conversions for the planner (ElevationMap -> GridLayers through
 *        hexapod_description's one grid conversion, request -> footholds, result -> FootholdPlan).
 */
#pragma once

#include "hexapod_planner/foothold_optimizer.h"
#include "hexapod_planner/ndci_costmap.h"

#include <hexapod_msgs/ElevationMap.h>
#include <hexapod_msgs/FootholdPlan.h>
#include <hexapod_msgs/FootholdRequest.h>

#include <string>
#include <vector>

namespace hexapod_planner {
namespace ros_layer {

static_assert(static_cast<int>(FootholdStatus::kOk) == hexapod_msgs::FootholdPlan::STATUS_OK, "status codes differ from the .msg");
static_assert(static_cast<int>(FootholdStatus::kMaxIterations) == hexapod_msgs::FootholdPlan::STATUS_MAX_ITERATIONS, "status codes");
static_assert(static_cast<int>(FootholdStatus::kNoMap) == hexapod_msgs::FootholdPlan::STATUS_NO_MAP, "status codes");
static_assert(static_cast<int>(FootholdStatus::kSolverFailed) == hexapod_msgs::FootholdPlan::STATUS_SOLVER_FAILED, "status codes");
static_assert(static_cast<int>(FootholdStatus::kOutOfMap) == hexapod_msgs::FootholdPlan::STATUS_OUT_OF_MAP, "status codes");

/// The two layers of an ElevationMap the planner uses, on the map's geometry.
struct MapLayers {
  GridLayer elevation;  ///< terrain height [m] (footholds' z), NaN unknown
  GridLayer edge;       ///< height difference [m] (the NDCI costmap's input), NaN unknown; all unknown if the .msg has none
};

/// @p map read with hexapod_description::fromMessage (the stack's one message <-> grid conversion).
/// Throws std::invalid_argument with hexapod_description::checkMessage's reason if it is not a valid grid.
MapLayers layersFromMsg(const hexapod_msgs::ElevationMap& map);

/// The request's preplanned footholds p_pre,i.
std::vector<Eigen::Vector3d> preplannedFromMsg(const hexapod_msgs::FootholdRequest& request);

/// A plan echoing @p request (step id, group, legs, preplanned) with @p result's footholds and status.
hexapod_msgs::FootholdPlan planFromResult(const hexapod_msgs::FootholdRequest& request, const FootholdResult& result);

/// A plan that keeps the preplanned footholds with @p status and @p text (no map, invalid request...).
hexapod_msgs::FootholdPlan fallbackPlan(const hexapod_msgs::FootholdRequest& request, FootholdStatus status, const std::string& text,
                          const std::string& solver);

}  // namespace ros_layer
}  // namespace hexapod_planner
