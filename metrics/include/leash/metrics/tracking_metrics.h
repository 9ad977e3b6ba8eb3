#pragma once
/// @file tracking_metrics.h
/// Leader-tracking metrics of one episode, from the tracker's updates and the ground truth at each
/// (issue 9, item 4; tracking.md, metrics.md): identity, wrong locks, position error, track loss,
/// time to lock and EKF consistency. The tracker's per-update runtime is not here: the pipeline times
/// every tracker call and the follow kind reports runtime_tracker_{p50,p95,max}_ms (runtime_metrics.h).
///
/// Definitions (one update = one tracker call, at the tracker's rate; each stands for one update
/// period T = 1 / rate of time):
/// - the person an update is on (personOn): the person nearest to the estimated position, if the
///   estimate has a position and that person is within identity_radius_m (1 m: TrackEval's ground-plane
///   threshold, similarity max(0, 1 - d / 2 m) >= 0.5); nobody otherwise. "Nearer to the leader than to
///   anyone else" and "within 1 m" together: the update is on the leader;
/// - the first lock: the first update in state locked with a position. Every metric but
///   time_to_lock_s counts the updates from the first lock (inclusive) to the end; a tracker that never
///   locks scores leader_id_accuracy 0 and track_loss_rate 1 over all its updates;
/// - leader_id_accuracy: share of the counted updates that are on the leader (an update without a
///   position counts as a miss);
/// - a wrong lock: a maximal stretch of counted updates not on the leader (on someone else, on nobody or
///   without a position) that holds at least wrong_lock_min_s of updates on someone else (T per
///   update); it ends at the next update on the leader, or at the episode's end (then the rest of the
///   episode is its recovery time); wrong_lock_events = their number;
/// - wrong_lock_time_s: T times the counted updates on someone else (in wrong locks or not);
/// - recovery_time_s: mean over the wrong locks of the time from its first update on someone else to
///   the next update on the leader (or to the end: last update + T); absent without a wrong lock;
/// - leader_pos_rmse_m: root mean square of |estimate - true leader| over the counted updates with a
///   position (horizontal, world frame);
/// - track_loss_rate: share of the counted updates not in state locked, or without a position;
/// - time_to_lock_s: time from the first update to the first lock; the whole episode (last update - first
///   update + T) when it never locks;
/// - nees_mean: mean over the counted updates with a position and a positive-definite covariance of
///   e^T P^-1 e, e = (position, velocity) estimate - truth (4 degrees of freedom, chi-square with 4
///   degrees of freedom for a consistent filter; tracking.md gives the bounds); updates whose P is not
///   positive definite (zero: the tracker reports none) are skipped; absent when none is left.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "leash/core/messages.h"

namespace leash::metrics {

/// Thresholds of the tracking metrics.
struct TrackingScoring {
  double update_period_s = 0.1;    ///< T: the tracker's update period (1 / its rate) [s]
  double identity_radius_m = 1.0;  ///< an estimate is on a person within this distance [m]
  double wrong_lock_min_s = 0.5;   ///< a wrong lock holds at least this time on someone else [s]
};

/// One tracker update in the world frame W (the follow kind maps the estimate from O with the truth's
/// X_WO: p_W = X_WO p_O, v_W and the covariance rotated by its yaw).
struct TrackerUpdate {
  TimeNs t_ns = 0;             ///< the time of the estimate
  bool locked = false;         ///< the tracker's state is locked
  bool has_position = false;   ///< p_W, v_W are meaningful
  Eigen::Vector2d p_W = Eigen::Vector2d::Zero();  ///< estimated leader position [m]
  Eigen::Vector2d v_W = Eigen::Vector2d::Zero();  ///< estimated leader velocity [m/s]
  Eigen::Matrix4d P_W = Eigen::Matrix4d::Zero();  ///< covariance of (p_x, p_y, v_x, v_y) in W; zero if none
};

/// The id of the person the estimate at p_W is on (the nearest person of `truth`, if within radius_m),
/// or nullopt. Ties go to the leader, then to the lower id.
std::optional<int> personOn(const Eigen::Vector2d& p_W, const GroundTruth& truth, double radius_m);

/// Accumulates the tracking metrics of one episode. Updates must come in time order.
class TrackingStatistics {
 public:
  /// Throws std::invalid_argument "TrackingStatistics: NAME must be > 0" for a non-positive threshold.
  explicit TrackingStatistics(const TrackingScoring& scoring);
  /// One update and the true state at its time. Updates while the truth has no leader are ignored.
  void addUpdate(const TrackerUpdate& update, const GroundTruth& truth);
  /// The named values (registerTrackingMetrics); a value without data is absent (nothing at all
  /// without an update).
  std::vector<std::pair<std::string, double>> toNamedValues() const;
  /// Every name toNamedValues can emit.
  static std::vector<std::string> names();

 private:
  enum class On { kLeader, kOther, kNobody };
  struct Record {
    TimeNs t_ns;
    bool locked, has_position;
    On on;
    double error_m;               // |estimate - leader| (has_position)
    std::optional<double> nees;   // positive-definite P only
  };
  TrackingScoring s_;
  std::vector<Record> records_;
};

/// The tracks of an episode without ground truth (a recording: nothing says who the leader is), from
/// the tracker's own states, in its odometry frame O. A track is a maximal run of consecutive updates in
/// state locked with a position; ids count from 0 in the order the tracks start. Each update stands for
/// one update period T of time.
/// - track_count: the number of tracks;
/// - track_length_mean_s / track_length_max_s: T times the updates of a track, mean and largest;
/// - track_path_max_m: the largest path length of a track (sum of the distances between its
///   consecutive positions): how far the person it followed walked;
/// - locked_time_rate: share of all updates in state locked with a position.
/// Without an update nothing is emitted; without a track only track_count (0) and locked_time_rate (0).
class TrackSegments {
 public:
  /// Throws std::invalid_argument "TrackSegments: update_period_s must be > 0" otherwise.
  explicit TrackSegments(double update_period_s);
  /// One update, in time order; returns the id of its track, or -1 if it is in none.
  int addUpdate(bool locked, bool has_position, const Eigen::Vector2d& p_O);
  /// The named values (registerTrackingMetrics).
  std::vector<std::pair<std::string, double>> toNamedValues() const;
  /// Every name toNamedValues can emit.
  static std::vector<std::string> names();

 private:
  struct Track {
    std::int64_t updates = 0;
    double path_m = 0.0;
    Eigen::Vector2d last = Eigen::Vector2d::Zero();
  };
  double T_;
  std::int64_t updates_ = 0, locked_ = 0;
  bool in_track_ = false;
  std::vector<Track> tracks_;
};

}  // namespace leash::metrics
