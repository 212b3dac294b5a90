// Tests of the ROS layer's pure functions (no master needed): message <-> core conversions and the
// parameter loader's validation messages.
#include "hexapod_planner/ros/conversions.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hexapod_planner {
namespace {

hexapod_msgs::ElevationMap smallMap() {
  hexapod_msgs::ElevationMap m;
  m.resolution = 0.05;
  m.rows = 3;
  m.cols = 2;
  m.origin.x = 1.0;
  m.origin.y = -2.0;
  m.elevation = {0.f, 1.f, 2.f, 3.f, 4.f, NAN};
  m.edge = {0.f, 0.f, 0.f, 0.1f, 0.f, 0.f};
  return m;
}

TEST(Conversions, LayerFollowsTheMessageConvention) {
  const hexapod_msgs::ElevationMap m = smallMap();
  const GridLayer layer = ros_layer::layersFromMsg(m).elevation;
  EXPECT_EQ(layer.rows(), 3);
  EXPECT_EQ(layer.cols(), 2);
  EXPECT_EQ(layer.at(1, 1), 3.f);  // value(i, j) = layer[i * cols + j]
  EXPECT_TRUE(std::isnan(layer.at(2, 1)));
  // Cell (i, j) covers x in [origin.x + i r, ...), y in [origin.y + j r, ...).
  EXPECT_NEAR(layer.geometry().cellCenter(2, 1).x(), 1.0 + 2.5 * 0.05, 1e-12);
  EXPECT_NEAR(layer.geometry().cellCenter(2, 1).y(), -2.0 + 1.5 * 0.05, 1e-12);
}

TEST(Conversions, RejectsInconsistentMaps) {
  hexapod_msgs::ElevationMap m = smallMap();
  m.edge.pop_back();
  EXPECT_THROW(ros_layer::layersFromMsg(m), std::invalid_argument);
  m = smallMap();
  m.resolution = 0.0;
  EXPECT_THROW(ros_layer::layersFromMsg(m), std::invalid_argument);
  m = smallMap();
  m.rows = 0;
  m.elevation.clear();
  EXPECT_THROW(ros_layer::layersFromMsg(m), std::invalid_argument);
}

TEST(Conversions, MapWithoutEdgeLayerReadsAsUnknownEdges) {
  hexapod_msgs::ElevationMap m = smallMap();
  m.edge.clear();
  const ros_layer::MapLayers layers = ros_layer::layersFromMsg(m);
  ASSERT_EQ(layers.edge.data().size(), 6u);
  for (float v : layers.edge.data()) EXPECT_TRUE(std::isnan(v));
  EXPECT_EQ(layers.elevation.at(1, 1), 3.f);
}

TEST(Conversions, PlanEchoesTheRequest) {
  hexapod_msgs::FootholdRequest req;
  req.header.stamp = ros::Time(12.5);
  req.header.frame_id = "odom";
  req.step_id = 9;
  req.swing_group = hexapod_msgs::FootholdRequest::GROUP_B;
  req.legs = {1, 3, 5};
  req.preplanned.resize(3);
  req.preplanned[1].x = 0.3;
  FootholdResult res;
  res.footholds = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  res.status = FootholdStatus::kMaxIterations;
  res.status_text = "limit";
  res.solver = SolverType::kLm;
  res.cost_before = 0.5;
  res.cost_after = 0.25;
  res.iterations = 17;
  res.solve_time = 1e-5;
  const hexapod_msgs::FootholdPlan plan = ros_layer::planFromResult(req, res);
  EXPECT_EQ(plan.header.stamp, req.header.stamp);
  EXPECT_EQ(plan.step_id, 9u);
  EXPECT_EQ(plan.swing_group, hexapod_msgs::FootholdRequest::GROUP_B);
  EXPECT_EQ(plan.legs, req.legs);
  EXPECT_EQ(plan.preplanned[1].x, 0.3);
  EXPECT_EQ(plan.footholds[2].y, 8.0);
  EXPECT_EQ(plan.status, hexapod_msgs::FootholdPlan::STATUS_MAX_ITERATIONS);
  EXPECT_EQ(plan.solver, "lm");
  EXPECT_EQ(plan.iterations, 17u);
  const hexapod_msgs::FootholdPlan fallback = ros_layer::fallbackPlan(req, FootholdStatus::kNoMap, "no map", "lbfgs");
  EXPECT_EQ(fallback.status, hexapod_msgs::FootholdPlan::STATUS_NO_MAP);
  ASSERT_EQ(fallback.footholds.size(), 3u);
  EXPECT_EQ(fallback.footholds[1].x, 0.3);
}

TEST(Conversions, PreplannedFromRequest) {
  hexapod_msgs::FootholdRequest req;
  req.preplanned.resize(2);
  req.preplanned[1].x = 1.0;
  req.preplanned[1].y = 2.0;
  req.preplanned[1].z = 3.0;
  const auto feet = ros_layer::preplannedFromMsg(req);
  ASSERT_EQ(feet.size(), 2u);
  EXPECT_EQ(feet[1], Eigen::Vector3d(1, 2, 3));
}

}  // namespace
}  // namespace hexapod_planner
