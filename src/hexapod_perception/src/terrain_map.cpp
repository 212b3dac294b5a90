#include "hexapod_perception/terrain_map.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

namespace hexapod_perception {

namespace validation = hexapod_description::validation;
using hexapod_description::ParameterError;

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// Legal access to OcTreeDataNode::children (protected, friend of OcTreeBaseImpl only): a pointer
/// to a base member formed through a derived class has the base's member-pointer type.
struct ChildrenAccess : octomap::OcTreeNode {
  static constexpr octomap::AbstractOcTreeNode** octomap::OcTreeDataNode<float>::*kChildren =
      &ChildrenAccess::children;
};

std::size_t countNodes(const BoundedOcTree& tree, const octomap::OcTreeNode* node) {
  std::size_t n = 1;
  if (!tree.nodeHasChildren(node)) return n;
  for (unsigned i = 0; i < 8; ++i)
    if (tree.nodeChildExists(node, i)) n += countNodes(tree, tree.getNodeChild(node, i));
  return n;
}
}  // namespace

void TerrainMapConfig::validate() const {
  validation::requireRange("terrain_map.resolution", resolution, 0.005, 0.5);
  validation::requireRange("terrain_map.prob_hit", prob_hit, 0.501, 0.999);
  validation::requireRange("terrain_map.prob_miss", prob_miss, 0.001, 0.499);
  validation::requireRange("terrain_map.clamp_min", clamp_min, 0.001, 0.499);
  validation::requireRange("terrain_map.clamp_max", clamp_max, 0.501, 0.999);
  validation::requireRange("terrain_map.occupancy_threshold", occupancy_threshold, clamp_min, clamp_max);
  validation::requireRange("terrain_map.merge_stop_voxels", merge_stop_voxels, 0, 1000);
  validation::requireRange("terrain_map.carve_interleave", carve_interleave, 1, 16);
  validation::requireRange("terrain_map.max_range", max_range, 0.1, 50.0);
  validation::requireRange("terrain_map.keep_half_size", keep_half_size, 0.5, 20.0);
  validation::requireRange("terrain_map.band_min", band_min, -5.0, 0.0);
  validation::requireRangeOpenLow("terrain_map.band_max", band_max, band_min, 5.0);
  validation::requireRange("terrain_map.crop_distance", crop_distance, 0.01, keep_half_size);
  validation::requireRange("terrain_map.crop_every", crop_every, 1, 100000);
  validation::requireRange("terrain_map.height_gain", height_gain, 0.01, 1.0);
  const double cells = std::pow(2.0 * keep_half_size / resolution, 2) * (band_max - band_min) / resolution;
  if (cells > 64e6)
    throw ParameterError("terrain_map.keep_half_size", validation::toText(keep_half_size),
                      "small enough that the kept box holds <= 64e6 voxels at this resolution and band");
}

// ------------------------------------------------------------------------------------------------
// ColumnIndex

ColumnIndex::ColumnIndex() : slots_(256u * 256u) {}

std::vector<ColumnCell>& ColumnIndex::cellsFor(std::uint16_t kx, std::uint16_t ky) {
  const std::uint32_t key = columnKey(kx, ky);
  Slot& s = slots_[slotIndex(kx, ky)];
  if (s.key == key && !s.cells.empty()) return s.cells;
  if (!overflow_.empty()) {
    auto it = overflow_.find(key);
    if (it != overflow_.end()) return it->second;
  }
  if (s.cells.empty()) {
    // Free slot: the column goes here (the caller adds a cell right away).
    s.key = key;
    ++used_;
    return s.cells;
  }
  return overflow_[key];
}

void ColumnIndex::upsert(std::uint16_t kx, std::uint16_t ky, std::uint16_t kz, float z, float gain) {
  auto& col = cellsFor(kx, ky);
  for (auto& c : col)
    if (c.kz == kz) {
      c.z += gain * (z - c.z);
      return;
    }
  col.push_back({kz, z});
}

void ColumnIndex::insertIfAbsent(std::uint16_t kx, std::uint16_t ky, std::uint16_t kz, float z) {
  auto& col = cellsFor(kx, ky);
  for (const auto& c : col)
    if (c.kz == kz) return;
  col.push_back({kz, z});
}

namespace {
/// Removes kz from col; true if it was there.
bool eraseCell(std::vector<ColumnCell>& col, std::uint16_t kz) {
  for (std::size_t i = 0; i < col.size(); ++i)
    if (col[i].kz == kz) {
      col[i] = col.back();
      col.pop_back();
      return true;
    }
  return false;
}
}  // namespace

void ColumnIndex::remove(std::uint16_t kx, std::uint16_t ky, std::uint16_t kz) {
  const std::uint32_t key = columnKey(kx, ky);
  Slot& s = slots_[slotIndex(kx, ky)];
  if (s.key == key && !s.cells.empty()) {
    if (eraseCell(s.cells, kz) && s.cells.empty()) --used_;
    return;
  }
  if (overflow_.empty()) return;
  auto it = overflow_.find(key);
  if (it == overflow_.end()) return;
  eraseCell(it->second, kz);
  if (it->second.empty()) overflow_.erase(it);
}

void ColumnIndex::cropXY(std::uint16_t kx_min, std::uint16_t kx_max, std::uint16_t ky_min,
                         std::uint16_t ky_max) {
  auto outside = [&](std::uint32_t key) {
    const std::uint16_t kx = static_cast<std::uint16_t>(key >> 16);
    const std::uint16_t ky = static_cast<std::uint16_t>(key & 0xffff);
    return kx < kx_min || kx > kx_max || ky < ky_min || ky > ky_max;
  };
  for (Slot& s : slots_)
    if (!s.cells.empty() && outside(s.key)) {
      s.cells.clear();
      --used_;
    }
  for (auto it = overflow_.begin(); it != overflow_.end();) {
    if (outside(it->first))
      it = overflow_.erase(it);
    else
      ++it;
  }
  // An overflow column whose slot is free again moves into it (keeps look-ups one array access).
  for (auto it = overflow_.begin(); it != overflow_.end();) {
    Slot& s = slots_[slotIndex(static_cast<std::uint16_t>(it->first >> 16), static_cast<std::uint16_t>(it->first & 0xffff))];
    if (s.cells.empty()) {
      s.key = it->first;
      s.cells.swap(it->second);
      ++used_;
      it = overflow_.erase(it);
    } else {
      ++it;
    }
  }
}

void ColumnIndex::clear() {
  for (Slot& s : slots_) s.cells.clear();
  used_ = 0;
  overflow_.clear();
}

std::size_t ColumnIndex::numCells() const {
  std::size_t n = 0;
  for (const Slot& s : slots_) n += s.cells.size();
  for (const auto& kv : overflow_) n += kv.second.size();
  return n;
}

std::size_t ColumnIndex::memoryBytes() const {
  // Slot table + each slot's cells + the overflow's hash nodes (key, vector header, next pointer,
  // cached hash) and bucket pointers.
  std::size_t bytes = slots_.capacity() * sizeof(Slot) + overflow_.bucket_count() * sizeof(void*);
  for (const Slot& s : slots_) bytes += s.cells.capacity() * sizeof(ColumnCell);
  for (const auto& kv : overflow_)
    bytes += sizeof(kv) + 2 * sizeof(void*) + kv.second.capacity() * sizeof(ColumnCell);
  return bytes;
}

// ------------------------------------------------------------------------------------------------
// BoundedOcTree

void BoundedOcTree::updateCached(const octomap::OcTreeKey& key, float delta, PathCache& cache,
                                 bool& was_occupied, bool& is_occupied, float* log_odds) {
  bool root_fresh = false;
  if (root == nullptr) {
    root = new octomap::OcTreeNode();
    ++tree_size;
    size_changed = true;
    root_fresh = true;
    cache.valid = false;
  }
  unsigned start = 0;
  if (cache.valid) {
    const unsigned diff = static_cast<unsigned>((key.k[0] ^ cache.key.k[0]) |
                                                (key.k[1] ^ cache.key.k[1]) |
                                                (key.k[2] ^ cache.key.k[2]));
    if (diff == 0) {
      start = cache.depth;
    } else {
      const unsigned highest = 31u - static_cast<unsigned>(__builtin_clz(diff));  // 0..15
      start = std::min(15u - highest, cache.depth);
    }
  }
  cache.nodes[0] = root;
  bool just_created = root_fresh;  // nodes[d] was created by this call (a new node has no children)
  for (unsigned d = start; d < 16; ++d) {
    octomap::OcTreeNode* node = cache.nodes[d];
    const unsigned pos = octomap::computeChildIdx(key, static_cast<int>(15 - d));
    bool created = false;
    if (!nodeChildExists(node, pos)) {
      if (!nodeHasChildren(node) && !just_created) {
        // Pruned leaf standing for 8^(16-d) equal voxels: nothing to do if already clamped in the
        // update's direction, otherwise split it.
        const float l = node->getLogOdds();
        if ((delta <= 0.f && l <= clamping_thres_min) || (delta >= 0.f && l >= clamping_thres_max)) {
          was_occupied = is_occupied = l >= occ_prob_thres_log;
          if (log_odds) *log_odds = l;
          cache.key = key;
          cache.depth = d;
          cache.valid = true;
          return;
        }
        expandNode(node);
      } else {
        createNodeChild(node, pos);
        created = true;
      }
    }
    just_created = created;
    cache.nodes[d + 1] = getNodeChild(node, pos);
  }
  const bool leaf_created = just_created;
  cache.key = key;
  cache.depth = 16;
  cache.valid = true;
  octomap::OcTreeNode* leaf = cache.nodes[16];
  const float l = leaf->getLogOdds();
  was_occupied = !leaf_created && l >= occ_prob_thres_log;
  if (leaf_created || !((delta <= 0.f && l <= clamping_thres_min) ||
                        (delta >= 0.f && l >= clamping_thres_max)))
    updateNodeLogOdds(leaf, delta);
  is_occupied = leaf->getLogOdds() >= occ_prob_thres_log;
  if (log_odds) *log_odds = leaf->getLogOdds();
}

std::size_t BoundedOcTree::cropXY(std::uint16_t kx_min, std::uint16_t kx_max, std::uint16_t ky_min,
                                  std::uint16_t ky_max) {
  if (root == nullptr) return 0;
  if (!nodeHasChildren(root)) {
    // Empty or fully pruned: the root covers the whole key space, which always straddles the box.
    return 0;
  }
  const std::size_t deleted = cropRecurs(root, 0, 0, 0, kx_min, kx_max, ky_min, ky_max);
  if (!nodeHasChildren(root)) clear();
  return deleted;
}

std::size_t BoundedOcTree::cropRecurs(octomap::OcTreeNode* node, unsigned depth, std::uint16_t x0,
                                      std::uint16_t y0, std::uint16_t kx_min, std::uint16_t kx_max,
                                      std::uint16_t ky_min, std::uint16_t ky_max) {
  std::size_t deleted = 0;
  const unsigned half = 1u << (15 - depth);  // child edge in keys
  for (unsigned i = 0; i < 8; ++i) {
    if (!nodeChildExists(node, i)) continue;
    const unsigned cx0 = x0 + ((i & 1) ? half : 0), cy0 = y0 + ((i & 2) ? half : 0);
    const unsigned cx1 = cx0 + half - 1, cy1 = cy0 + half - 1;
    octomap::OcTreeNode* child = getNodeChild(node, i);
    const bool outside = cx1 < kx_min || cx0 > kx_max || cy1 < ky_min || cy0 > ky_max;
    const bool inside = cx0 >= kx_min && cx1 <= kx_max && cy0 >= ky_min && cy1 <= ky_max;
    if (inside) continue;
    bool remove = outside;
    if (!outside && depth + 1 < 16 && nodeHasChildren(child)) {
      deleted += cropRecurs(child, depth + 1, static_cast<std::uint16_t>(cx0),
                            static_cast<std::uint16_t>(cy0), kx_min, kx_max, ky_min, ky_max);
      remove = !nodeHasChildren(child);  // all its children went: do not leave a fake pruned leaf
    } else if (!outside && depth + 1 < 16) {
      // A pruned leaf straddling the border: expand it so the part outside can go.
      expandNode(child);
      deleted += cropRecurs(child, depth + 1, static_cast<std::uint16_t>(cx0),
                            static_cast<std::uint16_t>(cy0), kx_min, kx_max, ky_min, ky_max);
      remove = !nodeHasChildren(child);
    }
    if (remove) {
      const std::size_t n = countNodes(*this, child);
      deleteNodeRecurs(child);
      (node->*ChildrenAccess::kChildren)[i] = nullptr;
      tree_size -= n;
      deleted += n;
      size_changed = true;
    }
  }
  return deleted;
}

// ------------------------------------------------------------------------------------------------
// TerrainMap

TerrainMap::TerrainMap(const TerrainMapConfig& config) : config_(config), tree_(config.resolution) {
  config_.validate();
  clearFreeCache();
  tree_.setProbHit(config_.prob_hit);
  tree_.setProbMiss(config_.prob_miss);
  tree_.setClampingThresMin(config_.clamp_min);
  tree_.setClampingThresMax(config_.clamp_max);
  tree_.setOccupancyThres(config_.occupancy_threshold);
  hit_log_ = static_cast<float>(octomap::logodds(config_.prob_hit));
  miss_log_ = static_cast<float>(octomap::logodds(config_.prob_miss));
}

Box3 TerrainMap::keepBox(const Eigen::Vector3f& robot) const {
  const float h = static_cast<float>(config_.keep_half_size);
  Box3 b;
  b.min = Eigen::Vector3f(robot.x() - h, robot.y() - h, robot.z() + static_cast<float>(config_.band_min));
  b.max = Eigen::Vector3f(robot.x() + h, robot.y() + h, robot.z() + static_cast<float>(config_.band_max));
  return b;
}

InsertStats TerrainMap::insert(const Cloud& points, const Eigen::Vector3f& sensor_origin,
                               const Eigen::Vector3f& robot) {
  InsertStats stats;
  stats.points = points.size();
  const Box3 box = keepBox(robot);
  const auto t0 = Clock::now();
  if (!points.empty()) {
    integrate(points, sensor_origin, box, stats);
  }
  stats.insert_ms = msSince(t0);
  ++insertions_;
  ++insertions_since_crop_;
  if (!config_.deferred_crop) {
    stats.crop_ms = maintain(robot);
    stats.cropped = stats.crop_ms > 0.0;
  }
  return stats;
}

void TerrainMap::clearFreeCache() {
  // Lazily: every slab is claimed again (and so cleared) before its next use.
  own_x_.fill(kNoOwner);
  own_y_.fill(kNoOwner);
  own_z_.fill(kNoOwner);
}

void TerrainMap::claimSlabs(const octomap::OcTreeKey& k) {
  const unsigned i = k[0] & 255u, j = k[1] & 255u, m = k[2] & 127u;
  if (own_x_[i] != k[0]) {
    // x-slab i: bits (i, *, *), 512 consecutive words.
    std::fill_n(free_bits_.begin() + (static_cast<std::ptrdiff_t>(i) << 9), 512, 0u);
    std::fill_n(occ_bits_.begin() + (static_cast<std::ptrdiff_t>(i) << 9), 512, 0u);
    own_x_[i] = k[0];
  }
  if (own_y_[j] != k[1]) {
    // y-slab j: bits (*, j, *), two words per x.
    for (std::size_t x = 0; x < 256; ++x) {
      const std::size_t w = (x << 9) | (static_cast<std::size_t>(j) << 1);
      free_bits_[w] = free_bits_[w + 1] = 0u;
      occ_bits_[w] = occ_bits_[w + 1] = 0u;
    }
    own_y_[j] = k[1];
  }
  if (own_z_[m] != k[2]) {
    // z-slab m: bit m of every (x, y) (rare: the height band moves with the robot's z).
    const std::uint64_t keep = ~(std::uint64_t{1} << (m & 63u));
    for (std::size_t w = (m >> 6); w < kFreeBitWords; w += 2) {
      free_bits_[w] &= keep;
      occ_bits_[w] &= keep;
    }
    own_z_[m] = k[2];
  }
}

bool TerrainMap::cropDue(const Eigen::Vector3f& robot) const {
  return !cropped_once_ || (robot - last_crop_center_).head<2>().norm() >= config_.crop_distance ||
         insertions_since_crop_ >= static_cast<std::size_t>(config_.crop_every);
}

double TerrainMap::maintain(const Eigen::Vector3f& robot) {
  if (!cropDue(robot)) return 0.0;
  const auto t1 = Clock::now();
  crop(robot);
  return std::max(1e-6, msSince(t1));
}

std::size_t TerrainMap::crop(const Eigen::Vector3f& robot) {
  const Box3 box = keepBox(robot);
  const std::uint16_t kx0 = key(box.min.x()), kx1 = key(box.max.x());
  const std::uint16_t ky0 = key(box.min.y()), ky1 = key(box.max.y());
  const std::size_t deleted = tree_.cropXY(kx0, kx1, ky0, ky1);
  columns_.cropXY(kx0, kx1, ky0, ky1);
  // The bits of deleted leaves must go: the x- and y-slabs owned by keys outside the kept box are
  // released (cleared when next claimed). Inside the box the crop deletes nothing, and pruning
  // merges only equal leaves, so what the bits say stays true there.
  for (std::size_t i = 0; i < 256; ++i) {
    if (own_x_[i] != kNoOwner && (own_x_[i] < kx0 || own_x_[i] > kx1)) own_x_[i] = kNoOwner;
    if (own_y_[i] != kNoOwner && (own_y_[i] < ky0 || own_y_[i] > ky1)) own_y_[i] = kNoOwner;
  }
  if (config_.prune_on_crop) tree_.prune();
  last_crop_center_ = robot;
  cropped_once_ = true;
  insertions_since_crop_ = 0;
  return deleted;
}

void TerrainMap::clear() {
  tree_.clear();
  columns_.clear();
  clearFreeCache();
  cropped_once_ = false;
  insertions_since_crop_ = 0;
}

std::size_t TerrainMap::memoryBytes() const {
  return tree_.memoryUsage() + columns_.memoryBytes() +
         stamp_.capacity() + slot_.capacity() * sizeof(std::uint32_t) +
         hits_.capacity() * sizeof(Hit) + end_keys_.capacity() * sizeof(octomap::OcTreeKey) +
         (free_bits_.capacity() + occ_bits_.capacity()) * sizeof(std::uint64_t);
}

void TerrainMap::integrate(const Cloud& points, const Eigen::Vector3f& sensor_origin, const Box3& box,
                           InsertStats& stats) {
  const double res = config_.resolution;
  const double inv_res = 1.0 / res;
  // 1. End points inside the kept box -> keys; the key box of this cloud's rays.
  end_keys_.clear();
  hits_.clear();
  std::uint16_t lo[3] = {0xffff, 0xffff, 0xffff}, hi[3] = {0, 0, 0};
  auto grow = [&](const octomap::OcTreeKey& k) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], k[a]);
      hi[a] = std::max(hi[a], k[a]);
    }
  };
  for (const auto& p : points) {
    if (!box.contains(p.getVector3fMap())) continue;
    end_keys_.push_back(tree_.coordToKey(p.x, p.y, p.z));
    grow(end_keys_.back());
  }
  if (end_keys_.empty()) return;
  if (config_.carve_free_space) {
    // Every clipped ray lies in the bounding box of its end point and the sensor, clipped to the
    // kept box: grow the carve grid by the sensor's key clamped into the kept box.
    const octomap::OcTreeKey bk0 = tree_.coordToKey(box.min.x(), box.min.y(), box.min.z());
    const octomap::OcTreeKey bk1 = tree_.coordToKey(box.max.x(), box.max.y(), box.max.z());
    const octomap::OcTreeKey ok = tree_.coordToKey(sensor_origin.x(), sensor_origin.y(), sensor_origin.z());
    octomap::OcTreeKey c;
    for (int a = 0; a < 3; ++a) c[a] = std::min(std::max(ok[a], bk0[a]), bk1[a]);
    grow(c);
  }

  // Ray start: the sensor, or where the ray enters the kept box (Liang-Barsky clip).
  const Eigen::Vector3d o = sensor_origin.cast<double>();
  const Eigen::Vector3d bmin = box.min.cast<double>(), bmax = box.max.cast<double>();
  auto clippedStart = [&](const Eigen::Vector3d& e, Eigen::Vector3d& s) -> bool {
    double t0 = 0.0, t1 = 1.0;
    const Eigen::Vector3d d = e - o;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) < 1e-12) {
        if (o[a] < bmin[a] || o[a] > bmax[a]) return false;
        continue;
      }
      double ta = (bmin[a] - o[a]) / d[a], tb = (bmax[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 > t1) return false;
    s = o + std::min(t0 + 1e-9, 1.0) * d;
    return true;
  };
  const std::size_t nx = hi[0] - lo[0] + 1u, ny = hi[1] - lo[1] + 1u, nz = hi[2] - lo[2] + 1u;
  const std::size_t cells = nx * ny * nz;
  if (stamp_.size() < cells) stamp_.resize(cells);
  if (slot_.size() < cells) slot_.resize(cells);
  // One byte per cell (0 untouched, 1 free, 2 hit), cleared per cloud: a quarter of the memory
  // traffic of a generation counter in the ray walk, which is bound by these random accesses.
  std::fill(stamp_.begin(), stamp_.begin() + static_cast<std::ptrdiff_t>(cells), std::uint8_t{0});
  constexpr std::uint8_t kFree = 1, kHit = 2;
  auto index = [&](unsigned x, unsigned y, unsigned z) { return (x * ny + y) * nz + z; };

  // 2. Hits: one per distinct voxel, with the mean height of its points.
  {
    std::size_t i = 0;
    for (const auto& p : points) {
      if (!box.contains(p.getVector3fMap())) continue;
      const octomap::OcTreeKey& k = end_keys_[i++];
      const std::size_t idx = index(k[0] - lo[0], k[1] - lo[1], k[2] - lo[2]);
      if (stamp_[idx] == kHit) {
        Hit& h = hits_[slot_[idx]];
        h.sum += p.getVector3fMap();
        ++h.n;
      } else {
        stamp_[idx] = kHit;
        slot_[idx] = static_cast<std::uint32_t>(hits_.size());
        hits_.push_back({k, p.getVector3fMap(), 1u});
      }
    }
  }
  stats.occupied_voxels = hits_.size();

  // 3. Free space: walk each ray from its end voxel back to its (clipped) start with a 3-D DDA in
  //    voxel units, stamping cells; stop early where it has merged with rays already walked.
  std::size_t steps = 0, free_cells = 0;
  if (config_.carve_free_space) {
    const int merge_stop = config_.merge_stop_voxels;
    Eigen::Vector3d s;
    const std::size_t stride = static_cast<std::size_t>(config_.carve_interleave);
    const unsigned extent[3] = {static_cast<unsigned>(nx), static_cast<unsigned>(ny), static_cast<unsigned>(nz)};
    for (std::size_t r = insertions_ % stride; r < hits_.size(); r += stride) {
      const Hit& h = hits_[r];
      // One ray per distinct end voxel, to the mean of its points (discretised insertion).
      const octomap::OcTreeKey& ek = h.key;
      const Eigen::Vector3d e = (h.sum / static_cast<float>(h.n)).cast<double>();
      if (!clippedStart(e, s)) continue;
      s = s.cwiseMax(bmin).cwiseMin(bmax - Eigen::Vector3d::Constant(1e-6));
      if ((e - o).norm() > config_.max_range) continue;
      // Continuous voxel coordinates relative to the grid's lower corner: key - 32768 = floor(c/res).
      const Eigen::Vector3d base(static_cast<double>(lo[0]) - 32768.0, static_cast<double>(lo[1]) - 32768.0,
                                 static_cast<double>(lo[2]) - 32768.0);
      const Eigen::Vector3d ue = e * inv_res - base, us = s * inv_res - base;
      const Eigen::Vector3d d = us - ue;
      int cell[3] = {ek[0] - lo[0], ek[1] - lo[1], ek[2] - lo[2]};
      const octomap::OcTreeKey sk = tree_.coordToKey(s.x(), s.y(), s.z());
      const int target[3] = {sk[0] - lo[0], sk[1] - lo[1], sk[2] - lo[2]};
      int step[3];
      double t_max[3], t_delta[3];
      for (int a = 0; a < 3; ++a) {
        if (d[a] > 0) {
          step[a] = 1;
          t_max[a] = (cell[a] + 1 - ue[a]) / d[a];
          t_delta[a] = 1.0 / d[a];
        } else if (d[a] < 0) {
          step[a] = -1;
          t_max[a] = (cell[a] - ue[a]) / d[a];
          t_delta[a] = -1.0 / d[a];
        } else {
          step[a] = 0;
          t_max[a] = std::numeric_limits<double>::infinity();
          t_delta[a] = std::numeric_limits<double>::infinity();
        }
      }
      const int max_steps = std::abs(target[0] - cell[0]) + std::abs(target[1] - cell[1]) +
                            std::abs(target[2] - cell[2]);
      int merged = 0;
      // The cell's index in the stamp grid moves with the cell (no multiplication per step).
      std::ptrdiff_t idx = static_cast<std::ptrdiff_t>(index(cell[0], cell[1], cell[2]));
      const std::ptrdiff_t didx[3] = {step[0] * static_cast<std::ptrdiff_t>(ny * nz),
                                      step[1] * static_cast<std::ptrdiff_t>(nz), step[2]};
      for (int n = 0; n < max_steps; ++n) {
        const int a = (t_max[0] < t_max[1]) ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
        if (t_max[a] > 1.0) break;
        cell[a] += step[a];
        t_max[a] += t_delta[a];
        if (static_cast<unsigned>(cell[a]) >= extent[a]) break;  // also catches cell < 0
        idx += didx[a];
        ++steps;
        std::uint8_t& st = stamp_[static_cast<std::size_t>(idx)];
        if (st != 0) {
          if (merge_stop > 0 && ++merged >= merge_stop) break;
        } else {
          st = kFree;
          merged = 0;
          ++free_cells;
        }
      }
    }
  }
  stats.ray_steps = steps;
  stats.free_voxels = free_cells;

  // 4. Write into the tree in x-y-z order through the cached path; mirror occupancy transitions.
  const float gain = static_cast<float>(config_.height_gain);
  // The caches are indexed by key modulo 256 x 256 x 128; each x-, y- and z-slab of that index
  // belongs to one key value at a time (own_x_/own_y_/own_z_) and is cleared when another key value
  // claims it, so a bit is only ever read for the key that set it (exact for any box size; a box
  // wider than 256 cells only makes slabs change hands more often).
  const bool use_cache = config_.free_cache;
  const float clamp_min_log = tree_.getClampingThresMinLog();
  if (use_cache) {
    if (free_bits_.empty()) free_bits_.assign(kFreeBitWords, 0u);
    if (occ_bits_.empty()) occ_bits_.assign(kFreeBitWords, 0u);
  }
  const float clamp_max_log = tree_.getClampingThresMaxLog();
  std::size_t skipped = 0, hits_skipped = 0;
  BoundedOcTree::PathCache cache;
  bool was = false, is = false;
  std::size_t remaining = free_cells + hits_.size();
  for (unsigned x = 0; x < nx && remaining > 0; ++x)
    for (unsigned y = 0; y < ny && remaining > 0; ++y) {
      const std::size_t row = index(x, y, 0);
      for (unsigned z = 0; z < nz; ++z) {
        if (z + 8 <= nz) {
          std::uint64_t eight;
          std::memcpy(&eight, &stamp_[row + z], 8);
          if (eight == 0) {  // most cells are untouched: skip them 8 at a time
            z += 7;
            continue;
          }
        }
        const std::uint8_t st = stamp_[row + z];
        if (st == 0) continue;
        --remaining;
        const octomap::OcTreeKey k(static_cast<std::uint16_t>(lo[0] + x),
                                   static_cast<std::uint16_t>(lo[1] + y),
                                   static_cast<std::uint16_t>(lo[2] + z));
        const std::size_t bit = freeBitIndex(k);
        if (use_cache) claimSlabs(k);
        if (st == kFree) {
          if (use_cache && testBit(free_bits_, bit)) {
            ++skipped;  // leaf already clamped free: the miss would not change it
            continue;
          }
          float l = 0.f;
          tree_.updateCached(k, miss_log_, cache, was, is, &l);
          if (was && !is) columns_.remove(k[0], k[1], k[2]);
          if (use_cache) {
            clearBit(occ_bits_, bit);
            if (l <= clamp_min_log) setBit(free_bits_, bit);
          }
        } else {
          const Hit& h = hits_[slot_[row + z]];
          const float zm = h.sum.z() / static_cast<float>(h.n);
          if (use_cache && testBit(occ_bits_, bit)) {
            // Leaf already clamped occupied: the hit would not change the tree, only the height.
            columns_.upsert(k[0], k[1], k[2], zm, gain);
            ++hits_skipped;
            continue;
          }
          float l = 0.f;
          if (use_cache) clearBit(free_bits_, bit);
          tree_.updateCached(k, hit_log_, cache, was, is, &l);
          if (use_cache && l >= clamp_max_log) setBit(occ_bits_, bit);
          if (is) {
            if (was)
              columns_.upsert(k[0], k[1], k[2], zm, gain);
            else
              columns_.upsert(k[0], k[1], k[2], zm, 1.f);  // newly occupied: start from this cloud
          }
        }
      }
    }
  stats.free_skipped = skipped;
  stats.hits_skipped = hits_skipped;
}

}  // namespace hexapod_perception
