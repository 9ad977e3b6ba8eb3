#pragma once
/// @file lidar_people.h
/// People near the base from the robot's LiDAR, as a second people source for the RMP planner's people
/// policy beside the depth-lifted detector boxes (map_sources.h). Why: the four depth cameras leave a
/// wedge at each of the base's diagonals and cut people close to a camera (README, "People out of view
/// near the base"), so a person walking in at about 45 deg is given to the planner as no box at all;
/// the LiDAR's 360 deg scan sees them. An addition to the paper's planner, which takes people from the
/// detector's 3D boxes only.
///
/// Per scan: every valid return whose height above the ground (z in O) lies in [min_height_m,
/// max_height_m] and whose horizontal distance from the LiDAR is at most radius_m + 1 m is projected
/// onto the ground plane, the nearest of each firing column kept (a single-ring scan of the body band;
/// with see_past_static and a map, returns in a map leaf of at least static_map_sure_log_odds are passed
/// over for the nearest one beyond: a person behind a chair's seat and back, whose columns the chair's
/// nearer returns would otherwise take, stays visible above and around it);
/// perception::extractPlanarPeople clusters it (params `clusters`). A planar person (a leg, a leg pair
/// or one person-wide, not straight cluster) whose centre is within radius_m of the base's centre
/// becomes a box unless
///   - a camera box explains it: a box lifted from a detection captured at most camera_box_window_s
///     before the scan comes within camera_box_margin_m (horizontally) of the cluster's centre, or
///   - it is part of the static scene: at least static_map_fraction of its returns lie in or within
///     static_map_margin_m (horizontally) of a map cell with log-odds at least static_map_sure_log_odds
///     (seen occupied many times: furniture, walls), or of an occupied map cell while its track moves
///     slower than moving_speed_mps (a weakly occupied cell may be a remnant of a person the cameras'
///     boxes missed, which a walker passes through), or (static_after_s > 0) its track has been seen for
///     static_after_s and stayed within static_displacement_m of where it was first seen. Why the sure
///     cells need no speed: the nearest return of each column falls on different parts of a chair (the
///     seat's edge, the back, a leg) as the base moves past it, so its cluster's centre jumps by 0.2-0.4 m
///     between scans and its track "moves" at 0.4-1.4 m/s (issue 10, paper_closed_loop between_chairs).
/// Tracks: each kept cluster (a box or not) joins the track whose last centre is horizontally nearest
/// within track_match_m, or starts one; a track's speed is its displacement over the last
/// track_window_s; tracks unseen for track_window_s are dropped.
/// The box: centre = the cluster's centre moved away from the LiDAR by 2 / pi times half its width (the
/// returns lie on the surface facing the sensor; the centroid of a half circle's arc is 2 r / pi in front
/// of its axis), half extents person_radius_m horizontally, from the ground to person_height_m; stamped
/// with the firing time of the cluster's middle column. Its velocity is left to the planner's buffer
/// (rmp_planner.h, "People's velocities"), which estimates it from the boxes' history.
///
/// Frames: scans in L (LidarInfo::X_RL on the base); each column is placed with the base's pose
/// interpolated between the revolution's start and end (motion during a revolution corrected per
/// column); the output in O.

#include <deque>
#include <vector>

#include <Eigen/Core>

#include "leash/core/lidar_description.h"
#include "leash/core/messages.h"
#include "leash/core/params.h"
#include "leash/mapping/occupancy_map.h"
#include "leash/mapping/person_boxes.h"
#include "leash/navigation/obstacle_source.h"
#include "leash/perception/planar_people.h"

namespace leash::navigation {

/// The LiDAR people source (see the file comment). `rmp.lidar_people` of the registered planners.
struct LidarPeopleParams {
  bool enabled = true;                  ///< off: people come from the camera boxes only (the paper's planner)
  double radius_m = 3.0;                ///< clusters whose centre is within this of the base's centre [m]
  double min_height_m = 0.2;            ///< returns from this height above the ground ... [m]
  double max_height_m = 2.0;            ///< ... up to this are used [m]
  perception::PlanarPeopleParams clusters = defaultClusters();  ///< clustering of the projected returns
  double camera_box_window_s = 0.3;     ///< camera boxes captured this long before a scan explain its clusters [s]
  double camera_box_margin_m = 0.3;     ///< ... within this of the cluster's centre [m]
  double static_map_margin_m = 0.1;     ///< a return within this of an occupied map cell lies on the map [m]
  double static_map_fraction = 0.5;     ///< a cluster with this share of its returns on the map ...
  double moving_speed_mps = 0.3;        ///< ... is static unless its track moves at least this fast [m/s]
  double static_map_sure_log_odds = 3.0;  ///< ... and static at any speed on cells of at least this log-odds
  bool see_past_static = true;          ///< per column, returns in sure static map leaves are passed over
  double static_after_s = 1.5;          ///< a track seen this long ... (0 = never static by time) [s]
  double static_displacement_m = 0.15;  ///< ... within this of where it was first seen is static [m]
  double track_match_m = 0.5;           ///< a cluster joins the nearest track within this [m]
  double track_window_s = 0.5;          ///< speed over this window; unseen tracks dropped after it [s]
  double person_radius_m = 0.25;        ///< half the box's horizontal edges [m]
  double person_height_m = 1.8;         ///< the box's height [m]

  /// The planar-people defaults for a body band seen from 0.4-2 m: a person's whole arc is one cluster of
  /// up to ~300 returns at the VLP-16's 0.2 deg (a 0.5 m body at 0.5 m), so max_cluster_points 1000;
  /// max_range_m 4 m (the band's horizontal reach is cut to radius_m + 1 m before this).
  static perception::PlanarPeopleParams defaultClusters() {
    perception::PlanarPeopleParams p;
    p.max_range_m = 4.0;
    p.max_cluster_points = 1000;
    return p;
  }

  template <class V>
  void visit(V& v) {
    v.field("enabled", enabled,
            "people from the LiDAR's scan near the base as well as from the camera boxes (an addition to the paper's "
            "planner, whose cameras miss the base's diagonals; on by default, navigation README \"A chair as a person\"); "
            "false = camera boxes only (the paper's planner)");
    v.field("radius_m", radius_m,
            "LiDAR people are those whose cluster centre is within this (horizontally) of the base's centre [m]; 3 m: "
            "at 2 m a bystander walking in along the cameras' seam was boxed too late to stop for (nav_blocker)",
            params::inHalfOpenRange(0, 10));
    v.field("min_height_m", min_height_m,
            "returns at least this high above the ground (z in O) are used (below: the ground, feet) [m]",
            params::inRange(0, 5));
    v.field("max_height_m", max_height_m, "returns at most this high are used [m]; must be > min_height_m",
            params::inRange(0, 5));
    v.field("clusters", clusters,
            "how the band's returns, projected onto the ground, are clustered into people (perception planar_people); "
            "max_cluster_points 1000 (a body 0.5 m away spans ~300 firings at 0.2 deg), max_range_m 4");
    v.field("camera_box_window_s", camera_box_window_s,
            "a box lifted from a camera detection captured at most this long before the scan explains its clusters "
            "(they are the same person, already in the buffer) [s]",
            params::inRange(0, 5));
    v.field("camera_box_margin_m", camera_box_margin_m,
            "... when it comes within this of the cluster's centre, horizontally [m]", params::inRange(0, 5));
    v.field("static_map_margin_m", static_map_margin_m,
            "a return within this (horizontally, at its height) of an occupied map cell lies on the map [m]",
            params::inRange(0, 1));
    v.field("static_map_fraction", static_map_fraction,
            "a cluster with at least this share of its returns on the map is part of the static scene (a chair, a "
            "wall's end) if its track is slower than moving_speed_mps, or at any speed if those cells are sure "
            "(static_map_sure_log_odds)",
            params::inRange(0, 1));
    v.field("moving_speed_mps", moving_speed_mps,
            "a track at least this fast is a person even on occupied map cells that are not sure (the map keeps "
            "remnants of people out of the cameras' boxes) [m/s]",
            params::inRange(0, 10));
    v.field("static_map_sure_log_odds", static_map_sure_log_odds,
            "a cluster with static_map_fraction of its returns within static_map_margin_m of map cells of at least this "
            "log-odds is static whatever its track's speed (a chair the base drives past: its nearest returns jump "
            "between seat, back and legs, so its track seems to move); 3: at least four hits net of misses at the "
            "map's 0.85 per hit, -0.4 per miss (a remnant of a person is hit in one or two images); above the map's "
            "log_odds_max = never",
            params::inRange(0, 100));
    v.field("see_past_static", see_past_static,
            "true = per firing column, returns inside a map leaf of at least static_map_sure_log_odds (the static scene: "
            "a chair, a wall) are passed over and the nearest return beyond is used, so a person behind a chair is "
            "not hidden by its seat and back (nav_blocker course_blocked: a bystander walking past the left chair "
            "was no cluster for 2 s before contact); false = the nearest return of each column, static or not");
    v.field("static_after_s", static_after_s,
            "a track seen for this long that stayed within static_displacement_m of where it was first seen is static "
            "(an unmapped chair or post; a person standing that long beside the base is then ignored too) [s]; 0 = "
            "never static by time",
            params::inRange(0, 60));
    v.field("static_displacement_m", static_displacement_m,
            "... the largest distance from its first centre for a track to be static by time [m]",
            params::inRange(0, 5));
    v.field("track_match_m", track_match_m,
            "a cluster joins the track whose last centre is horizontally nearest within this, or starts one [m]",
            params::inHalfOpenRange(0, 5));
    v.field("track_window_s", track_window_s,
            "a track's speed is its displacement over this window; tracks unseen for it are dropped [s]",
            params::inHalfOpenRange(0, 10));
    v.field("person_radius_m", person_radius_m, "half the horizontal edges of a LiDAR person's box [m]",
            params::inHalfOpenRange(0, 2));
    v.field("person_height_m", person_height_m, "height of a LiDAR person's box, from the ground [m]",
            params::inHalfOpenRange(0, 3));
  }
  /// Field bounds (the clusters' own checks included, PlanarPeopleParams::validate), min_height_m < max_height_m.
  void validate() const;
};

/// A camera box the LiDAR people may be explained by: its capture time and its box in O.
struct TimedBox {
  TimeNs t_ns = 0;      ///< capture time of the detection it was lifted from
  mapping::Box3 box;    ///< the box in O
};

/// The LiDAR people of consecutive scans (stateful: the tracks). Not thread-safe.
class LidarPeople {
 public:
  /// Throws ParamError for invalid params.
  explicit LidarPeople(const LidarPeopleParams& params);

  /// Appends to `out` the boxes (O) of the people in `scan` near the base that neither `camera_boxes`
  /// explain nor the static scene holds (see the file comment). `X_OR_start` / `X_OR_end` are the base's
  /// poses at the revolution's start (scan.t_ns) and end (+ 1 / model.rate_hz); `map` may be null (no
  /// map check); a box whose centre is horizontally nearest `leader_O` within `leader_radius_m` (if
  /// `has_leader` and leader_radius_m > 0) is marked `leader`. Throws std::invalid_argument if the
  /// scan's size is not num_rings * azimuth_steps.
  void update(const LidarScan& scan, const LidarInfo& lidar, const Pose2& X_OR_start, const Pose2& X_OR_end,
              const std::vector<TimedBox>& camera_boxes, const mapping::OccupancyMap* map, bool has_leader,
              const Eigen::Vector2d& leader_O, double leader_radius_m, std::vector<PersonBox>& out);

  /// The clusters of the last update: every planar person near the base, and why it gave no box.
  struct Cluster {
    Eigen::Vector2d centre_O = Eigen::Vector2d::Zero();  ///< the cluster's centre (on its near surface) [m]
    double width_m = 0.0;                                ///< span of its returns [m]
    bool explained = false;                              ///< a camera box explains it
    bool on_map = false;                                 ///< static_map_fraction of its returns on the map
    bool on_map_sure = false;                            ///< ... on cells of static_map_sure_log_odds or more
    double speed_mps = 0.0;                              ///< its track's speed [m/s]
    bool is_static = false;                              ///< static (on the map and slow, or by time)
    bool boxed = false;                                  ///< it became a box
  };
  /// For tests and logs.
  const std::vector<Cluster>& lastClusters() const { return clusters_; }

 private:
  struct Track {
    std::deque<std::pair<TimeNs, Eigen::Vector2d>> centres;  // newest last
    TimeNs first_ns = 0;
    Eigen::Vector2d first = Eigen::Vector2d::Zero();
    double max_displacement_m = 0.0;
  };
  LidarPeopleParams p_;
  std::vector<Track> tracks_;
  std::vector<Cluster> clusters_;
  LidarScan band_;                   // the projected band, one return per column (reused)
  std::vector<Eigen::Vector3d> band_O_;  // each band return in O at its height
  std::vector<TimeNs> band_t_;       // firing time of each band return
};

}  // namespace leash::navigation
