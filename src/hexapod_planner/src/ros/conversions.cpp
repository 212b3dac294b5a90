#include "hexapod_planner/ros/conversions.h"

#include <sstream>
#include <stdexcept>

namespace hexapod_planner {
namespace ros_layer {

GridGeometry geometryFromMsg(const hexapod_msgs::ElevationMap& map) {
  GridGeometry g;
  g.resolution = map.resolution;
  g.origin = {map.origin.x, map.origin.y};
  g.rows = static_cast<int>(map.rows);
  g.cols = static_cast<int>(map.cols);
  g.validate();
  return g;
}

GridLayer layerFromMsg(const hexapod_msgs::ElevationMap& map, const std::vector<float>& layer,
                       const char* layer_name) {
  const GridGeometry g = geometryFromMsg(map);
  if (layer.size() != static_cast<std::size_t>(g.rows) * g.cols) {
    std::ostringstream s;
    s << "ElevationMap layer '" << layer_name << "' has " << layer.size() << " values, expected rows*cols = "
      << static_cast<std::size_t>(g.rows) * g.cols;
    throw std::invalid_argument(s.str());
  }
  return GridLayer(g, layer);
}

std::vector<Eigen::Vector3d> preplannedFromMsg(const hexapod_msgs::FootholdRequest& request) {
  std::vector<Eigen::Vector3d> feet;
  feet.reserve(request.preplanned.size());
  for (const geometry_msgs::Point& p : request.preplanned) feet.emplace_back(p.x, p.y, p.z);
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
  plan.footholds.resize(result.footholds.size());
  for (std::size_t i = 0; i < result.footholds.size(); ++i) {
    plan.footholds[i].x = result.footholds[i].x();
    plan.footholds[i].y = result.footholds[i].y();
    plan.footholds[i].z = result.footholds[i].z();
  }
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
