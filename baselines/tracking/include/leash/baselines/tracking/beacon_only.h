#pragma once
/// @file beacon_only.h
/// The beacon-only leader tracker, the related work's method (Fang et al. 2010: RF bearing plus a
/// range sensor): no vision, no identity, no track of a body. Each AoA cycle gives a bearing (an AoA
/// estimator chosen by name, then the circular median filter); the range is that of the nearest solid
/// group of LiDAR returns in a narrow corridor along the bearing (a sector whose width is set in metres,
/// since the beacon is held at arm's length beside the body: 0.3 m is 7 deg at 2.5 m but 17 deg at 1 m),
/// or, when the corridor is empty, the distance to the last known position. Once a range is known, a
/// group counts only if its range is within a gate of the last known position's range (range_gate_m
/// plus max_range_rate_mps times the time since the last accepted range): a nearer group that appears
/// from one scan to the next is something that stepped or came between (a passer-by, a corner), not
/// the leader, and the last known position's range is kept. The leader is placed at that bearing and
/// range from the array and kept in the odometry frame O. Like the related work, the tracker has no
/// idea of obstacles: a follower driving at this estimate meets what is on the line to the leader.
///
/// Frames: the bearing is measured in the array frame A and turned into the base frame R through the
/// array mount X_RA; LiDAR returns go from L to R through X_RL; R to O through the latest odometry
/// pose (the time between a scan or a cycle and the update is not compensated: at 1 m/s and 50 ms of
/// latency that is 5 cm).
///
/// Bearing candidates (`candidate_continuity_deg` > 0, beyond the related work): with an estimator that
/// returns several candidates per cycle, a first candidate farther than candidate_continuity_deg from
/// the last filtered bearing while another candidate lies within it is taken for a jump to a spurious
/// peak, and the nearest such candidate goes into the median filter instead. Only in the first
/// candidate_continuity_cycles cycles of a run of far firsts: after them the firsts go into the filter
/// until it follows them, so a bearing that really moved (or a filter that locked onto a wrong
/// direction) is followed that many cycles late. The cycle's other candidates are logged
/// (AoaBearing::more_A_rad) whether or not the rule is on.

#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "leash/aoa/estimator.h"
#include "leash/aoa/median_filter.h"
#include "leash/core/component_choice.h"
#include "leash/core/params.h"
#include "leash/tracking/lidar_walls.h"
#include "leash/tracking/leader_tracker.h"

namespace leash::baselines::tracking {

/// `tracker: {type: beacon_only, beacon_only: {...}}`.
struct BeaconOnlyParams {
  /// The AoA estimator, chosen by name with its own section (`estimator: {type: plain_music}`); the
  /// component registry builds it and hands it to the tracker.
  ComponentChoice<aoa::Estimator> estimator{"plain_music"};
  int median_window = 3;                 ///< circular median filter on the bearing (paper: 3)
  double corridor_half_width_m = 0.35;   ///< returns within this lateral distance of the bearing ray give the range [m]
  double min_height_m = 0.3;             ///< returns below this height (ground) are ignored [m]
  double max_height_m = 2.0;             ///< returns above this height are ignored [m]
  double min_range_m = 0.3;              ///< returns nearer than this to the array are ignored [m]
  double max_range_m = 12.0;             ///< returns farther than this are ignored [m]
  int min_returns = 3;                   ///< returns a group needs to count as a body
  double group_depth_m = 0.3;            ///< depth of the range window that groups returns [m]
  double surface_to_centre_m = 0.15;     ///< added to the group's range: returns hit the body's surface [m]
  double range_gate_m = 0.5;             ///< a group farther than this from the expected range is not the leader [m]
  double max_range_rate_mps = 3.0;       ///< the gate widens by this per second without an accepted range [m/s]
  double lost_after_s = 2.0;             ///< no valid bearing for this long: state lost [s]
  double velocity_time_constant_s = 0.5; ///< low-pass of the finite-difference velocity [s]
  bool lidar_walls = true;               ///< pass the walls of the latest scan to an estimator that uses a map
  double wall_range_margin_m = 1.0;      ///< with walls: the leader's range +- this is where the beacon can be [m]
  double candidate_continuity_deg = 0.0; ///< a candidate this near the last filtered bearing replaces a far first; 0 = off [deg]
  int candidate_continuity_cycles = 2;   ///< the replacement happens at most this many cycles in a row
  leash::tracking::LidarWallParams walls;                 ///< how walls are found in the scan

  template <class V>
  void visit(V& v) {
    v.field("estimator", estimator,
            "the AoA estimator that turns each TDM cycle into a bearing, with its own parameters");
    v.field("median_window", median_window, "circular median filter length on the bearing (paper: 3; 1 = off)",
            params::inRange(1, 99));
    v.field("corridor_half_width_m", corridor_half_width_m,
            "LiDAR returns ahead along the bearing ray (seen from the array) within this lateral distance of it give "
            "the range [m]; 0.35 m reaches the body of a leader holding the beacon at arm's length (0.3 m) beside it "
            "(radius 0.25 m) without reaching much further",
            params::inHalfOpenRange(0, 5));
    v.field("min_height_m", min_height_m, "returns lower than this above the ground are ignored (the floor) [m]",
            params::inRange(-1, 5));
    v.field("max_height_m", max_height_m, "returns higher than this above the ground are ignored [m]",
            params::inRange(0, 10));
    v.field("min_range_m", min_range_m, "returns nearer than this to the array are ignored [m]", params::inRange(0, 100));
    v.field("max_range_m", max_range_m, "returns farther than this from the array are ignored [m]",
            params::inHalfOpenRange(0, 200));
    v.field("min_returns", min_returns, "returns within group_depth_m of each other that count as a body",
            params::inRange(1, 1000));
    v.field("group_depth_m", group_depth_m,
            "the range is the nearest r with at least min_returns returns in [r, r + group_depth_m] [m]",
            params::inHalfOpenRange(0, 5));
    v.field("surface_to_centre_m", surface_to_centre_m,
            "added to the group's median range to reach the body's centre, since returns hit its front surface [m]",
            params::inRange(0, 2));
    v.field("range_gate_m", range_gate_m,
            "once a range is known, only a group within this distance of the range of the last known position "
            "(plus max_range_rate_mps times the time since the last accepted range) is the leader; nearer or farther "
            "groups are occluders or clutter and the last position's range is kept [m]",
            params::inHalfOpenRange(0, 100));
    v.field("max_range_rate_mps", max_range_rate_mps,
            "how fast the range gate widens while no group is accepted [m/s]; 3 m/s covers a walking leader and "
            "the robot closing in at 1.5 m/s each",
            params::inRange(0, 100));
    v.field("lost_after_s", lost_after_s, "without a valid bearing for this long the track is lost [s]",
            params::inHalfOpenRange(0, 1e4));
    v.field("velocity_time_constant_s", velocity_time_constant_s,
            "time constant of the low-pass on the position's finite differences that gives the velocity [s]",
            params::inHalfOpenRange(0, 100));
    v.field("lidar_walls", lidar_walls,
            "find walls in the latest LiDAR scan and pass them to the estimator as its map of reflectors, when the "
            "estimator uses one (candidates; the others ignore walls and none are searched)");
    v.field("wall_range_margin_m", wall_range_margin_m,
            "lidar_walls: once the leader's range is known, the estimator judges what lies behind a wall for a "
            "beacon within this of that range [m]",
            params::inHalfOpenRange(0, 100));
    v.field("walls", walls, "the wall search in the LiDAR scan (lidar_walls)");
    v.field("candidate_continuity_deg", candidate_continuity_deg,
            "with an estimator that gives several bearing candidates: when the first is farther than this from the "
            "last filtered bearing and another candidate is within it, the nearest such candidate goes into the "
            "median filter instead (a jump to a spurious peak is not followed) [deg]; 0 = off, the first is used",
            params::inRange(0, 180));
    v.field("candidate_continuity_cycles", candidate_continuity_cycles,
            "candidate_continuity_deg acts only in the first this many cycles of a run of far first candidates; "
            "after them the firsts go into the filter until it follows them, so a bearing that really moved is "
            "followed this many cycles late",
            params::inRange(1, 1000));
  }
  /// Field bounds, then min_height_m < max_height_m and min_range_m < max_range_m.
  void validate() const;
};

/// The tracker. State: searching before the first bearing; tentative with a bearing but no range yet;
/// locked with both (a missing range keeps the last one); lost once no valid bearing came for
/// lost_after_s (the position stays the last one).
class BeaconOnlyTracker final : public leash::tracking::LeaderTracker {
 public:
  /// `estimator` turns each cycle into a bearing in A. Throws ParamError for invalid params and
  /// std::invalid_argument for a null estimator or a suite without AoA sensor.
  BeaconOnlyTracker(const BeaconOnlyParams& params, const SensorSuite& suite, std::unique_ptr<aoa::Estimator> estimator);
  leash::tracking::LeaderEstimate update(const SensorFrame& messages) override;
  const std::vector<leash::tracking::AoaBearing>& lastBearings() const override { return bearings_; }

  /// The range [m] from the array to a group of returns of `scan` within the corridor along
  /// `bearing_R` (base frame, seen from the array): without `expected_m`, the nearest group; with it,
  /// the group whose range is nearest to `expected_m` [m] provided it is within `gate_m` [m] of it.
  /// nullopt if the corridor holds no such group.
  std::optional<double> sectorRange(const LidarScan& scan, double bearing_R, std::optional<double> expected_m = std::nullopt,
                                    double gate_m = 0.0) const;

 private:
  BeaconOnlyParams p_;
  SensorSuite suite_;
  std::unique_ptr<aoa::Estimator> estimator_;
  aoa::CircularMedianFilter median_;
  std::vector<leash::tracking::AoaBearing> bearings_;
  std::optional<double> bearing_R_;  // latest filtered bearing in R [rad]
  std::optional<double> used_A_;     // latest filtered bearing in A [rad]
  int far_in_a_row_ = 0;             // cycles in a row whose first was farther than candidate_continuity_deg
  TimeNs bearing_t_ns_ = 0;
  std::optional<double> range_m_;    // latest range from the array [m]
  TimeNs range_t_ns_ = 0;            // time of the latest range from a LiDAR group
  Pose2 X_OR_;
  leash::tracking::LeaderEstimate estimate_;
  std::optional<Eigen::Vector2d> last_p_OL_;
  TimeNs last_p_t_ns_ = 0;
  Rng wall_rng_{0, "tracking/beacon_only/lidar_walls"};  // RANSAC pairs: same draws in every run
};

}  // namespace leash::baselines::tracking
