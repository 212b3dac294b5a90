// The nodelet's PointCloud2 -> Cloud unpacking: every layout a hostile or broken publisher can send is
// rejected with a reason before anything reads the buffer, and a valid cloud (also an organised one, with
// extra fields) is read point for point.
#include "hexapod_perception/ros/cloud_conversions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using hexapod_perception::Cloud;
using hexapod_perception::ros_layer::checkCloud;
using hexapod_perception::ros_layer::fromMessage;

namespace {
/// A width x height cloud of float32 x, y, z at offsets 0, 4, 8 in points of `step` bytes; point k is
/// (k, 2k, -k) and the padding bytes are 0xAB.
sensor_msgs::PointCloud2 cloud(uint32_t width, uint32_t height, uint32_t step = 16) {
  sensor_msgs::PointCloud2 m;
  m.width = width;
  m.height = height;
  m.point_step = step;
  m.row_step = width * step;
  const char* names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    sensor_msgs::PointField f;
    f.name = names[a];
    f.offset = 4 * a;
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    m.fields.push_back(f);
  }
  m.data.assign(static_cast<size_t>(m.row_step) * height, 0xAB);
  for (uint32_t k = 0; k < width * height; ++k) {
    const float xyz[3] = {float(k), 2.0f * k, -float(k)};
    std::memcpy(&m.data[k * step], xyz, sizeof xyz);
  }
  return m;
}
}  // namespace

TEST(CloudConversions, ReadsEveryPointOfAValidOrganisedCloud) {
  const auto m = cloud(7, 3);
  ASSERT_EQ(checkCloud(m), "");
  Cloud c;
  fromMessage(m, c);
  ASSERT_EQ(c.size(), 21u);
  for (size_t k = 0; k < c.size(); ++k) {
    EXPECT_EQ(c[k].x, float(k));
    EXPECT_EQ(c[k].y, 2.0f * k);
    EXPECT_EQ(c[k].z, -float(k));
  }
  EXPECT_EQ(checkCloud(cloud(0, 0)), "");  // an empty cloud is valid (and reads as empty)
}

TEST(CloudConversions, RejectsLayoutsThatWouldReadOutsideTheBuffer) {
  auto zero_step = cloud(4, 1);
  zero_step.point_step = 0;  // the probe that once crashed the stack: no data, point_step 0
  zero_step.row_step = 0;
  zero_step.data.clear();
  EXPECT_NE(checkCloud(zero_step), "");

  auto offset = cloud(4, 1);
  offset.fields[2].offset = 14;  // z would straddle the point's end
  EXPECT_NE(checkCloud(offset).find("offset"), std::string::npos) << checkCloud(offset);

  auto truncated = cloud(4, 2);
  truncated.data.resize(truncated.data.size() - 1);
  EXPECT_NE(checkCloud(truncated).find("truncated"), std::string::npos);

  auto rows = cloud(4, 2);
  rows.row_step = 4;  // rows overlapping each other
  EXPECT_NE(checkCloud(rows).find("row_step"), std::string::npos);

  auto huge = cloud(4, 1);
  huge.width = 1u << 31;  // claims far more points than the buffer holds
  EXPECT_NE(checkCloud(huge), "");

  auto big_endian = cloud(4, 1);
  big_endian.is_bigendian = true;
  EXPECT_NE(checkCloud(big_endian), "");

  auto no_z = cloud(4, 1);
  no_z.fields.pop_back();
  EXPECT_NE(checkCloud(no_z).find("field z"), std::string::npos);

  auto doubles = cloud(4, 1);
  doubles.fields[0].datatype = sensor_msgs::PointField::FLOAT64;
  EXPECT_NE(checkCloud(doubles).find("field x"), std::string::npos);
}
