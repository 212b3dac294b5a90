// FootholdPlannerNodelet: thin ROS layer over the planner core. Keeps the latest /elevation_map
// (ConstPtr) with its NDCI costmap, answers each /foothold_request with a /foothold_plan (Eq. 9-11
// against the latest map), and publishes rviz views (/planner/costmap, /planner/footholds) only when
// someone listens. Reports plans served, status counts and solve times on /diagnostics
// (diagnostic_updater).
#include <hexapod_description/ros/nodelet_init.h>
#include "hexapod_planner/foothold_optimizer.h"
#include "hexapod_planner/ndci_costmap.h"
#include "hexapod_planner/ros/conversions.h"
#include "hexapod_planner/ros/params.h"

#include <diagnostic_updater/diagnostic_updater.h>
#include <hexapod_msgs/ElevationMap.h>
#include <hexapod_msgs/FootholdPlan.h>
#include <hexapod_msgs/FootholdRequest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>

namespace hexapod_planner {

class FootholdPlannerNodelet : public nodelet::Nodelet {
 private:
  /// The latest map and what the core built from it (immutable once published to the callbacks).
  struct MapState {
    hexapod_msgs::ElevationMap::ConstPtr msg;
    GridLayer elevation;
    std::unique_ptr<NdciCostmap> costmap;
  };

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    hexapod_description::initNodelet(getName(), [&] {
      params_ = ros_layer::loadPlannerParams(pnh);
      optimizer_ = std::make_unique<FootholdOptimizer>(params_.optimizer);
    });
    diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
    diagnostics_->setHardwareID("none");
    diagnostics_->add("foothold planner", this, &FootholdPlannerNodelet::diagnose);
    diagnostics_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    plan_pub_ = nh.advertise<hexapod_msgs::FootholdPlan>("foothold_plan", 10);
    costmap_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("planner/costmap", 1, true);
    marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("planner/footholds", 1);
    map_sub_ = nh.subscribe("elevation_map", 1, &FootholdPlannerNodelet::onMap, this);
    request_sub_ = nh.subscribe("foothold_request", 10, &FootholdPlannerNodelet::onRequest, this);
    NODELET_INFO("foothold planner: solver %s, alpha %.3g beta %.3g gamma %.3g, dh_lim %.3f m, sigma %.2f x %.2f cells",
                 toString(params_.optimizer.solver).c_str(), params_.optimizer.alpha, params_.optimizer.beta,
                 params_.optimizer.gamma, params_.optimizer.max_adjustment, params_.ndci.sigma_x_cells,
                 params_.ndci.sigma_y_cells);
  }

  void onMap(const hexapod_msgs::ElevationMap::ConstPtr& msg) {
    auto state = std::make_shared<MapState>();
    try {
      state->msg = msg;
      ros_layer::MapLayers layers = ros_layer::layersFromMsg(*msg);
      state->costmap = std::make_unique<NdciCostmap>(layers.edge, params_.ndci);
      state->elevation = std::move(layers.elevation);
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "ignoring elevation map: %s", e.what());
      return;
    }
    {
      std::lock_guard<std::mutex> lock(map_mutex_);
      map_ = state;
    }
    if (costmap_pub_.getNumSubscribers() > 0) publishCostmap(*state);
  }

  std::shared_ptr<const MapState> latestMap() {
    std::lock_guard<std::mutex> lock(map_mutex_);
    return map_;
  }

  void onRequest(const hexapod_msgs::FootholdRequest::ConstPtr& request) {
    const std::string solver = toString(params_.optimizer.solver);
    const std::shared_ptr<const MapState> map = latestMap();
    hexapod_msgs::FootholdPlan plan;
    if (!request->legs.empty() && request->legs.size() != request->preplanned.size()) {
      plan = ros_layer::fallbackPlan(*request, FootholdStatus::kSolverFailed, "legs and preplanned differ in size", solver);
    } else if (!map) {
      plan = ros_layer::fallbackPlan(*request, FootholdStatus::kNoMap, "no elevation map received", solver);
    } else {
      const ros::Time reference = request->header.stamp.isZero() ? ros::Time::now() : request->header.stamp;
      const double age = (reference - map->msg->header.stamp).toSec();
      const std::string& map_frame = map->msg->header.frame_id;
      const std::string& request_frame = request->header.frame_id;
      if (age > params_.map_timeout) {
        plan = ros_layer::fallbackPlan(*request, FootholdStatus::kNoMap, "elevation map is stale (" + std::to_string(age) + " s old)", solver);
      } else if (!map_frame.empty() && !request_frame.empty() && map_frame != request_frame) {
        plan = ros_layer::fallbackPlan(*request, FootholdStatus::kNoMap,
                                       "map frame '" + map_frame + "' differs from request frame '" + request_frame + "'", solver);
      } else {
        FootholdResult result;
        {
          std::lock_guard<std::mutex> lock(solve_mutex_);  // the optimizer reuses its solver objects
          result = optimizer_->solve(*map->costmap, &map->elevation, ros_layer::preplannedFromMsg(*request),
                                     request->max_adjustment);
        }
        plan = ros_layer::planFromResult(*request, result);
      }
    }
    record(plan);
    if (plan.status != hexapod_msgs::FootholdPlan::STATUS_OK && plan.status != hexapod_msgs::FootholdPlan::STATUS_MAX_ITERATIONS) {
      NODELET_WARN_THROTTLE(2.0, "step %u: %s (preplanned footholds used)", plan.step_id, plan.status_text.c_str());
    }
    plan_pub_.publish(plan);
    if (marker_pub_.getNumSubscribers() > 0) publishMarkers(plan, map.get());
  }

  /// Counts a served plan for /diagnostics.
  void record(const hexapod_msgs::FootholdPlan& plan) {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++plans_served_;
    if (plan.status < status_counts_.size()) ++status_counts_[plan.status];
    if (plan.status == hexapod_msgs::FootholdPlan::STATUS_OK || plan.status == hexapod_msgs::FootholdPlan::STATUS_MAX_ITERATIONS) {
      ++solves_;
      solve_time_sum_ += plan.solve_time;
      solve_time_max_ = std::max(solve_time_max_, plan.solve_time);
    }
  }

  /// /diagnostics: plans served, per-status counts, mean and max solve time; WARN while there is no map.
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
    const bool have_map = static_cast<bool>(latestMap());
    std::lock_guard<std::mutex> lock(stats_mutex_);
    static const char* const kStatusNames[] = {"ok", "max_iterations", "no_map", "solver_failed", "out_of_map"};
    if (have_map)
      status.summary(diagnostic_msgs::DiagnosticStatus::OK, "planning");
    else
      status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no elevation map received");
    status.add("solver", toString(params_.optimizer.solver));
    status.add("plans served", plans_served_);
    for (std::size_t k = 0; k < status_counts_.size(); ++k) status.add(std::string("status ") + kStatusNames[k], status_counts_[k]);
    status.add("mean solve time [us]", solves_ ? 1e6 * solve_time_sum_ / solves_ : 0.0);
    status.add("max solve time [us]", 1e6 * solve_time_max_);
  }

  /// The NDCI costmap sampled at the map's cell centres, J / costmap_scale as occupancy 0..100.
  void publishCostmap(const MapState& state) {
    const GridGeometry& g = state.costmap->geometry();
    nav_msgs::OccupancyGrid grid;
    grid.header = state.msg->header;
    grid.info.map_load_time = state.msg->header.stamp;
    grid.info.resolution = static_cast<float>(g.resolution);
    grid.info.width = static_cast<std::uint32_t>(g.rows);   // OccupancyGrid x = our rows (along x)
    grid.info.height = static_cast<std::uint32_t>(g.cols);  // OccupancyGrid y = our columns (along y)
    grid.info.origin.position.x = g.origin.x();
    grid.info.origin.position.y = g.origin.y();
    grid.info.origin.orientation.w = 1.0;
    grid.data.resize(static_cast<std::size_t>(g.rows) * g.cols);
    for (int i = 0; i < g.rows; ++i) {
      for (int j = 0; j < g.cols; ++j) {
        const double j_value = state.costmap->evaluate(g.cellCenter(i, j));
        grid.data[static_cast<std::size_t>(j) * g.rows + i] =
            static_cast<std::int8_t>(std::clamp(std::lround(100.0 * j_value / params_.costmap_scale), 0L, 100L));
      }
    }
    costmap_pub_.publish(grid);
  }

  /// Preplanned (orange) and optimised (green, red if still on an edge) footholds with connecting lines.
  void publishMarkers(const hexapod_msgs::FootholdPlan& plan, const MapState* map) {
    visualization_msgs::MarkerArray array;
    auto make = [&](int id, const char* ns, int type, double r, double g, double b) {
      visualization_msgs::Marker m;
      m.header = plan.header;
      m.ns = ns;
      m.id = id;
      m.type = type;
      m.action = visualization_msgs::Marker::ADD;
      m.pose.orientation.w = 1.0;
      m.scale.x = m.scale.y = m.scale.z = type == visualization_msgs::Marker::LINE_LIST ? 0.005 : 0.03;
      m.color.r = r;
      m.color.g = g;
      m.color.b = b;
      m.color.a = 1.0;
      m.lifetime = ros::Duration(2.0);
      return m;
    };
    visualization_msgs::Marker pre = make(0, "preplanned", visualization_msgs::Marker::SPHERE_LIST, 1.0, 0.5, 0.0);
    visualization_msgs::Marker opt = make(1, "optimised", visualization_msgs::Marker::SPHERE_LIST, 0.0, 0.8, 0.0);
    visualization_msgs::Marker lines = make(2, "adjustment", visualization_msgs::Marker::LINE_LIST, 1.0, 1.0, 1.0);
    for (std::size_t i = 0; i < plan.footholds.size() && i < plan.preplanned.size(); ++i) {
      pre.points.push_back(plan.preplanned[i]);
      opt.points.push_back(plan.footholds[i]);
      std_msgs::ColorRGBA c = opt.color;
      if (map && map->costmap->evaluate(Eigen::Vector2d(plan.footholds[i].x, plan.footholds[i].y)) >
                     params_.edge_marker_threshold) {
        c.r = 1.0;
        c.g = 0.0;
      }
      opt.colors.push_back(c);
      lines.points.push_back(plan.preplanned[i]);
      lines.points.push_back(plan.footholds[i]);
    }
    array.markers = {pre, opt, lines};
    marker_pub_.publish(array);
  }

  ros_layer::PlannerParams params_;
  std::unique_ptr<FootholdOptimizer> optimizer_;
  std::mutex map_mutex_, solve_mutex_, stats_mutex_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer diagnostics_timer_;
  unsigned long plans_served_ = 0, solves_ = 0;
  std::array<unsigned long, 5> status_counts_{};  // indexed by FootholdPlan::STATUS_*
  double solve_time_sum_ = 0.0, solve_time_max_ = 0.0;  // [s] over the OK / MAX_ITERATIONS plans
  std::shared_ptr<const MapState> map_;
  ros::Publisher plan_pub_, costmap_pub_, marker_pub_;
  ros::Subscriber map_sub_, request_sub_;
};

}  // namespace hexapod_planner

PLUGINLIB_EXPORT_CLASS(hexapod_planner::FootholdPlannerNodelet, nodelet::Nodelet)
