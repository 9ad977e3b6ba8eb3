#pragma once
/// @file planar_people.h
/// People in a planar (single-ring, 2D) laser scan, as a leg-level scanner sees them: no camera, no
/// floor, no rings to cluster a body from, so the 3D fusion (fusion.h: frustum, RANSAC planes,
/// Euclidean masses) does not apply. The scan's valid returns within the range gate are clustered in
/// the scan plane (PCL's EuclideanClusterExtraction on the x-y points, cloud_ops.h euclideanClusters);
/// a cluster as wide as a leg is a leg, one wider but no wider than a person and not straight is a person on
/// its own (both legs together, or a body); legs are paired into people (optional); longer clusters (walls,
/// furniture edges) are no person.
///
/// Frame: everything is in the scan's frame L, projected onto its x-y plane (z is ignored; a planar
/// scanner's z is 0). Non-finite coordinates and invalid firings are skipped.

#include <vector>

#include <Eigen/Core>

#include "leash/core/lidar_description.h"
#include "leash/core/params.h"

namespace leash::perception {

/// How people are found in a planar scan. Defaults suit a leg-height scanner (ROS leg_tracker's
/// clustering distance 0.13 m; legs 0.05-0.25 m across; a walking person's legs up to 0.6 m apart).
struct PlanarPeopleParams {
  double min_range_m = 0.1;               ///< returns nearer than this (in the scan plane) are ignored [m]
  double max_range_m = 8.0;               ///< returns farther than this are ignored [m]
  double cluster_tolerance_m = 0.13;      ///< points closer than this are one cluster (PCL Euclidean, 2D) [m]
  int min_cluster_points = 3;             ///< clusters with fewer points are noise
  int max_cluster_points = 400;           ///< clusters with more points are no person (a wall near the scanner)
  double min_leg_width_m = 0.04;          ///< a cluster narrower than this is no leg (a pole, noise) [m]
  double max_leg_width_m = 0.25;          ///< a cluster up to this wide is a leg [m]
  double max_person_width_m = 0.7;        ///< a cluster wider than a leg and up to this wide is one person [m]
  double min_person_thickness_m = 0.015;  ///< ... if it is not straight: its returns' spread across it [m]
  bool pair_legs = true;                  ///< legs whose centres are close are one person
  double max_leg_pair_distance_m = 0.6;   ///< ... at most this far apart (centre to centre) [m]
  bool single_legs_are_people = true;     ///< an unpaired leg is a person (the other leg hidden behind it)

  template <class V>
  void visit(V& v) {
    v.field("min_range_m", min_range_m, "range gate: returns nearer than this (distance in the scan plane) are ignored [m]",
            params::inRange(0, 1000));
    v.field("max_range_m", max_range_m, "range gate: returns farther than this are ignored [m]; must be > min_range_m",
            params::inHalfOpenRange(0, 1000));
    v.field("cluster_tolerance_m", cluster_tolerance_m,
            "clustering in the scan plane (PCL EuclideanClusterExtraction): returns closer than this are one cluster "
            "[m]; 0.13 m (ROS leg_tracker's) joins a leg's returns up to 7 m away at 1 deg steps and mostly keeps two "
            "legs apart",
            params::inHalfOpenRange(0, 10));
    v.field("min_cluster_points", min_cluster_points, "a cluster with fewer returns is noise",
            params::inRange(1, 10000));
    v.field("max_cluster_points", max_cluster_points,
            "a cluster with more returns is no person (a wall near the scanner); must be >= min_cluster_points (a "
            "cluster's span is measured over all pairs of its returns, so this also bounds the time per cluster)",
            params::inRange(1, 10000));
    v.field("min_leg_width_m", min_leg_width_m,
            "a cluster whose returns span less than this (largest distance between two of them) is no leg and no "
            "person (a thin pole, a spurious return) [m]",
            params::inRange(0, 10));
    v.field("max_leg_width_m", max_leg_width_m, "a cluster spanning at most this is one leg [m]; must be >= min_leg_width_m",
            params::inRange(0, 10));
    v.field("max_person_width_m", max_person_width_m,
            "a cluster spanning more than max_leg_width_m and at most this is one person (both legs together, or a "
            "body at torso height); wider clusters are walls or furniture [m]; must be >= max_leg_width_m",
            params::inRange(0, 10));
    v.field("min_person_thickness_m", min_person_thickness_m,
            "a cluster wider than a leg is a person only if its returns' standard deviation across their principal "
            "axis is at least this [m]: a wall piece between the shadows of people in front of it is straight (its "
            "thickness is the range noise, about 1 cm), two legs together or a body are not (a 0.2 m arc: 3-4 cm)",
            params::inRange(0, 10));
    v.field("pair_legs", pair_legs,
            "pair legs into people: the closest pairs first, each leg in one pair at most; false = every leg is a "
            "person");
    v.field("max_leg_pair_distance_m", max_leg_pair_distance_m,
            "two legs are one person only if their centres are at most this far apart [m]", params::inRange(0, 10));
    v.field("single_legs_are_people", single_legs_are_people,
            "with pair_legs, a leg left without a partner is a person of its own (the other leg is hidden behind it or "
            "merged into it); false = it is dropped");
  }
  /// Field bounds, then min_range_m < max_range_m, min_cluster_points <= max_cluster_points and
  /// min_leg_width_m <= max_leg_width_m <= max_person_width_m.
  void validate() const;
};

/// One person in a planar scan.
struct PlanarPerson {
  Eigen::Vector2d centre_L = Eigen::Vector2d::Zero();  ///< the person's centre in the scan plane of L [m]
  double range_m = 0.0;                               ///< |centre_L| [m]
  double width_m = 0.0;                               ///< span of its returns (largest distance between two) [m]
  double thickness_m = 0.0;  ///< std of its returns across their principal axis [m] (of both legs for a pair)
  int legs = 0;  ///< 2: a leg pair (centre = midpoint of the legs' centroids); 1: a single leg; 0: one wider cluster
  std::vector<int> points;  ///< indices into the scan's points, ascending
};

/// The people of `scan` (any number of rings; every valid, finite return projected onto L's x-y plane),
/// nearest first. A leg's or a cluster's centre is the centroid of its returns (on the surface facing
/// the scanner: a few centimetres in front of the leg's axis).
/// @throws ParamError for invalid params.
std::vector<PlanarPerson> extractPlanarPeople(const LidarScan& scan, const PlanarPeopleParams& params);

}  // namespace leash::perception
