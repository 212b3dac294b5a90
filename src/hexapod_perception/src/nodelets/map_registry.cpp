#include "hexapod_perception/ros/map_registry.h"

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

}  // namespace ros_layer
}  // namespace hexapod_perception
