#pragma once
/// @file occupancy_map.h
/// The multi-resolution occupancy map the local planner reads (paper, "Local Navigation"; the
/// wavemap facts of ../shared/reference/rmp.md): log-odds occupancy in hashed blocks, each block a
/// dense tree that keeps per-node summaries (any leaf occupied, any leaf an obstacle above the ground
/// cut, every leaf saturated free), and a coarse-to-fine projective integration of depth images.
///
/// Frame: M, the frame the caller integrates in (the odometry frame O in the pipeline), z up, the
/// ground at z = MapParams::ground_height_m. Leaf (i, j, k) covers [i, i+1) x [j, j+1) x [k, k+1)
/// times resolution_m; a node of height h with index (i, j, k) covers the leaves whose index is
/// (i, j, k) * 2^h + [0, 2^h)^3, its edge is resolution_m * 2^h.
///
/// Sensor model of integrate (README.md in this folder), once per image: a leaf holding a depth
/// return gains log_odds_hit; every other leaf gains log_odds_miss if it is seen through: every
/// pixel that can see it (its centre's ray meets the bounding box, in the optical frame, of the node
/// being tested) measured a depth more than surface_margin_m beyond the node. Nodes are tested coarse
/// to fine; a node of height >= 1 seen through needs all those pixels valid and inside the image, a
/// leaf needs one valid pixel and the others valid or without depth, and its 2 x 2 x 2 parent inside
/// the image (leaves at the image's border are left to other images). Invalid pixels (depth 0, a
/// non-finite depth, a depth outside the camera's [min_range_m, max_range_m] or beyond the map's
/// max_range_m) and pixels whose 3D point lies in an exclusion box give no return.
///
/// The map covers |x|, |y|, |z| below 2^20 blocks (1.6e6 m at the defaults); returns outside are
/// dropped. Not thread-safe for writes; the const queries may run concurrently with each other.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "leash/core/camera_intrinsics.h"
#include "leash/core/messages.h"
#include "leash/core/pose.h"
#include "leash/mapping/map_params.h"
#include "leash/mapping/person_boxes.h"

namespace leash::mapping {

/// One obstacle cube the planner avoids: an occupied cell above the ground cut.
struct ObstacleCell {
  Eigen::Vector3d center;  ///< cube centre in the map frame M [m]
  double size_m;           ///< edge length [m] = resolution_m * 2^height
};

/// The summary of one node (or leaf): what the query and the integration read instead of the leaves.
struct NodeSummary {
  bool any_occupied = false;    ///< some leaf below has log-odds > occupied_threshold_log_odds
  bool any_obstacle = false;    ///< some occupied leaf below has its centre at or above the ground cut
  bool saturated_free = false;  ///< every leaf below is at log_odds_min (observed, free)
};

/// The map. Copyable and movable.
class OccupancyMap {
 public:
  /// Throws ParamError if `params` is invalid.
  explicit OccupancyMap(const MapParams& params = {});
  ~OccupancyMap();
  OccupancyMap(const OccupancyMap& other);
  OccupancyMap& operator=(const OccupancyMap& other);
  OccupancyMap(OccupancyMap&&) noexcept;
  OccupancyMap& operator=(OccupancyMap&&) noexcept;

  /// Integrates one depth image of `camera` (its intrinsics and range limits) whose optical frame C
  /// sits at X_MC in the map frame. Pixels whose 3D point lies in one of `exclusions` (people's
  /// boxes, personBoxes) are removed first: they neither free nor occupy anything. Throws
  /// ParamError if camera.intrinsics is invalid, std::invalid_argument if the image's size differs
  /// from the intrinsics' or it does not hold width * height values, or X_MC is not finite.
  void integrate(const DepthImage& image, const CameraInfo& camera, const Pose3& X_MC,
                 const std::vector<Box3>& exclusions = {});

  /// Multi-resolution obstacle cells around p_M (the R(h) rule of rmp.md): starting from cells of
  /// height query_max_height, a cell holding an obstacle leaf is returned whole when its centre is
  /// farther than radiusForHeight(h) from p_M, else its children are examined; obstacle leaves are
  /// returned as they are. Cells whose nearest point is farther than query_radius_m are left out,
  /// ground leaves (centre below ground_height_m + ground_clearance_m) are never obstacles. Every
  /// obstacle leaf whose nearest point is within query_radius_m lies in exactly one returned cell.
  /// Writes into `out` (cleared first; its memory reused). Order: unspecified but deterministic.
  void obstacleCells(const Eigen::Vector3d& p_M, std::vector<ObstacleCell>& out) const;
  /// The same, returned by value.
  std::vector<ObstacleCell> obstacleCells(const Eigen::Vector3d& p_M) const;
  /// Flat (single-resolution) obstacle cells, the rmp_flat ablation: every obstacle leaf whose centre
  /// is nearer than flat_query_radius_m to p_M (waverider's lowest-level filter). Writes into `out`
  /// (cleared first).
  void flatObstacleCells(const Eigen::Vector3d& p_M, std::vector<ObstacleCell>& out) const;
  /// The same, returned by value.
  std::vector<ObstacleCell> flatObstacleCells(const Eigen::Vector3d& p_M) const;

  /// Log-odds of the leaf holding p_M (0 where never observed or outside the map).
  double logOdds(const Eigen::Vector3d& p_M) const;
  /// True if the leaf holding p_M is occupied (log-odds > occupied_threshold_log_odds).
  bool isOccupied(const Eigen::Vector3d& p_M) const { return logOdds(p_M) > occupied_threshold_; }
  /// The log-odds above which a leaf is occupied (isOccupied): occupied_threshold_log_odds on the map's
  /// quantised log-odds scale.
  double occupiedThreshold() const { return occupied_threshold_; }
  /// Log-odds of leaf `index` (0 where never observed).
  double leafLogOdds(const Eigen::Vector3i& index) const;
  /// Index of the leaf holding p_M (floor(p_M / resolution_m), clamped to the int range; a
  /// non-finite p_M gives (0, 0, 0)).
  Eigen::Vector3i leafIndex(const Eigen::Vector3d& p_M) const;
  /// The summary of node `index` at `height` in [0, max(block_height, query_max_height)]; an
  /// unobserved node has every flag false. Throws std::out_of_range for another height.
  NodeSummary summary(int height, const Eigen::Vector3i& index) const;
  /// Calls `fn(index, log_odds)` for every leaf of every allocated block (also unobserved ones, with
  /// log-odds 0), block by block. For tests and export; not for a control loop.
  void forEachLeaf(const std::function<void(const Eigen::Vector3i& index, double log_odds)>& fn) const;

  /// R(h) = coarsen_base^(h / coarsen_levels) - coarsen_offset_m [m].
  double radiusForHeight(int height) const;
  /// Edge of a cell of `height`: resolution_m * 2^height [m].
  double cellSize(int height) const;
  /// Number of allocated blocks.
  std::size_t blockCount() const;
  /// Bytes the map holds on the heap for its content (blocks, block index, summaries above the
  /// blocks; hash nodes counted as value + two pointers, allocator overhead and scratch left out).
  std::size_t memoryBytes() const;
  /// Forgets everything (parameters kept).
  void clear();
  /// The parameters.
  const MapParams& params() const { return params_; }

 private:
  struct Impl;
  MapParams params_;
  double occupied_threshold_ = 0.0;
  std::unique_ptr<Impl> impl_;
};

}  // namespace leash::mapping
