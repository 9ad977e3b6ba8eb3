#pragma once
/// @file map_params.h
/// Parameters of the multi-resolution occupancy map (leash/mapping/occupancy_map.h): cell size and
/// block layout, the log-odds sensor model, depth integration, the ground cut and the obstacle
/// queries. Defaults follow ../shared/reference/rmp.md ("Hierarchical map", "Multi-resolution
/// selection"); the README of this folder explains each choice.

#include "leash/core/params.h"

namespace leash::mapping {

/// Log-odds are stored as multiples of 1 / kLogOddsScale in 16-bit integers; every log-odds field
/// is rounded to that grid, and |log-odds| is bounded by kMaxAbsLogOdds so no sum overflows.
inline constexpr double kLogOddsScale = 1024.0;
/// Largest |log-odds| any field may take.
inline constexpr double kMaxAbsLogOdds = 31.0;

/// `map: {...}`. Heights h count tree levels above a leaf: a cell of height h has the edge
/// resolution_m * 2^h. Lengths in the map frame M [m], z up.
struct MapParams {
  double resolution_m = 0.1;           ///< leaf (finest cell) edge [m]
  int block_height = 4;                ///< a block is a dense tree of this height: 2^h leaves per edge
  double log_odds_hit = 0.85;          ///< added to the leaf holding a depth return (p = 0.7)
  double log_odds_miss = -0.4;         ///< added to every leaf seen through (p = 0.4)
  double log_odds_min = -2.0;          ///< lower clamp: a leaf here is saturated free
  double log_odds_max = 4.0;           ///< upper clamp
  double occupied_threshold_log_odds = 0.0;  ///< a leaf above this is occupied
  double max_range_m = 6.0;            ///< depths beyond (along the optical axis) are not integrated [m]
  double surface_margin_m = 0.0;       ///< free space ends this far in front of a measured depth [m]
  double ground_height_m = 0.0;        ///< z of the ground in the map frame [m]
  double ground_clearance_m = 0.10;    ///< leaves whose centre is below ground + this are not obstacles [m]
  int query_max_height = 6;            ///< coarsest cell height the multi-resolution query returns
  double coarsen_base = 3.0;           ///< R(h) = coarsen_base^(h / coarsen_levels) - coarsen_offset_m
  double coarsen_levels = 3.0;         ///< see coarsen_base
  double coarsen_offset_m = 0.25;      ///< see coarsen_base [m]
  double query_radius_m = 13.0;        ///< multi-resolution query: cells whose nearest point is beyond are left out [m]
  double flat_query_radius_m = 3.0;    ///< flat query: leaves whose centre is this far or farther are left out [m]

  template <class V>
  void visit(V& v) {
    v.field("resolution_m", resolution_m,
            "edge of the finest cells (leaves) [m]; 0.1 m as wavemap's default, 0.05 m for finer maps",
            params::inRange(0.01, 2.0));
    v.field("block_height", block_height,
            "height of the dense tree in each hashed block: a block holds 2^h leaves per edge (4: 16^3 leaves, "
            "1.6 m at 0.1 m); coarser levels are summarised across blocks",
            params::inRange(1, 6));
    v.field("log_odds_hit", log_odds_hit,
            "log-odds added to the leaf holding a depth return, once per image; 0.85 = p 0.7 (OctoMap's default)",
            params::inHalfOpenRange(0, kMaxAbsLogOdds));
    v.field("log_odds_miss", log_odds_miss,
            "log-odds added to every leaf an image sees through, once per image; -0.4 = p 0.4 (OctoMap's default)",
            params::FieldOpts{-kMaxAbsLogOdds, 0, true, false});
    v.field("log_odds_min", log_odds_min,
            "lower clamp of a leaf's log-odds; a leaf at it is saturated free; -2 as wavemap",
            params::FieldOpts{-kMaxAbsLogOdds, 0, true, false});
    v.field("log_odds_max", log_odds_max, "upper clamp of a leaf's log-odds; 4 as wavemap",
            params::inHalfOpenRange(0, kMaxAbsLogOdds));
    v.field("occupied_threshold_log_odds", occupied_threshold_log_odds,
            "a leaf whose log-odds is above this is occupied (0 = p 0.5); must lie between the clamps",
            params::inRange(-kMaxAbsLogOdds, kMaxAbsLogOdds));
    v.field("max_range_m", max_range_m,
            "depths (along the optical axis) beyond this are not integrated [m]; 6 m, where a D4xx's noise "
            "reaches 5 cm",
            params::inHalfOpenRange(0, 1000));
    v.field("surface_margin_m", surface_margin_m,
            "free space ends this far in front of a measured depth [m]; 0 frees a cell when every ray through it "
            "ends beyond it, as a ray caster does (a wider margin keeps noisy surfaces thicker and stale cells "
            "longer)",
            params::inRange(0, 10));
    v.field("ground_height_m", ground_height_m, "z of the ground plane in the map frame [m]; 0 in the odometry frame",
            params::inRange(-1e4, 1e4));
    v.field("ground_clearance_m", ground_clearance_m,
            "occupied leaves whose centre lies below ground_height_m + this are ground, not obstacles [m]; 0.10 m "
            "as waverider's ANYmal port",
            params::inRange(0, 100));
    v.field("query_max_height", query_max_height,
            "height of the coarsest cells the multi-resolution query returns (edge resolution_m * 2^h); 6 as "
            "wavemap's tree height",
            params::inRange(0, 16));
    v.field("coarsen_base", coarsen_base,
            "multi-resolution query: a cell of height h is returned whole when its centre is farther than "
            "R(h) = coarsen_base^(h / coarsen_levels) - coarsen_offset_m, else its children are examined; "
            "3 (R = 0.75, 1.19, 1.83, 2.75, 4.08, 5.99, 8.75 m for h = 0..6)",
            params::FieldOpts{1, 100, false, true});
    v.field("coarsen_levels", coarsen_levels, "levels per power of coarsen_base in R(h); 3",
            params::inHalfOpenRange(0, 100));
    v.field("coarsen_offset_m", coarsen_offset_m, "offset subtracted in R(h) [m]; 0.25", params::inRange(-100, 100));
    v.field("query_radius_m", query_radius_m,
            "multi-resolution query: cells whose nearest point is farther from the query point are left out [m]; "
            "13 m = 1.5 R(6), the radius of the coarsest level's obstacle policy",
            params::inHalfOpenRange(0, 1000));
    v.field("flat_query_radius_m", flat_query_radius_m,
            "flat (single-resolution) query: leaves whose centre is this far from the query point or farther are left "
            "out [m]; 3 m (waverider's lowest-level filter: every leaf whose centre is nearer than 3 m)",
            params::inHalfOpenRange(0, 1000));
  }
  /// Field bounds, then log_odds_min < occupied_threshold_log_odds < log_odds_max.
  void validate() const;
};

}  // namespace leash::mapping
