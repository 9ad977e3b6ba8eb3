#pragma once
/// @file cloud_ops.h
/// Point-cloud operations of the fusion and the tracker, on plain Eigen points (PCL stays inside the
/// library): removal of large planes (floor, walls) by PCL's RANSAC plane segmentation, PCL's Euclidean
/// clustering, and a KD-tree (PCL's FLANN tree) for nearest-neighbour association.
///
/// Points are in any frame whose z axis is up (the planes' horizontal extent is measured in x-y);
/// callers use the odometry frame O. Every function skips non-finite points.

#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "leash/core/params.h"

namespace leash::perception {

/// A point cloud: points [m] in one frame.
using Cloud = std::vector<Eigen::Vector3f>;

/// What "a large plane" is, and how RANSAC looks for one.
struct PlaneParams {
  double distance_threshold_m = 0.05;  ///< RANSAC inlier distance from the plane [m]
  int max_iterations = 100;            ///< RANSAC iterations per plane
  int min_inliers = 40;                ///< a plane needs at least this many inliers to be removed
  double min_extent_m = 1.0;           ///< ... and its inliers must span this much without a gap (a body does not) [m]
  double max_gap_m = 0.3;              ///< a gap wider than this between inliers splits the span [m]
  int max_planes = 3;                  ///< at most this many planes are removed (floor and two walls)
  double max_tilt_deg = 15.0;          ///< floors within this of horizontal, walls within this of vertical [deg]
  double max_below_fraction = 0.05;    ///< a floor has at most this share of the points below it
  int max_set_aside = 1;               ///< planes fitted but not large that are set aside per kind before giving up

  template <class V>
  void visit(V& v) {
    v.field("distance_threshold_m", distance_threshold_m,
            "RANSAC: a point within this distance of a plane is its inlier [m] (the LiDAR's range noise is 1-3 cm)",
            params::inHalfOpenRange(0, 1));
    v.field("max_iterations", max_iterations, "RANSAC iterations per plane (PCL's SACSegmentation)",
            params::inRange(1, 100000));
    v.field("min_inliers", min_inliers, "a plane is removed only with at least this many inliers",
            params::inRange(3, 10000000));
    v.field("min_extent_m", min_extent_m,
            "a plane is removed only if its inliers span at least this without a gap wider than max_gap_m [m]: along "
            "the plane's horizontal direction for a steep plane (a wall), the x-y bounding box's diagonal for a flat "
            "one (the floor); a person's front (at most 0.7 m) does not, nor do the fronts of people side by side",
            params::inRange(0, 100));
    v.field("max_gap_m", max_gap_m,
            "a gap wider than this between a steep plane's inliers (along its horizontal direction) splits them [m]",
            params::inHalfOpenRange(0, 100));
    v.field("max_planes", max_planes, "at most this many large planes are removed: floors first, then walls",
            params::inRange(0, 20));
    v.field("max_below_fraction", max_below_fraction,
            "a level plane is a floor only if at most this share of the remaining points lies below it (a level slice "
            "through bodies and walls has their lower halves below)",
            params::inRange(0, 1));
    v.field("max_set_aside", max_set_aside,
            "per kind (floors, walls), this many fitted planes that are not large (a dense body front) are set aside "
            "and the search goes on without their inliers (which are kept) before it gives up",
            params::inRange(0, 20));
    v.field("max_tilt_deg", max_tilt_deg,
            "a floor's normal is within this of z, a wall's within this of horizontal (PCL's perpendicular / parallel "
            "plane models) [deg]",
            params::inRange(0, 90));
  }
  void validate() const { params::checkFields(*this); }
};

/// The outcome of plane removal.
struct PlaneRemoval {
  std::vector<int> kept;                  ///< indices of finite points on no removed plane, ascending
  std::vector<Eigen::Vector4f> planes;    ///< removed planes (a, b, c, d), a x + b y + c z + d = 0, unit normal
};

/// Removes large planes from `cloud`: repeatedly fits the floor (a plane within max_tilt_deg of
/// horizontal) with the most inliers (PCL RANSAC, deterministic seed) on what is left and removes it
/// if it is large (min_inliers, min_extent_m) and at most max_below_fraction of the points lie below
/// it; a plane that is not large is set aside (its inliers are kept but not fitted again), at most
/// max_set_aside of them per kind; then walls (within max_tilt_deg of vertical) the same way; at most
/// max_planes removed in all. Non-finite points are dropped.
/// A plane is steep when its normal is within 60 deg of horizontal (|n_z| < 0.866).
PlaneRemoval removeLargePlanes(const Cloud& cloud, const PlaneParams& params);

/// Indices of `cloud`'s finite points farther than `threshold_m` from every plane of `planes`.
std::vector<int> outsidePlanes(const Cloud& cloud, const std::vector<Eigen::Vector4f>& planes, double threshold_m);

/// Euclidean clusters (PCL EuclideanClusterExtraction) of the points `indices` of `cloud`: points
/// closer than `tolerance_m` are in one cluster; clusters with fewer than `min_points` points are
/// dropped. Each cluster is a list of indices into `cloud`, largest cluster first.
std::vector<std::vector<int>> euclideanClusters(const Cloud& cloud, const std::vector<int>& indices, double tolerance_m,
                                                int min_points);

/// A KD-tree over a cloud (PCL's KdTreeFLANN), for radius queries.
class KdTree {
 public:
  /// Builds the tree over the finite points of `cloud` (copied).
  explicit KdTree(const Cloud& cloud);
  ~KdTree();
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;
  /// Indices (into the cloud given to the constructor) of up to `max_neighbours` points within
  /// `radius_m` of `query`, nearest first, appended to `out`. Nothing for a non-finite query.
  void radiusNeighbours(const Eigen::Vector3f& query, double radius_m, int max_neighbours, std::vector<int>& out) const;
  /// Number of points in the tree.
  std::size_t size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace leash::perception
