#include "hexapod_perception/ros/map_registry.h"

#include <ros/node_handle.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <map>
#include <stdexcept>

namespace hexapod_perception {
namespace ros_layer {

std::shared_ptr<SharedMap> acquireSharedMap(const std::string& name, const TerrainMapConfig& config) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<SharedMap>> maps;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = maps[name];
  if (auto existing = slot.lock()) {
    if (std::abs(existing->map.resolution() - config.resolution) > 1e-12)
      throw std::invalid_argument("shared map '" + name + "' exists with resolution " +
                                  std::to_string(existing->map.resolution()) + " != " +
                                  std::to_string(config.resolution));
    return existing;
  }
  auto created = std::make_shared<SharedMap>(config);
  slot = created;
  return created;
}

namespace {
/// The buffer with its listener, which must not outlive it.
struct TfHolder {
  explicit TfHolder(ros::NodeHandle& nh) : buffer(ros::Duration(10.0)), listener(buffer, nh, true) {}
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener;
};
}  // namespace

std::shared_ptr<tf2_ros::Buffer> acquireTfBuffer(ros::NodeHandle& nh) {
  static std::mutex mutex;
  static std::weak_ptr<TfHolder> holder;
  std::lock_guard<std::mutex> lock(mutex);
  auto h = holder.lock();
  if (!h) {
    h = std::make_shared<TfHolder>(nh);
    holder = h;
  }
  return std::shared_ptr<tf2_ros::Buffer>(h, &h->buffer);  // aliasing: keeps the listener alive too
}

}  // namespace ros_layer
}  // namespace hexapod_perception
