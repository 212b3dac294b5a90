#include "hexapod_perception/elevation_mapper.h"

#include <chrono>
#include <cmath>

namespace hexapod_perception {

namespace validation = hexapod_description::validation;
using hexapod_description::ParameterError;

void ElevationMapperConfig::validate() const {
  map.validate();
  filter.validate();
  grid.validate(map.resolution);
  edge.validate();
  if (filter.voxel_size != 0.0 && std::abs(filter.voxel_size - map.resolution) > 1e-9)
    throw ParameterError("cloud_filter.voxel_size", validation::toText(filter.voxel_size),
                      "0 (off) or equal to terrain_map.resolution = " + validation::toText(map.resolution));
  // The map must hold the grid's band (nothing outside the map band is ever inserted).
  if (grid.band_min < map.band_min || grid.band_max > map.band_max)
    throw ParameterError("elevation_grid.band_min/band_max",
                      "[" + validation::toText(grid.band_min) + ", " + validation::toText(grid.band_max) + "]",
                      "inside terrain_map.band_min/band_max");
}

namespace {
const ElevationMapperConfig& validated(const ElevationMapperConfig& c) {
  c.validate();
  return c;
}
}  // namespace

ElevationMapper::ElevationMapper(const ElevationMapperConfig& config)
    : config_(validated(config)), filter_(config_.filter), map_(config_.map) {}

FusionStats ElevationMapper::insert(const Cloud& cloud, const Eigen::Isometry3f& map_T_sensor,
                                    const RobotPose& robot, const std::vector<SelfCapsule>& self) {
  std::lock_guard<std::mutex> inserting(insert_mutex_);
  FusionStats s;
  const Eigen::Vector3f robot_f = robot.position.cast<float>();
  // keepBox() depends on the configuration only, so the filter runs outside the map lock.
  const auto t0 = std::chrono::steady_clock::now();
  filter_.setSelfCapsules(self);
  s.counts = filter_.apply(cloud, map_T_sensor, map_.keepBox(robot_f), filtered_);
  s.filter_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::unique_lock<std::shared_mutex> lock(map_mutex_);
  s.insert = map_.insert(filtered_, map_T_sensor.translation(), robot_f);
  latest_ = robot;
  has_data_ = true;
  return s;
}

ElevationGrid ElevationMapper::extract(const RobotPose& robot) const {
  ElevationGrid grid;
  std::shared_lock<std::shared_mutex> lock(map_mutex_);
  buildElevationGrid(map_, config_.grid, config_.edge, robot.position, robot.yaw, grid);
  return grid;
}

bool ElevationMapper::latestPose(RobotPose& robot) const {
  std::shared_lock<std::shared_mutex> lock(map_mutex_);
  robot = latest_;
  return has_data_;
}

double ElevationMapper::maintain() {
  std::unique_lock<std::shared_mutex> lock(map_mutex_);
  if (!has_data_) return 0.0;
  return map_.maintain(latest_.position.cast<float>());
}

void ElevationMapper::clear() {
  std::unique_lock<std::shared_mutex> lock(map_mutex_);
  map_.clear();
}

MapSize ElevationMapper::size() const {
  std::shared_lock<std::shared_mutex> lock(map_mutex_);
  return {map_.tree().size(), map_.memoryBytes()};
}

}  // namespace hexapod_perception
