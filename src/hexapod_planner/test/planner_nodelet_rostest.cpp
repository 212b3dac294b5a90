// rostest of FootholdPlannerNodelet: a synthetic ElevationMap with one known edge (a 0.12 m step at
// x = 0) and FootholdRequests; the plan must echo the step, stay in the box, move the foot off the edge
// and equal the core library's answer on the same input; without a (fresh) map: STATUS_NO_MAP and the
// preplanned footholds.
#include "hexapod_planner/foothold_optimizer.h"
#include "hexapod_planner/ndci_costmap.h"
#include "hexapod_planner/ros/conversions.h"
#include "hexapod_planner/ros/params.h"
#include "hexapod_planner/synthetic_terrain.h"

#include <hexapod_description/ros/grid_conversions.h>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <hexapod_description/ros/rostest_main.h>
#include <gtest/gtest.h>
#include <hexapod_msgs/ElevationMap.h>
#include <hexapod_msgs/FootholdPlan.h>
#include <hexapod_msgs/FootholdRequest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <mutex>

namespace hexapod_planner {
namespace {

class PlannerNodeletTest : public ::testing::Test {
 protected:
  void SetUp() override {
    request_pub_ = nh_.advertise<hexapod_msgs::FootholdRequest>("foothold_request", 10);
    map_pub_ = nh_.advertise<hexapod_msgs::ElevationMap>("elevation_map", 1, true);
    plan_sub_ = nh_.subscribe("foothold_plan", 10, &PlannerNodeletTest::onPlan, this);
    costmap_sub_ = nh_.subscribe<nav_msgs::OccupancyGrid>("planner/costmap", 1, [this](const nav_msgs::OccupancyGrid::ConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      costmap_ = m;
    });
    marker_sub_ = nh_.subscribe<visualization_msgs::MarkerArray>("planner/footholds", 10,
                                                                 [this](const visualization_msgs::MarkerArray::ConstPtr& m) {
                                                                   std::lock_guard<std::mutex> lock(mutex_);
                                                                   markers_ = m;
                                                                 });
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
    // Wait until every connection is up, so the nodelet sees our rviz subscriptions before the map.
    while ((request_pub_.getNumSubscribers() == 0 || plan_sub_.getNumPublishers() == 0 ||
            costmap_sub_.getNumPublishers() == 0 || marker_sub_.getNumPublishers() == 0) &&
           ros::WallTime::now() < deadline) {
      ros::WallDuration(0.05).sleep();
    }
    ASSERT_GT(request_pub_.getNumSubscribers(), 0u) << "the planner nodelet did not subscribe /foothold_request";
  }

  void onPlan(const hexapod_msgs::FootholdPlan::ConstPtr& plan) {
    std::lock_guard<std::mutex> lock(mutex_);
    plans_.push_back(plan);
  }

  /// Publishes @p request (re-sending every 0.5 s) until a plan for its step arrives that satisfies
  /// @p accept; returns it (null on timeout).
  template <typename Accept>
  hexapod_msgs::FootholdPlan::ConstPtr solve(const hexapod_msgs::FootholdRequest& request, Accept accept) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(15.0);
    ros::WallTime resend;
    while (ros::WallTime::now() < deadline) {
      if (ros::WallTime::now() >= resend) {
        request_pub_.publish(request);
        resend = ros::WallTime::now() + ros::WallDuration(0.5);
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const auto& plan : plans_) {
          if (plan->step_id == request.step_id && accept(*plan)) return plan;
        }
      }
      ros::WallDuration(0.01).sleep();
    }
    return nullptr;
  }

  static hexapod_msgs::ElevationMap stepMap(const ros::Time& stamp) {
    GridGeometry g;
    g.resolution = 0.02;
    g.rows = 100;
    g.cols = 50;
    g.origin = {-1.0, -0.5};
    TerrainBox box;
    box.center = {0.5, 0.0};  // x in [0, 1]: a 0.12 m step at x = 0 across the whole map
    box.length = 1.0;
    box.width = 2.0;
    const GridLayer elevation = makeBoxElevation(g, {box});
    const GridLayer edge = edgeMapFromElevation(elevation);
    hexapod_description::TerrainGrid grid;
    grid.geometry = g;
    grid.elevation = elevation.data();
    grid.edge = edge.data();
    hexapod_msgs::ElevationMap map;
    hexapod_description::toMessage(grid, map);
    map.header.stamp = stamp;
    map.header.frame_id = "odom";
    map.edge[5 * 50 + 7] = NAN;  // an unknown cell far from the feet
    return map;
  }

  static hexapod_msgs::FootholdRequest tripodRequest(std::uint32_t step, const ros::Time& stamp) {
    hexapod_msgs::FootholdRequest r;
    r.header.stamp = stamp;
    r.header.frame_id = "odom";
    r.step_id = step;
    r.swing_group = hexapod_msgs::FootholdRequest::GROUP_A;
    r.legs = {0, 2, 4};
    geometry_msgs::Point p;
    p.x = -0.006;  // on the edge, on the low side
    p.y = 0.0;
    p.z = 0.0;
    r.preplanned.push_back(p);
    p.x = -0.6;
    p.y = -0.3;
    r.preplanned.push_back(p);
    p.x = -0.6;
    p.y = 0.3;
    r.preplanned.push_back(p);
    r.max_adjustment = 0.0;  // planner default
    r.deadline = 0.05;
    return r;
  }

  ros::NodeHandle nh_;
  ros::Publisher request_pub_, map_pub_;
  ros::Subscriber plan_sub_, costmap_sub_, marker_sub_;
  nav_msgs::OccupancyGrid::ConstPtr costmap_;
  visualization_msgs::MarkerArray::ConstPtr markers_;
  std::mutex mutex_;
  std::vector<hexapod_msgs::FootholdPlan::ConstPtr> plans_;
};

// Runs first (gtest keeps the file order): no map has been published yet.
TEST_F(PlannerNodeletTest, WithoutMapReturnsNoMapAndPreplanned) {
  const hexapod_msgs::FootholdRequest request = tripodRequest(7, ros::Time::now());
  const hexapod_msgs::FootholdPlan::ConstPtr plan = solve(request, [](const hexapod_msgs::FootholdPlan&) { return true; });
  ASSERT_TRUE(plan) << "no plan received";
  EXPECT_EQ(plan->status, hexapod_msgs::FootholdPlan::STATUS_NO_MAP) << plan->status_text;
  ASSERT_EQ(plan->footholds.size(), request.preplanned.size());
  for (std::size_t i = 0; i < request.preplanned.size(); ++i) {
    EXPECT_EQ(plan->footholds[i].x, request.preplanned[i].x);
    EXPECT_EQ(plan->footholds[i].y, request.preplanned[i].y);
    EXPECT_EQ(plan->footholds[i].z, request.preplanned[i].z);
  }
  EXPECT_EQ(plan->legs, request.legs);
}

TEST_F(PlannerNodeletTest, MovesTheFootOffTheEdgeAndEqualsTheCoreLibrary) {
  const ros::Time stamp = ros::Time::now();
  const hexapod_msgs::ElevationMap map = stepMap(stamp);
  map_pub_.publish(map);
  const hexapod_msgs::FootholdRequest request = tripodRequest(42, stamp + ros::Duration(0.1));
  const hexapod_msgs::FootholdPlan::ConstPtr plan =
      solve(request, [](const hexapod_msgs::FootholdPlan& p) { return p.status != hexapod_msgs::FootholdPlan::STATUS_NO_MAP; });
  ASSERT_TRUE(plan) << "no plan with a map received";
  EXPECT_EQ(plan->step_id, 42u);
  EXPECT_EQ(plan->swing_group, request.swing_group);
  EXPECT_EQ(plan->legs, request.legs);
  EXPECT_EQ(plan->header.stamp, request.header.stamp);
  EXPECT_EQ(plan->status, hexapod_msgs::FootholdPlan::STATUS_OK) << plan->status_text;
  ASSERT_EQ(plan->footholds.size(), 3u);

  // The nodelet's parameters (from its private namespace) give the core configuration.
  std::string planner_ns = "/foothold_planner";
  ros::NodeHandle("~").getParam("planner_ns", planner_ns);
  const ros_layer::PlannerParams params = ros_layer::loadPlannerParams(ros::NodeHandle(planner_ns));
  const double lim = params.optimizer.max_adjustment;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LE(std::abs(plan->footholds[i].x - request.preplanned[i].x), lim + 1e-12);
    EXPECT_LE(std::abs(plan->footholds[i].y - request.preplanned[i].y), lim + 1e-12);
  }
  // Foot 0 leaves the edge towards the low side (-x) and ends on the ground (z = 0).
  EXPECT_LT(plan->footholds[0].x, request.preplanned[0].x - 0.02);
  EXPECT_NEAR(plan->footholds[0].y, 0.0, params.optimizer.x_tolerance);
  EXPECT_NEAR(plan->footholds[0].z, 0.0, 1e-6);
  EXPECT_LT(plan->cost_after, 0.2 * plan->cost_before);

  // The core library on the same input.
  const ros_layer::MapLayers layers = ros_layer::layersFromMsg(map);
  const GridLayer& elevation = layers.elevation;
  const NdciCostmap costmap(layers.edge, params.ndci);
  FootholdOptimizer optimizer(params.optimizer);
  const FootholdResult core = optimizer.solve(costmap, &elevation, ros_layer::preplannedFromMsg(request), request.max_adjustment);
  EXPECT_EQ(static_cast<int>(core.status), plan->status);
  EXPECT_NEAR(core.cost_after, plan->cost_after, 1e-12);
  EXPECT_NEAR(core.cost_before, plan->cost_before, 1e-12);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(core.footholds[i].x(), plan->footholds[i].x, 1e-12);
    EXPECT_NEAR(core.footholds[i].y(), plan->footholds[i].y, 1e-12);
    EXPECT_NEAR(core.footholds[i].z(), plan->footholds[i].z, 1e-12);
  }
  EXPECT_EQ(plan->solver, toString(params.optimizer.solver));

  // rviz views: the costmap on the map grid (edge cells high, flat ground 0) and the markers.
  {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(5.0);
    while (ros::WallTime::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        // The latest markers may still be those of a NO_MAP plan sent before the map arrived.
        if (costmap_ && markers_ && markers_->markers.size() == 3 && !markers_->markers[1].points.empty() &&
            std::abs(markers_->markers[1].points[0].x - plan->footholds[0].x) < 1e-12)
          break;
      }
      ros::WallDuration(0.02).sleep();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ASSERT_TRUE(costmap_) << "no /planner/costmap although subscribed";
    EXPECT_EQ(costmap_->info.width, 100u);
    EXPECT_EQ(costmap_->info.height, 50u);
    EXPECT_NEAR(costmap_->info.origin.position.x, -1.0, 1e-9);
    ASSERT_EQ(costmap_->data.size(), 5000u);
    // Cell (i = 49, j = 25) is on the step (x in [-0.02, 0)); (10, 25) is flat ground far away.
    const double j_edge = costmap.evaluate(GridGeometry(costmap.geometry()).cellCenter(49, 25));
    EXPECT_EQ(costmap_->data[25 * 100 + 49], std::lround(std::min(1.0, j_edge / params.costmap_scale) * 100));
    EXPECT_GT(costmap_->data[25 * 100 + 49], 20);
    EXPECT_EQ(costmap_->data[25 * 100 + 10], 0);
    ASSERT_TRUE(markers_) << "no /planner/footholds although subscribed";
    ASSERT_EQ(markers_->markers.size(), 3u);
    EXPECT_EQ(markers_->markers[0].points.size(), 3u);  // preplanned
    EXPECT_NEAR(markers_->markers[1].points[0].x, plan->footholds[0].x, 1e-12);  // optimised
  }

  // A request much newer than the map (older than map_timeout): no map, preplanned footholds.
  const hexapod_msgs::FootholdRequest late = tripodRequest(43, stamp + ros::Duration(params.map_timeout + 5.0));
  const hexapod_msgs::FootholdPlan::ConstPtr stale = solve(late, [](const hexapod_msgs::FootholdPlan&) { return true; });
  ASSERT_TRUE(stale);
  EXPECT_EQ(stale->status, hexapod_msgs::FootholdPlan::STATUS_NO_MAP) << stale->status_text;
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(stale->footholds[i].x, late.preplanned[i].x);
}

// Runs after the tests above: the planner has a map and has served plans.
TEST_F(PlannerNodeletTest, DiagnosticsReportPlansServedAndStatusCounts) {
  diagnostic_msgs::DiagnosticStatus found;
  bool have = false;
  std::mutex m;
  ros::Subscriber sub = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& array) {
        for (const auto& status : array->status) {
          if (status.name.find("foothold planner") == std::string::npos) continue;
          std::lock_guard<std::mutex> lock(m);
          found = status;
          have = true;
        }
      });
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10.0);
  while (ros::WallTime::now() < deadline) {
    {
      std::lock_guard<std::mutex> lock(m);
      if (have) break;
    }
    ros::WallDuration(0.05).sleep();
  }
  std::lock_guard<std::mutex> lock(m);
  ASSERT_TRUE(have) << "no foothold planner status on /diagnostics";
  EXPECT_EQ(found.level, diagnostic_msgs::DiagnosticStatus::OK) << found.message;  // a map is there
  auto value = [&](const std::string& key) {
    for (const auto& kv : found.values)
      if (kv.key == key) return std::stod(kv.value);
    ADD_FAILURE() << "no key '" << key << "'";
    return -1.0;
  };
  std::size_t ok = 0, no_map = 0;  // over every test before this one (one nodelet for the whole file)
  for (const auto& kv : found.values) {
    if (kv.key == "status ok") ok = static_cast<std::size_t>(std::stod(kv.value));
    if (kv.key == "status no_map") no_map = static_cast<std::size_t>(std::stod(kv.value));
  }
  // The tests above got an OK plan and two NO_MAP plans (before the map, stale map), at least once each.
  EXPECT_GE(ok, 1u);
  EXPECT_GE(no_map, 2u);
  EXPECT_GE(value("plans served"), double(ok + no_map));
  EXPECT_GT(value("mean solve time [us]"), 0.0);
  EXPECT_GE(value("max solve time [us]"), value("mean solve time [us]"));
}

TEST(PlannerParams, ValidationNamesParameterValueAndRange) {
  ros::NodeHandle bad("/bad_planner_params");
  bad.setParam("max_adjustment", -0.25);
  try {
    ros_layer::loadPlannerParams(bad);
    FAIL() << "no exception";
  } catch (const hexapod_description::ParameterError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("max_adjustment"), std::string::npos) << what;
    EXPECT_NE(what.find("-0.25"), std::string::npos) << what;
  }
  bad.setParam("max_adjustment", 0.05);
  bad.setParam("solver", std::string("newton"));
  EXPECT_THROW(ros_layer::loadPlannerParams(bad), hexapod_description::ParameterError);
  bad.setParam("solver", std::string("grid"));  // the grid search is the tests' oracle, not a production solver
  try {
    ros_layer::loadPlannerParams(bad);
    FAIL() << "no exception";
  } catch (const hexapod_description::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("solver"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("{lbfgs, lm}"), std::string::npos) << e.what();
  }
  bad.setParam("solver", std::string("lm"));
  bad.setParam("map_timeout", 0.0);
  try {
    ros_layer::loadPlannerParams(bad);
    FAIL() << "no exception";
  } catch (const hexapod_description::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("map_timeout"), std::string::npos) << e.what();
  }
  bad.setParam("map_timeout", 2.0);
  const ros_layer::PlannerParams ok = ros_layer::loadPlannerParams(bad);
  EXPECT_EQ(ok.optimizer.solver, SolverType::kLm);
  EXPECT_DOUBLE_EQ(ok.optimizer.max_adjustment, 0.05);
  EXPECT_DOUBLE_EQ(ok.map_timeout, 2.0);
  bad.deleteParam("");
}

}  // namespace
}  // namespace hexapod_planner

int main(int argc, char** argv) { return hexapod_description::runRostest(argc, argv, "planner_nodelet_rostest"); }
