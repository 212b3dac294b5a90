// The shared core: stance IK (checked by forward kinematics through the URDF's own joint transforms), the
// grid (bilinear lookup checked by hand-computed values), the validation helper and percentile().
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

#include "hexapod_description/grid.h"
#include "hexapod_description/robot_description.h"
#include "hexapod_description/statistics.h"
#include "hexapod_description/validation.h"

using namespace hexapod_description;

namespace {
const std::string kDir = HEXAPOD_DESCRIPTION_DIR;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Foot centre in base_link through the URDF chain (joint origin, then rotation about its axis).
Eigen::Vector3d footFk(const Leg& leg, const Eigen::Vector3d& q) {
  Eigen::Isometry3d t = leg.base_to_hip;
  for (int k = 0; k < 3; ++k) t = t * leg.joints[k].origin * Eigen::AngleAxisd(q[k], leg.joints[k].axis);
  return (t * leg.shank_to_foot).translation();
}
}  // namespace

TEST(StanceIk, PutsEveryFootWhereAskedKneeUp) {
  const auto robot = loadRobotDescription(kDir + "/urdf/hexapod.urdf", kDir + "/config/robot.yaml");
  for (double reach : {0.20, 0.24, 0.28}) {
    for (double depth : {0.18, 0.23}) {
      const Eigen::VectorXd q = stanceJointPositions(robot, reach, depth);
      ASSERT_EQ(q.size(), robot.numJoints());
      for (const auto& leg : robot.legs) {
        const Eigen::Vector3d qi = q.segment<3>(3 * leg.index);
        const Eigen::Vector3d d = footFk(leg, qi) - leg.hip_position;
        EXPECT_NEAR(d.head<2>().norm(), reach, 1e-9) << leg.name;
        EXPECT_NEAR(d.z(), -depth, 1e-9) << leg.name;
        EXPECT_EQ(qi[0], 0.0);
        // knee up: the knee (shank joint) lies above the hip-foot line
        Eigen::Isometry3d t = leg.base_to_hip;
        for (int k = 0; k < 2; ++k) t = t * leg.joints[k].origin * Eigen::AngleAxisd(qi[k], leg.joints[k].axis);
        const Eigen::Vector3d knee = (t * leg.joints[2].origin).translation() - leg.hip_position;
        EXPECT_GT(knee.z(), d.z() * knee.head<2>().norm() / d.head<2>().norm()) << leg.name;
      }
    }
  }
  EXPECT_THROW(stanceJointPositions(robot, 2.0, 0.23), DescriptionError);
}

TEST(Grid, CellOfAndCentreFollowTheMessageConvention) {
  GridGeometry g;  // a resolution exact in binary, so the border cases are exact
  g.resolution = 0.25;
  g.origin = {1.0, -0.5};
  g.rows = 4;
  g.cols = 3;
  int i = -1, j = -1;
  ASSERT_TRUE(g.cellOf({1.6, -0.2}, i, j));
  EXPECT_EQ(i, 2);
  EXPECT_EQ(j, 1);
  EXPECT_EQ(g.index(i, j), 7u);  // row-major: i*cols + j
  EXPECT_DOUBLE_EQ(g.cellCenter(2, 1).x(), 1.625);
  EXPECT_DOUBLE_EQ(g.cellCenter(2, 1).y(), -0.125);
  EXPECT_FALSE(g.cellOf({0.99, 0.0}, i, j));
  EXPECT_FALSE(g.cellOf({2.0, -0.2}, i, j));  // the upper border is exclusive
  EXPECT_TRUE(g.cellOf({1.0, -0.5}, i, j));   // the lower one inclusive
  EXPECT_FALSE(g.cellOf({kNaN, 0.0}, i, j));
  EXPECT_TRUE(g.contains({1.0, -0.5}));
  EXPECT_FALSE(g.contains({2.0, -0.5}));
}

TEST(Grid, BilinearMatchesHandComputedValuesAndDropsUnknownCorners) {
  GridGeometry g;
  g.resolution = 1.0;
  g.rows = 2;
  g.cols = 2;
  // value(i, j) = layer[i*cols + j]: (0,0)=0, (0,1)=1, (1,0)=2, (1,1)=3, cell centres at 0.5 and 1.5
  GridLayer layer(g, std::vector<float>{0.f, 1.f, 2.f, 3.f});
  EXPECT_NEAR(layer.interpolate({1.0, 1.0}), 1.5, 1e-12);   // centre of the four
  EXPECT_NEAR(layer.interpolate({0.75, 1.25}), 2 * 0.25 + 0.75, 1e-12);  // linear data 2 tu + tv, tu = .25, tv = .75
  EXPECT_NEAR(layer.interpolate({0.1, 0.1}), 0.0, 1e-12);   // clamped to the corner cell
  EXPECT_TRUE(std::isnan(layer.interpolate({2.0, 1.0})));  // outside
  layer.at(1, 1) = std::numeric_limits<float>::quiet_NaN();
  // weights (0.25 each) of the known three renormalised: (0 + 1 + 2) / 3
  EXPECT_NEAR(layer.interpolate({1.0, 1.0}), 1.0, 1e-12);
  EXPECT_NEAR(nearestValue(g, layer.data(), {1.2, 0.2}), 2.0, 1e-12);
  EXPECT_TRUE(std::isnan(nearestValue(g, layer.data(), {1.2, 1.2})));
  for (float& v : layer.data()) v = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(std::isnan(layer.interpolate({1.0, 1.0})));
}

TEST(Grid, ValidateNamesTheField) {
  GridGeometry g;
  g.rows = 0;
  g.cols = 3;
  try {
    g.validate("elevation_grid");
    FAIL() << "rows = 0 accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.name(), "elevation_grid.rows");
    EXPECT_EQ(e.value(), "0");
  }
  EXPECT_THROW(GridLayer(GridGeometry{0.02, {0, 0}, 2, 2}, std::vector<float>(3)), ParameterError);
}

TEST(Validation, MessagesNameParameterValueAndRange) {
  try {
    validation::requireRange("controller.max_vx", 5.0, 0.0, 0.5, "m/s");
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_STREQ(e.what(), "controller.max_vx = 5 is out of range: allowed [0, 0.5] m/s");
  }
  EXPECT_NO_THROW(validation::requireRange("a", 0.5, 0.0, 0.5));
  EXPECT_THROW(validation::requireRange("a", kNaN, 0.0, 0.5), ParameterError);
  EXPECT_THROW(validation::requireRangeOpenLow("a", 0.0, 0.0, 1.0), ParameterError);
  EXPECT_THROW(validation::requirePositive("a", std::numeric_limits<double>::infinity()), ParameterError);
  EXPECT_THROW(validation::requireOneOf("solver", "newton", {"lbfgs", "lm"}), ParameterError);
  EXPECT_NO_THROW(validation::requireOneOf("solver", "lm", {"lbfgs", "lm"}));
  EXPECT_THROW(validation::requireOrdered("band_min", 0.2, "band_max", 0.1), ParameterError);
}

TEST(Statistics, PercentileIsTheNearestRankOrderStatistic) {
  std::vector<double> v;
  for (int k = 100; k >= 0; --k) v.push_back(k);  // 0..100, unsorted
  EXPECT_EQ(percentile(v, 0.5), 50.0);
  EXPECT_EQ(percentile(v, 0.99), 99.0);
  EXPECT_EQ(percentile(v, 0.0), 0.0);
  EXPECT_EQ(percentile(v, 1.0), 100.0);
  EXPECT_EQ(percentile({1.0, 2.0}, 0.5), 2.0);  // rank round(0.5) = 1
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
}
