#include "hexapod_planner/ros/conversions.h"

#include <hexapod_description/ros/grid_conversions.h>
#include <tf2_eigen/tf2_eigen.h>

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace hexapod_planner {
namespace ros_layer {

MapLayers layersFromMsg(const hexapod_msgs::ElevationMap& map) {
  hexapod_description::TerrainGrid grid;
  std::string error;
  if (!hexapod_description::fromMessage(map, grid, &error)) throw std::invalid_argument("ElevationMap: " + error);
  return {GridLayer(grid.geometry, std::move(grid.elevation)), GridLayer(grid.geometry, std::move(grid.edge))};
}

std::vector<Eigen::Vector3d> preplannedFromMsg(const hexapod_msgs::FootholdRequest& request) {
  std::vector<Eigen::Vector3d> feet(request.preplanned.size());
  for (std::size_t i = 0; i < feet.size(); ++i) tf2::fromMsg(request.preplanned[i], feet[i]);
  return feet;
}

namespace {
hexapod_msgs::FootholdPlan echo(const hexapod_msgs::FootholdRequest& request) {
  hexapod_msgs::FootholdPlan plan;
  plan.header.stamp = request.header.stamp;
  plan.header.frame_id = request.header.frame_id.empty() ? "odom" : request.header.frame_id;
  plan.step_id = request.step_id;
  plan.swing_group = request.swing_group;
  plan.legs = request.legs;
  plan.preplanned = request.preplanned;
  return plan;
}
}  // namespace

hexapod_msgs::FootholdPlan planFromResult(const hexapod_msgs::FootholdRequest& request, const FootholdResult& result) {
  hexapod_msgs::FootholdPlan plan = echo(request);
  plan.footholds.reserve(result.footholds.size());
  for (const Eigen::Vector3d& p : result.footholds) plan.footholds.push_back(tf2::toMsg(p));
  plan.cost_before = result.cost_before;
  plan.cost_after = result.cost_after;
  plan.status = static_cast<std::uint8_t>(result.status);
  plan.status_text = result.status_text;
  plan.solver = toString(result.solver);
  plan.iterations = static_cast<std::uint32_t>(std::max(0, result.iterations));
  plan.solve_time = result.solve_time;
  return plan;
}

hexapod_msgs::FootholdPlan fallbackPlan(const hexapod_msgs::FootholdRequest& request, FootholdStatus status, const std::string& text,
                          const std::string& solver) {
  hexapod_msgs::FootholdPlan plan = echo(request);
  plan.footholds = request.preplanned;
  plan.status = static_cast<std::uint8_t>(status);
  plan.status_text = text;
  plan.solver = solver;
  return plan;
}

}  // namespace ros_layer
}  // namespace hexapod_planner
