#pragma once
/// @file lidar_walls.h
/// Walls in a LiDAR scan, as the AoA estimator's map of reflectors (issue 12: "in follow runs the
/// pipeline passes the walls its LiDAR sees"). The returns between two heights are projected onto the
/// ground plane, thinned to one per grid cell, and straight runs are found by 2D RANSAC: the line with
/// the most inliers over `iterations` random pairs, refit by least squares (principal axis) to its
/// inliers, cut where consecutive inliers are more than max_gap_m apart, and the longest run kept if
/// it is at least min_length_m long with min_points returns; its inliers leave the set and the search
/// repeats, up to max_walls. People (about 0.5 m across) and small furniture are shorter than a wall.

#include <vector>

#include "leash/aoa/estimator.h"
#include "leash/core/messages.h"
#include "leash/core/params.h"
#include "leash/core/pose.h"
#include "leash/core/rng.h"

namespace leash::tracking {

/// Parameters of the wall search (a section of the beacon-only and paper_candidates trackers' params).
struct LidarWallParams {
  double min_height_m = 0.3;   ///< returns lower than this are ignored (the floor) [m]
  double max_height_m = 2.0;   ///< returns higher than this are ignored [m]
  double max_range_m = 12.0;   ///< returns farther than this from the array are ignored [m]
  double cell_m = 0.05;        ///< grid cell that thins the returns to one each [m]
  double inlier_m = 0.05;      ///< distance from a line within which a return supports it [m]
  int iterations = 100;        ///< random pairs tried per wall
  double min_length_m = 1.5;   ///< shortest run that counts as a wall [m]
  int min_points = 20;         ///< fewest thinned returns on a wall
  double max_gap_m = 0.5;      ///< a longer gap between consecutive inliers cuts the run [m]
  int max_walls = 6;           ///< most walls per scan

  template <class V>
  void visit(V& v) {
    v.field("min_height_m", min_height_m, "returns lower than this above the ground are ignored [m]",
            params::inRange(0, 10));
    v.field("max_height_m", max_height_m, "returns higher than this above the ground are ignored [m]",
            params::inRange(0, 10));
    v.field("max_range_m", max_range_m, "returns farther than this from the array are ignored [m]",
            params::inHalfOpenRange(0, 100));
    v.field("cell_m", cell_m, "grid cell that thins the returns to one each [m]", params::inRange(0.005, 1));
    v.field("inlier_m", inlier_m, "distance from a line within which a return supports it [m]",
            params::inRange(0.001, 1));
    v.field("iterations", iterations, "random pairs of returns tried per wall (RANSAC)", params::inRange(1, 100000));
    v.field("min_length_m", min_length_m, "shortest straight run that counts as a wall [m]",
            params::inHalfOpenRange(0, 100));
    v.field("min_points", min_points, "fewest thinned returns on a wall", params::inRange(2, 10000));
    v.field("max_gap_m", max_gap_m, "a longer gap between consecutive returns on a line cuts it [m]",
            params::inHalfOpenRange(0, 100));
    v.field("max_walls", max_walls, "most walls found per scan", params::inRange(0, 100));
  }
  /// Field bounds, then min_height_m < max_height_m. Throws ParamError naming the field.
  void validate() const;
};

/// The walls in `scan` (LiDAR frame L, mounted at X_RL) as KnownWall segments in the array frame A
/// (mounted at X_RA; only its yaw and horizontal position matter), strongest first. Draws the RANSAC
/// pairs from `rng`. Allocates (called once per tracker update, at most).
std::vector<aoa::KnownWall> wallsFromScan(const LidarScan& scan, const Pose3& X_RL, const Pose3& X_RA,
                                          const LidarWallParams& params, Rng& rng);

/// Removes from `walls` (frame A) every wall that the horizontal segment from the array centre to the
/// leader's believed position (bearing_A_rad in frame A, range_m from the array centre) crosses:
/// a specular reflection needs the source and the array on the same side of the wall, so a wall the
/// leader stands behind (a block that occludes it) cannot be the reflector of any direction, and the
/// wall test would otherwise penalise the true direction, whose ray meets it before the leader's
/// range. A non-finite bearing or range, or range_m <= 0, removes nothing.
void dropWallsInFrontOf(std::vector<aoa::KnownWall>& walls, double bearing_A_rad, double range_m);

}  // namespace leash::tracking
