#pragma once
/// @file terrain_map.h
/// @brief The spliced terrain map of paper Section 3.2: an octomap::OcTree at the map resolution,
///        updated with hits at the (down-sampled) cloud points and misses along the camera rays
///        (free-space clearing), bounded to a box around the robot, plus a column index that lets
///        the elevation grid be read without expanding or iterating the tree.
///
/// Insertion (the measured winner of the bench's comparison, docs/perception.md): rays clipped to the
/// kept box, traversed with a 3-D DDA in key space into a reused dense stamp grid (de-duplication
/// without hashing), optionally stopped early where they merge with already carved rays, and written
/// into the tree in spatial order through a cached root-to-leaf path (no per-voxel descent from the
/// root, no per-update inner-node refresh). Misses on voxels known to be clamped free are skipped
/// (exact bit cache), and with carve_interleave n a cloud casts 1/n of the rays (alternating).
/// OctoMap's own insertPointCloud (one ray per point, or per distinct end voxel) is the reference
/// the tests and the bench compare with (test/support/octomap_insertion.h), not part of this class.
/// The crop to the kept box runs inside insert() or, with deferred_crop, in maintain() after the
/// caller has published the grid (off the latency path).
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <octomap/OcTree.h>

#include "hexapod_perception/cloud_filter.h"
#include <hexapod_description/validation.h>

namespace hexapod_perception {

/// Parameters of TerrainMap. Distances in metres, heights relative to base_link's z.
struct TerrainMapConfig {
  double resolution = 0.02;  ///< voxel edge [m] (= elevation grid cell, paper: 2 cm)
  double prob_hit = 0.7;     ///< OctoMap sensor model: P(occupied | hit)
  double prob_miss = 0.4;    ///< OctoMap sensor model: P(occupied | ray passes)
  double clamp_min = 0.12;   ///< lower clamping probability (bounds how long free space is remembered)
  double clamp_max = 0.97;   ///< upper clamping probability (bounds how fast obstacles can be cleared)
  double occupancy_threshold = 0.5;  ///< P above which a voxel counts as occupied
  bool carve_free_space = true;  ///< false: hits only (like elevation_mapping's raw map)
  bool prune_on_crop = true;  ///< prune the tree after each crop (less memory, a periodic cost)
  /// stop walking a ray (from its end point back to the sensor) after this many
  /// consecutive voxels already carved by other rays in the same cloud; 0 = walk every ray fully.
  int merge_stop_voxels = 8;
  /// cloud k casts the free-space rays of every carve_interleave-th hit voxel,
  /// starting at k mod carve_interleave (consecutive clouds at 30 Hz see nearly the same scene, so
  /// n clouds together carve what one cloud carving every ray would; hits are always inserted).
  /// 1 = every ray of every cloud.
  int carve_interleave = 1;
  /// remember (one bit per voxel, 1 MB each) which leaves are clamped free and which clamped
  /// occupied, and skip the tree for their misses resp. hits (which would not change them; a hit
  /// still refines the column's height). Exact: a bit is cleared by any update the other way, and
  /// for the voxels crop() deletes and clear(). false = always descend.
  bool free_cache = true;
  double max_range = 4.0;    ///< rays longer than this are not carved [m]
  double keep_half_size = 1.5;  ///< half edge of the x-y box kept around the robot [m]; covers the
                                ///< 2 x 1 m window 0.3 m ahead with 0.2 m to spare
  double band_min = -0.5;    ///< lowest kept height relative to base_link [m]
  double band_max = 0.2;     ///< highest kept height relative to base_link [m] (nothing above the
                             ///< body is stepped on, so nothing above it is inserted or carved)
  double crop_distance = 0.25;  ///< re-crop (and prune) when the robot moved this far [m]
  int crop_every = 90;       ///< ... or after this many insertions
  /// true: insert() never crops; the caller runs maintain() off the latency path (after the map
  /// has been published, in the idle time before the next cloud). false: insert() crops when due.
  bool deferred_crop = false;
  double height_gain = 0.3;  ///< weight of a new cloud's voxel centroid in a voxel's height estimate
  /// Throws hexapod_description::ParameterError naming the first bad parameter.
  void validate() const;
};

/// Per-call statistics of TerrainMap::insert.
struct InsertStats {
  std::size_t points = 0;          ///< end points offered
  std::size_t occupied_voxels = 0; ///< distinct voxels updated as hit
  std::size_t free_voxels = 0;     ///< distinct voxels updated as miss
  std::size_t ray_steps = 0;       ///< voxels visited by the ray traversal
  bool cropped = false;            ///< the map was cropped/pruned in this call
  double insert_ms = 0.0;          ///< tree update [ms]
  double crop_ms = 0.0;            ///< crop + prune [ms] (0 if not cropped)
  std::size_t free_skipped = 0;    ///< misses skipped: voxel known clamped free (free_cache)
  std::size_t hits_skipped = 0;    ///< hits that skipped the tree: voxel known clamped occupied (free_cache)
};

/// One occupied voxel in a column: its z key and its refined height (running mean of the cloud
/// centroids that hit it) [m]. The refinement is what makes a flat floor come out within a few mm
/// although the voxels are 2 cm tall.
struct ColumnCell {
  std::uint16_t kz;
  float z;
};

/// Occupied voxels by (kx, ky). An entry exists iff the voxel's leaf is occupied in the tree;
/// TerrainMap keeps this invariant on every occupancy transition, crop and clear.
///
/// Storage: a direct-mapped table of 256 x 256 columns indexed by (kx mod 256, ky mod 256), each
/// slot holding its full column key, plus an overflow hash map for a column whose slot is taken by
/// another one. The bounded map keeps every live column within 2 (keep_half_size + crop_distance)
/// / resolution + 2 cells (176 for the defaults) of each other in x and y, so there the overflow
/// stays empty and a look-up is one array access (a hash look-up per cell cost 15 % of a cloud's
/// insert + extract); a larger box or a map never cropped still works, through the overflow.
class ColumnIndex {
 public:
  ColumnIndex();
  static std::uint32_t columnKey(std::uint16_t kx, std::uint16_t ky) {
    return (static_cast<std::uint32_t>(kx) << 16) | ky;
  }
  /// Inserts or refines the cell (kx, ky, kz) with a new height sample z [m], weight `gain`.
  void upsert(std::uint16_t kx, std::uint16_t ky, std::uint16_t kz, float z, float gain);
  /// Inserts (kx, ky, kz) with height z if absent (keeps an existing height).
  void insertIfAbsent(std::uint16_t kx, std::uint16_t ky, std::uint16_t kz, float z);
  void remove(std::uint16_t kx, std::uint16_t ky, std::uint16_t kz);
  /// nullptr if the column holds no occupied voxel.
  const std::vector<ColumnCell>* column(std::uint16_t kx, std::uint16_t ky) const {
    const Slot& s = slots_[slotIndex(kx, ky)];
    if (s.key == columnKey(kx, ky) && !s.cells.empty()) return &s.cells;
    if (overflow_.empty()) return nullptr;
    auto it = overflow_.find(columnKey(kx, ky));
    return it == overflow_.end() ? nullptr : &it->second;
  }
  /// Removes every column with kx outside [kx_min, kx_max] or ky outside [ky_min, ky_max].
  void cropXY(std::uint16_t kx_min, std::uint16_t kx_max, std::uint16_t ky_min, std::uint16_t ky_max);
  void clear();
  /// Calls f(kx, ky, cell) for every occupied voxel.
  template <typename F>
  void forEach(F&& f) const {
    for (const Slot& s : slots_)
      for (const ColumnCell& c : s.cells)
        f(static_cast<std::uint16_t>(s.key >> 16), static_cast<std::uint16_t>(s.key & 0xffff), c);
    for (const auto& kv : overflow_)
      for (const ColumnCell& c : kv.second)
        f(static_cast<std::uint16_t>(kv.first >> 16), static_cast<std::uint16_t>(kv.first & 0xffff), c);
  }
  std::size_t numColumns() const { return used_ + overflow_.size(); }
  std::size_t numCells() const;
  std::size_t memoryBytes() const;
  /// Columns held in the overflow map (0 while the live columns fit the table without aliasing).
  std::size_t numOverflow() const { return overflow_.size(); }

 private:
  struct Slot {
    std::uint32_t key = 0;          ///< columnKey of the column in this slot (valid iff cells not empty)
    std::vector<ColumnCell> cells;  ///< empty = free slot
  };
  static std::size_t slotIndex(std::uint16_t kx, std::uint16_t ky) {
    return (static_cast<std::size_t>(kx & 255u) << 8) | (ky & 255u);
  }
  /// The cells of (kx, ky), created empty if absent (in its slot if free, else in the overflow).
  std::vector<ColumnCell>& cellsFor(std::uint16_t kx, std::uint16_t ky);
  std::vector<Slot> slots_;
  std::size_t used_ = 0;  ///< slots holding a column
  std::unordered_map<std::uint32_t, std::vector<ColumnCell>> overflow_;
};

/// octomap::OcTree with the two operations OctoMap lacks: a path-cached lazy leaf update for
/// spatially ordered batches, and an x-y crop that deletes whole sub-trees.
class BoundedOcTree : public octomap::OcTree {
 public:
  explicit BoundedOcTree(double resolution) : octomap::OcTree(resolution) {}

  /// Root-to-leaf path of the previous update; valid while only updateCached() modifies the tree.
  struct PathCache {
    octomap::OcTreeNode* nodes[17];
    octomap::OcTreeKey key;
    unsigned depth = 0;  ///< deepest valid entry of nodes[]
    bool valid = false;
  };
  /// Adds `log_odds_delta` to the leaf at `key` (clamped), creating or expanding nodes as needed,
  /// without refreshing inner nodes (call updateInnerOccupancy() before reading them).
  /// Skips the descent below a pruned node already clamped in the update's direction.
  /// @param was_occupied,is_occupied leaf occupancy before/after the update
  /// @param log_odds   if not null, receives the leaf's (or pruned ancestor's) log-odds after the update
  void updateCached(const octomap::OcTreeKey& key, float log_odds_delta, PathCache& cache,
                    bool& was_occupied, bool& is_occupied, float* log_odds = nullptr);
  /// Deletes every node whose x-y footprint lies entirely outside the key box (inclusive bounds).
  /// Returns the number of deleted nodes.
  std::size_t cropXY(std::uint16_t kx_min, std::uint16_t kx_max, std::uint16_t ky_min,
                     std::uint16_t ky_max);

 private:
  std::size_t cropRecurs(octomap::OcTreeNode* node, unsigned depth, std::uint16_t x0,
                         std::uint16_t y0, std::uint16_t kx_min, std::uint16_t kx_max,
                         std::uint16_t ky_min, std::uint16_t ky_max);
};

/// The bounded, probabilistic terrain map plus its column index.
/// Not internally synchronised: the ROS layer guards it with a shared mutex.
class TerrainMap {
 public:
  explicit TerrainMap(const TerrainMapConfig& config);
  virtual ~TerrainMap() = default;

  /// Box of the map around `robot` [m]: x-y +- keep_half_size, z in robot.z + [band_min, band_max].
  Box3 keepBox(const Eigen::Vector3f& robot) const;

  /// Integrates one filtered cloud (map frame) seen from `sensor_origin`; then crops the map to the
  /// box around `robot` if the robot moved crop_distance since the last crop or after crop_every
  /// insertions. Points outside keepBox(robot) are ignored.
  InsertStats insert(const Cloud& points, const Eigen::Vector3f& sensor_origin,
                     const Eigen::Vector3f& robot);

  /// True if a crop is due (robot moved crop_distance since the last one, crop_every insertions,
  /// or never cropped).
  bool cropDue(const Eigen::Vector3f& robot) const;
  /// Crops if due; returns the time it took [ms] (0 if nothing was due). With deferred_crop the
  /// owner calls this after publishing the grid of the latest cloud.
  double maintain(const Eigen::Vector3f& robot);
  /// Crops and prunes now (keeps keepBox(robot) in x-y). Returns nodes deleted.
  std::size_t crop(const Eigen::Vector3f& robot);
  /// Forgets everything.
  void clear();

  const BoundedOcTree& tree() const { return tree_; }
  const ColumnIndex& columns() const { return columns_; }
  const TerrainMapConfig& config() const { return config_; }
  double resolution() const { return config_.resolution; }
  /// Tree nodes + column index + carve buffers [bytes].
  std::size_t memoryBytes() const;
  std::size_t numInsertions() const { return insertions_; }

  /// Key of a coordinate along one axis (OctoMap lattice: floor(c / res) + 32768).
  std::uint16_t key(double c) const { return tree_.coordToKey(c); }
  /// Centre of a key along one axis [m].
  double keyToCoord(std::uint16_t k) const { return tree_.keyToCoord(k); }

 protected:
  /// Updates tree and column index with the points inside `box` (the clipped carve). A test oracle
  /// or a bench variant overrides it with another insertion; it must keep the column index's invariant.
  virtual void integrate(const Cloud& points, const Eigen::Vector3f& sensor_origin, const Box3& box,
                         InsertStats& stats);
  BoundedOcTree& mutableTree() { return tree_; }
  ColumnIndex& mutableColumns() { return columns_; }

 private:

  TerrainMapConfig config_;
  BoundedOcTree tree_;
  ColumnIndex columns_;
  float hit_log_, miss_log_;
  std::size_t insertions_ = 0;
  std::size_t insertions_since_crop_ = 0;
  Eigen::Vector3f last_crop_center_{0, 0, 0};
  bool cropped_once_ = false;

  // Reused carve buffers.
  std::vector<std::uint8_t> stamp_;    ///< 0 untouched, 1 free, 2 hit (this cloud)
  std::vector<std::uint32_t> slot_;    ///< index into hits_ for hit cells
  struct Hit {
    octomap::OcTreeKey key;
    Eigen::Vector3f sum;  ///< sum of the points in the voxel [m]
    std::uint32_t n;
  };
  std::vector<Hit> hits_;
  std::vector<octomap::OcTreeKey> end_keys_;
  // Clamped-free cache (free_cache): bit (kx mod 256, ky mod 256, kz mod 128). occ_bits_ is its
  // twin for leaves clamped occupied (a hit on them would not change the tree: only the column's
  // height is refined). Each x-, y- and z-slab of the index is owned by one key value
  // (own_x_, own_y_, own_z_) and cleared when another claims it (claimSlabs); crop() releases the
  // slabs of keys outside the kept box, clear() all of them.
  static constexpr std::size_t kFreeBitWords = (256u * 256u * 128u) / 64u;
  static constexpr std::uint32_t kNoOwner = 0xffffffffu;
  std::vector<std::uint64_t> free_bits_;
  std::vector<std::uint64_t> occ_bits_;
  std::array<std::uint32_t, 256> own_x_, own_y_;
  std::array<std::uint32_t, 128> own_z_;
  void claimSlabs(const octomap::OcTreeKey& k);
  static std::size_t freeBitIndex(const octomap::OcTreeKey& k) {
    return (static_cast<std::size_t>(k[0] & 255u) << 15) | (static_cast<std::size_t>(k[1] & 255u) << 7) |
           (k[2] & 127u);
  }
  static bool testBit(const std::vector<std::uint64_t>& bits, std::size_t i) { return (bits[i >> 6] >> (i & 63)) & 1u; }
  static void setBit(std::vector<std::uint64_t>& bits, std::size_t i) { bits[i >> 6] |= std::uint64_t{1} << (i & 63); }
  static void clearBit(std::vector<std::uint64_t>& bits, std::size_t i) {
    bits[i >> 6] &= ~(std::uint64_t{1} << (i & 63));
  }
  void clearFreeCache();
};

}  // namespace hexapod_perception
