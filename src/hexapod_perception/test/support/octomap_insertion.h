#pragma once
/// @file octomap_insertion.h
/// @brief The reference insertions the clipped carve (TerrainMap's production insertion) is checked
///        against in the tests and measured against in the bench: OctoMap's own
///        OcTree::insertPointCloud, one ray per point ("full_rays", octomap_server's behaviour) or one
///        ray per distinct end voxel ("discretized"), with the occupancy transitions mirrored into the
///        column index. Same sensor model, box, band and crop as TerrainMap; only integrate() differs.
#include <memory>
#include <string>

#include <octomap/octomap.h>

#include <hexapod_description/validation.h>

#include "hexapod_perception/terrain_map.h"

namespace hexapod_perception {
namespace test {

class OctomapInsertionMap : public TerrainMap {
 public:
  OctomapInsertionMap(const TerrainMapConfig& config, bool discretize)
      : TerrainMap(config), discretize_(discretize) {
    mutableTree().enableChangeDetection(true);
  }

 protected:
  void integrate(const Cloud& points, const Eigen::Vector3f& sensor_origin, const Box3& box,
                 InsertStats& stats) override {
    BoundedOcTree& tree = mutableTree();
    ColumnIndex& columns = mutableColumns();
    scan_.clear();
    scan_.reserve(points.size());
    for (const auto& p : points)
      if (box.contains(p.getVector3fMap())) scan_.push_back(p.x, p.y, p.z);
    const octomap::point3d origin(sensor_origin.x(), sensor_origin.y(), sensor_origin.z());
    tree.resetChangeDetection();
    if (config().carve_free_space) {
      tree.insertPointCloud(scan_, origin, config().max_range, /*lazy_eval=*/false, discretize_);
    } else {
      for (const auto& p : scan_) tree.updateNode(p, true);
    }
    // Mirror the occupancy transitions into the column index.
    for (auto it = tree.changedKeysBegin(); it != tree.changedKeysEnd(); ++it) {
      const octomap::OcTreeKey& k = it->first;
      const octomap::OcTreeNode* n = tree.search(k);
      if (n != nullptr && tree.isNodeOccupied(n))
        columns.insertIfAbsent(k[0], k[1], k[2], static_cast<float>(tree.keyToCoord(k[2])));
      else
        columns.remove(k[0], k[1], k[2]);
      ++stats.free_voxels;
    }
    const float gain = static_cast<float>(config().height_gain);
    for (const auto& p : scan_) {
      const octomap::OcTreeKey k = tree.coordToKey(p);
      const octomap::OcTreeNode* n = tree.search(k);
      if (n != nullptr && tree.isNodeOccupied(n)) columns.upsert(k[0], k[1], k[2], p.z(), gain);
    }
    stats.occupied_voxels = scan_.size();
  }

 private:
  bool discretize_;
  octomap::Pointcloud scan_;
};

/// "clipped_carve" (TerrainMap itself), "full_rays" or "discretized" (OctomapInsertionMap);
/// throws hexapod_description::ParameterError otherwise.
inline std::unique_ptr<TerrainMap> makeTerrainMap(const std::string& insertion, const TerrainMapConfig& config) {
  hexapod_description::validation::requireOneOf("insertion", insertion, {"clipped_carve", "full_rays", "discretized"});
  if (insertion == "clipped_carve") return std::make_unique<TerrainMap>(config);
  return std::make_unique<OctomapInsertionMap>(config, insertion == "discretized");
}

}  // namespace test
}  // namespace hexapod_perception
