#pragma once
/// @file fusion_tracker.h
/// The paper's leader tracker ("Sensor Fusion", "Leader Tracking"), registered as `paper` (and, with
/// the AoA check off after the first lock, as the `no_aoa` ablation; with the estimator's bearing
/// candidates in the gate and the monitor, as `paper_candidates`: PaperCandidatesTrackerParams).
///
/// Selection: each AoA cycle gives a bearing (an estimator chosen by name, then the circular median
/// filter). While no leader is tracked, every new detection frame is gated against the latest bearing
/// (perception::selectBoxByBearing, 20 deg) and the accepted box becomes a hypothesis in the LiDAR scan
/// nearest to it in time (perception::hypothesisFromBox: frustum, planes removed, first large mass).
/// Two consistent hypotheses (init_min_gap_s to init_max_gap_s apart, no farther apart than
/// init_position_tol_m + init_max_speed_mps * dt, and at least init_min_speed_mps * dt; and, when farther
/// apart than init_position_tol_m, not two bodies: neither the first still standing where it was in the
/// second's scan nor the second already standing there in the first's) start the filter (velocity from
/// the pair). With select_from_scan, the hypotheses are instead the people of each LiDAR scan
/// (perception::extractPlanarPeople; for a planar laser without cameras): a scan's people pair with an
/// earlier scan's people, the nearest consistent one starting the filter.
///
/// Tracking, per LiDAR scan (10 Hz): the filter predicts to the scan's time; the leader's points move
/// with the predicted displacement (they are kept in O, and the scan is placed in O with the odometry
/// pose at its time, so the robot's motion is compensated); the scan is cropped to crop_radius_m around
/// the prediction, large planes removed (the previous scan's planes first, then RANSAC), and each
/// predicted point takes its nearest neighbours within association_radius_m from a KD-tree of the
/// crop; when a camera sees the prediction and a person box contains it, only points inside that box's
/// frustum count; the trim_fraction (40 %) of matched points farthest from the predicted centre are
/// rejected; the rest are the new leader points, their body centre the measurement. Fewer than
/// min_points (occluded), or a measurement outside the NIS gate: prediction only; after coast_stop_after_s
/// on prediction only its velocity decays with time constant coast_velocity_tau_s (cv_filter.h), so the
/// prediction of a leader standing hidden stops instead of walking on.
///
/// Selection waits (beyond the paper's gate) while the chosen box overlaps another person's box
/// (select_wait_overlap) or the bearing is farther than select_margin_deg from it.
///
/// Monitoring: the bearing of the track seen from the array is compared with every AoA bearing; when
/// they differ by more than divergence_deg, or the bearing is nearer to another person's box than to the
/// track's (divergence_nearest_box), for longer than divergence_time_s without a break (counted from a
/// disagreeing bearing that points at another person's box, divergence_needs_person), or the
/// track coasted for max_coast_s, the track is given up (disagreement while the track coasts does not
/// count unless monitor_while_coasting): state kLost at the last known position (the
/// filter's position after its last fused measurement) while
/// selection runs again, kSearching after lost_hold_s without a new lock.
///
/// Switch (beyond the paper): when every bearing of a cycle disagrees and the first (the median) lies
/// within switch_margin_deg of a person box other than the track's and nearer to it than to the track's,
/// in every monitored cycle for switch_time_s, the track is moved to that person without being given up:
/// during that time each detection frame's box the first bearing points at gives a hypothesis (its first
/// mass, not the track's own body), and the newest one with a consistent earlier one (the selection's pair
/// test) re-seeds the filter and the points; the state stays kLocked (stats: switches). Without a
/// consistent pair the old path runs on (given up after divergence_time_s). switch_time_s 0 = off. With
/// switch_clear_path a cycle whose first bearing lies only beside (not inside) the other person's box ends
/// the run when a person blocks the track's line of sight (a box around the track, and LiDAR points in
/// front of it: the beacon's direct path is blocked and the bearing is the multipath's).
///
/// Frames: O (state, points), R (bearings), A (the array), L, C (core/messages.h).

#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "leash/aoa/estimator.h"
#include "leash/aoa/median_filter.h"
#include "leash/core/component_choice.h"
#include "leash/core/params.h"
#include "leash/core/rng.h"
#include "leash/perception/cloud_ops.h"
#include "leash/perception/fusion.h"
#include "leash/perception/planar_people.h"
#include "leash/perception/pose_history.h"
#include "leash/tracking/cv_filter.h"
#include "leash/tracking/leader_tracker.h"
#include "leash/tracking/lidar_walls.h"

namespace leash::tracking {

/// `tracker: {type: paper, paper: {...}}` (and `no_aoa`, the same fields with aoa_after_first_lock off).
struct FusionTrackerParams {
  /// The AoA estimator feeding the gate, chosen by name with its own section.
  ComponentChoice<aoa::Estimator> estimator{"plain_music"};
  int median_window = 3;               ///< circular median filter on the bearing (paper: 3)
  double gate_deg = 20.0;              ///< a box within this of the AoA bearing can be the leader (paper: 20 deg)
  double min_box_score = 0.3;          ///< boxes with a lower detector score are ignored
  double aoa_max_age_s = 1.0;          ///< selection uses a bearing at most this old [s]
  double max_box_scan_dt_s = 0.06;     ///< a box and a scan pair only this close in time [s]
  perception::HypothesisParams selection;  ///< box -> hypothesis in the scan
  double init_min_gap_s = 0.3;         ///< two hypotheses at least this far apart in time start the filter [s]
  double init_max_gap_s = 1.5;         ///< ... and at most this far [s]
  double init_position_tol_m = 0.3;    ///< consistency: |p2 - p1| <= tol + init_max_speed_mps * dt [m]
  double init_max_speed_mps = 2.5;     ///< fastest walking speed the pair may show [m/s]
  double init_occupied_radius_m = 0.1;    ///< a mass point is occupied in the other hypothesis's scan by a point this close [m]
  double init_max_occupied_share = 0.5;   ///< ... a pair with a larger occupied share of either mass is two people
  double accel_psd = 0.5;              ///< white-acceleration density q of the constant-velocity model [m^2/s^3]
  double measurement_std_m = 0.08;     ///< std of the measured centre per axis [m]
  double crop_radius_m = 1.0;          ///< scan points within this x-y distance of the prediction are searched [m]
  perception::PlaneParams planes;      ///< large planes removed from the crop
  double association_radius_m = 0.2;   ///< a predicted point matches scan points within this distance [m]
  int max_neighbours = 64;             ///< nearest scan points taken per predicted point
  int max_query_points = 120;          ///< predicted points queried per scan (an even subsample)
  double trim_fraction = 0.4;          ///< share of matched points farthest from the predicted centre rejected (paper: 0.4)
  int min_points = 8;                  ///< fewer points left: occluded, prediction only
  int max_leader_points = 400;         ///< the leader's point set is subsampled to at most this many
  double surface_to_centre_m = 0.2;   ///< the measured centre is the points' centroid moved this far from the LiDAR [m]
  double nis_gate = 13.8;              ///< a measurement with a larger NIS (2 dof; 13.8 = 99.9 %) is not fused
  bool box_bound = true;               ///< person boxes bound the association when a camera sees the prediction
  double box_margin_px = 4.0;          ///< the bounding box is grown by this on every side [px]
  bool aoa_monitor = true;             ///< compare the AoA bearing with the track's and restart on divergence
  bool aoa_after_first_lock = true;    ///< false (no_aoa): after the first lock, no monitoring and nearest-box re-selection
  double divergence_deg = 20.0;        ///< a bearing farther than this from the track's disagrees (the gate's 20 deg) [deg]
  double divergence_time_s = 3.0;      ///< disagreement without a break for longer than this restarts selection [s]
  bool divergence_needs_person = true;  ///< the count starts only at a bearing within gate_deg of another person's box
  bool divergence_nearest_box = true;   ///< a bearing nearer to another person's box than to the track's disagrees
  double reacquire_after_s = 0.3;      ///< after this long on prediction only, gated boxes may re-seed the points [s]
  double reacquire_max_distance_m = 1.0;  ///< ... with a hypothesis at most this far from the prediction [m]
  double coast_radius_growth_mps = 0.5;   ///< while coasting the association radius grows by this per second [m/s]
  double max_association_radius_m = 0.6;  ///< ... up to this [m]
  double max_coast_s = 6.0;            ///< prediction only for longer than this: the track is lost [s]
  double lost_hold_s = 5.0;            ///< lost without a new lock for this long: searching (no position) [s]
  bool select_without_aoa = false;     ///< with no AoA bearing, select the nearest person instead of waiting
  bool select_from_scan = false;       ///< hypotheses from the people of a planar scan instead of camera boxes
  perception::PlanarPeopleParams scan_people;  ///< how select_from_scan finds people in a scan
  double init_min_speed_mps = 0.0;     ///< two hypotheses start the filter only if they show this speed [m/s]
  double switch_time_s = 0.8;          ///< the first bearing at another person this long moves the track there (0 = off) [s]
  double switch_margin_deg = 6.0;      ///< ... "at another person": within this of that person's box [deg]
  double coast_stop_after_s = 0.5;     ///< coasting this long, the predicted velocity starts to decay [s]
  double coast_velocity_tau_s = 0.5;   ///< ... with this time constant (0 = constant velocity throughout) [s]
  double select_margin_deg = 3.0;      ///< selection takes the gated box only with the bearing this near it [deg]
  bool select_wait_overlap = true;     ///< selection waits while the gated box overlaps another person's box
  bool monitor_while_coasting = false;  ///< false: disagreement while the track coasts does not count
  bool switch_clear_path = true;       ///< a bearing only beside a box counts for the switch only while no person blocks the track
  double blocked_gap_m = 0.75;         ///< ... blocked by scan points at least this much nearer than the track [m]
  double blocked_half_width_m = 0.25;  ///< ... within this of the line from the array to the track [m]
  double blocked_max_height_m = 2.0;   ///< ... at most this high (and above selection.ground_band_m) [m]
  int blocked_min_points = 8;          ///< ... at least this many points

  template <class V>
  void visit(V& v) {
    v.field("estimator", estimator, "the AoA estimator whose bearing gates the boxes and is monitored against the track");
    v.field("median_window", median_window, "circular median filter length on the bearing (paper: 3; 1 = off)",
            params::inRange(1, 99));
    v.field("gate_deg", gate_deg,
            "a person box whose bearing interval comes within this of the AoA bearing can be the leader; the closest "
            "box centre wins (paper: 20 deg) [deg]",
            params::inRange(0, 180));
    v.field("min_box_score", min_box_score, "person boxes with a lower detector score are ignored", params::inRange(0, 1));
    v.field("aoa_max_age_s", aoa_max_age_s, "selection uses only a bearing at most this old [s]",
            params::inHalfOpenRange(0, 100));
    v.field("max_box_scan_dt_s", max_box_scan_dt_s,
            "a detection and a LiDAR scan are paired only if their capture times are this close (the detector's "
            "latency differs from the LiDAR's; at 10 Hz scans are 50 ms from any instant at most) [s]",
            params::inRange(0, 10));
    v.field("selection", selection, "how an accepted box becomes a leader hypothesis in the LiDAR scan");
    v.field("init_min_gap_s", init_min_gap_s,
            "two hypotheses start the filter only if at least this far apart in time (the pair's velocity) [s]",
            params::inHalfOpenRange(0, 100));
    v.field("init_max_gap_s", init_max_gap_s, "... and at most this far apart [s]", params::inHalfOpenRange(0, 100));
    v.field("init_position_tol_m", init_position_tol_m,
            "two hypotheses are consistent if |p2 - p1| <= this + init_max_speed_mps * dt [m]", params::inRange(0, 100));
    v.field("init_max_speed_mps", init_max_speed_mps, "the fastest leader speed two consistent hypotheses may show [m/s]",
            params::inRange(0, 100));
    v.field("init_occupied_radius_m", init_occupied_radius_m,
            "pair check: a point of one hypothesis's mass that is not within this distance of the other mass is occupied "
            "when the other hypothesis's scan has a point above the ground band within this distance of it [m]",
            params::inHalfOpenRange(0, 10));
    v.field("init_max_occupied_share", init_max_occupied_share,
            "pair check: two hypotheses farther apart than init_position_tol_m are one person only if at most this share "
            "of each mass's points is occupied in the other's scan (else the first body still stands where it was, or "
            "the second already stood there: two people, e.g. the leader stepping out beside the person who hid it; "
            "1 = no check)",
            params::inRange(0, 1));
    v.field("accel_psd", accel_psd,
            "constant-velocity model: white-acceleration spectral density q per axis [m^2/s^3]; 0.5 allows turns and "
            "stops of about 1 m/s^2 within a second",
            params::inHalfOpenRange(0, 1000));
    v.field("measurement_std_m", measurement_std_m,
            "std of the measured leader centre per axis [m]: the scatter of the trimmed points' centroid",
            params::inHalfOpenRange(0, 10));
    v.field("crop_radius_m", crop_radius_m,
            "only scan points within this x-y distance of the predicted centre are searched [m] (keeps one update "
            "within 2 ms on a 28,800-point scan)",
            params::inHalfOpenRange(0, 100));
    v.field("planes", planes,
            "large planes (floor, walls) removed from the crop before matching: the previous scan's first, then RANSAC");
    v.field("association_radius_m", association_radius_m,
            "a predicted leader point matches scan points within this distance [m]", params::inHalfOpenRange(0, 10));
    v.field("max_neighbours", max_neighbours,
            "nearest scan points within association_radius_m taken per predicted leader point (KD-tree)",
            params::inRange(1, 10000));
    v.field("max_query_points", max_query_points,
            "the predicted leader points are evenly subsampled to at most this many queries per scan; each query's "
            "neighbourhood covers many scan points, so the matched set still spans the body",
            params::inRange(1, 1000000));
    v.field("trim_fraction", trim_fraction,
            "share of the matched points farthest from the predicted centre that is rejected (paper: 0.4)",
            params::inHalfOpenRange(0, 1));
    v.field("min_points", min_points, "with fewer points left the leader counts as occluded: prediction only",
            params::inRange(1, 100000));
    v.field("max_leader_points", max_leader_points, "the leader's point set is evenly subsampled to at most this many",
            params::inRange(1, 1000000));
    v.field("surface_to_centre_m", surface_to_centre_m,
            "the measured centre is the kept points' x-y centroid moved this far away from the LiDAR, since they lie "
            "on the body's front [m]",
            params::inRange(0, 2));
    v.field("nis_gate", nis_gate,
            "a measurement whose normalised innovation squared exceeds this is not fused (chi-square, 2 dof: 13.8 = "
            "99.9 %)",
            params::inHalfOpenRange(0, 1e9));
    v.field("box_bound", box_bound,
            "when a camera's view contains the prediction and a person box contains its projection, only points in "
            "that box's frustum are matched");
    v.field("box_margin_px", box_margin_px, "the bounding box is grown by this on every side [px]", params::inRange(0, 1000));
    v.field("aoa_monitor", aoa_monitor,
            "compare each AoA bearing with the track's bearing from the array and restart selection on divergence");
    v.field("aoa_after_first_lock", aoa_after_first_lock,
            "false: after the first lock the AoA is not used any more (no monitoring, re-selection takes the "
            "nearest person); the no_aoa ablation");
    v.field("divergence_deg", divergence_deg,
            "an AoA bearing farther than this from the track's bearing (seen from the array) disagrees [deg]; the "
            "gate's 20 deg: a track on a neighbour 1.2 m beside the leader at 3 m (22 deg) disagrees",
            params::inRange(0, 180));
    v.field("divergence_time_s", divergence_time_s,
            "disagreeing bearings without one agreeing for longer than this give the track up [s]; long enough to ride "
            "through the wrong bearings of a blocked direct path",
            params::inRange(0, 1e4));
    v.field("divergence_needs_person", divergence_needs_person,
            "the divergence count starts only at a disagreeing bearing that lies within gate_deg of a person box other "
            "than the track's (in a detection frame within 0.2 s of it): a bearing pointing at nobody is a blocked "
            "direct path or multipath, not evidence that the track is on someone else; once started the count runs "
            "until an agreeing bearing (without cameras every disagreeing bearing counts)");
    v.field("divergence_nearest_box", divergence_nearest_box,
            "a bearing nearer (angle to the box's bearing interval) to another person's box than to the box around the "
            "track disagrees even within divergence_deg (the selection would take that person now; without a box around "
            "the track: a bearing inside another person's box), so a lock on someone standing closer than "
            "divergence_deg to the leader (0.8 m apart at 3.5 m: 13 deg) is given up after divergence_time_s");
    v.field("reacquire_after_s", reacquire_after_s,
            "after this long on prediction only (occluded), a box accepted by the selection (AoA gate) whose hypothesis "
            "lies within nis_gate of the prediction re-seeds the leader's points and is fused [s]",
            params::inRange(0, 1e4));
    v.field("reacquire_max_distance_m", reacquire_max_distance_m,
            "re-acquisition takes a hypothesis only within this distance of the prediction (besides the NIS gate) [m]",
            params::inRange(0, 100));
    v.field("coast_radius_growth_mps", coast_radius_growth_mps,
            "while coasting, the association radius grows by this per second since the last fused measurement [m/s]",
            params::inRange(0, 100));
    v.field("max_association_radius_m", max_association_radius_m,
            "the grown association radius is capped here [m]; must be >= association_radius_m", params::inHalfOpenRange(0, 10));
    v.field("max_coast_s", max_coast_s,
            "after this long on prediction only (occluded) the track is given up; 6 (4 before the coasting model: "
            "with constant velocity a longer coast ran away from the hidden leader) because walk_around's leader "
            "stands 5 s hidden (tracking_occlusion walk_around, paper, seeds 1-10: 4 / 6 s give 0.961 / 0.985; "
            "algorithms/tracking/README.md) [s]",
            params::inHalfOpenRange(0, 1e4));
    v.field("lost_hold_s", lost_hold_s,
            "after a track is given up its last position is reported (state lost) for this long while selection runs "
            "again; then the state is searching [s]",
            params::inRange(0, 1e4));
    v.field("select_without_aoa", select_without_aoa,
            "with no AoA bearing (none yet, or no AoA sensor), select the nearest person's box instead of waiting");
    v.field("select_from_scan", select_from_scan,
            "leader hypotheses come from the people of each LiDAR scan (perception::extractPlanarPeople: a planar "
            "laser without cameras, such as an imported ROS1 LaserScan bag) instead of camera boxes: with the AoA in "
            "use the person within gate_deg of the bearing (seen from the array), else (no AoA sensor, the no_aoa "
            "ablation after its first lock, or select_without_aoa) the nearest; re-acquisition likewise takes the "
            "scan's person with the smallest NIS. Use planes.max_planes 0 with a planar scan (its points all lie in one "
            "plane, which RANSAC would remove as the floor)");
    v.field("scan_people", scan_people, "select_from_scan: the people extraction of a planar scan");
    v.field("init_min_speed_mps", init_min_speed_mps,
            "two hypotheses start the filter only if they are at least this speed times their time apart apart [m/s]: "
            "a moving person, not a leg-sized static object (0 = any, the paper)",
            params::inRange(0, 100));
    v.field("switch_time_s", switch_time_s,
            "beyond the paper: when in every monitored AoA cycle for this long no bearing agrees with the track and the "
            "first (median) bearing lies within switch_margin_deg of another person's box and nearer to it than to the "
            "track's box, the track moves to that person directly (re-seeded from a consistent pair of that box's "
            "hypotheses, staying locked) instead of being given up after divergence_time_s and re-selected; one cycle "
            "that breaks the condition starts the time again. 0 = off (the paper: give up, wait, re-select); a value "
            ">= divergence_time_s never acts. Part of the monitor: needs cameras and aoa_monitor, and no_aoa never "
            "switches after its first lock; 0.8 from tracking_occlusion and tracking_indoor seeds 1-10 (0.8 / 1 / 1.5 s: "
            "walk_around 0.83 / 0.79 / 0.77, indoor 0.69 / 0.65 / 0.63; algorithms/tracking/README.md) [s]",
            params::inRange(0, 1e4));
    v.field("switch_margin_deg", switch_margin_deg,
            "switch_time_s: the first bearing points at another person when its angle to that person's box (bearing "
            "interval; 0 inside) is at most this (and it is nearer to that box than to the track's). 6, not 0: the "
            "beacon is carried in the hand beside the body and the bearing of a leader standing 0.8 m beside the "
            "occluder lay 0.2-5.1 deg outside its box in tracking_occlusion walk_around seeds 12 and 19, so with 0 "
            "every such cycle ended the switch's run; tracking_indoor seeds 1-20: 0.776 against 0.713 with 0 "
            "(algorithms/tracking/README.md) [deg]",
            params::inRange(0, 180));
    v.field("coast_stop_after_s", coast_stop_after_s,
            "coasting model (beyond the paper, which predicts with constant velocity while occluded): after this "
            "long without a fused measurement the prediction's velocity starts to decay (coast_velocity_tau_s), so "
            "the prediction of a leader hidden standing behind someone stops instead of walking on; shorter "
            "occlusions (a passer-by crossing, 0.3-0.8 s) keep constant velocity [s]",
            params::inRange(0, 1e4));
    v.field("coast_velocity_tau_s", coast_velocity_tau_s,
            "coasting model: time constant of the velocity's decay after coast_stop_after_s (integrated "
            "Ornstein-Uhlenbeck velocity with accel_psd as its noise density, exact covariance: cv_filter.h); the "
            "prediction stops about speed x this beyond the constant-velocity part; 0 = constant velocity "
            "throughout (the paper) [s]",
            params::inRange(0, 1e4));
    v.field("select_margin_deg", select_margin_deg,
            "selection (beyond the paper's gate): the box the gate chose becomes a hypothesis only when the bearing "
            "that chose it comes within this of its bearing interval (0: inside the box); otherwise the selection "
            "waits for a later frame; gate_deg or more = the paper's gate alone; 3 from tracking_occlusion, paper, seeds "
            "1-10 (20 / 3 / 0: walk_around 0.960 / 0.985 / 0.985, crossing 0.993 / 0.993 / 0.983, 0 delaying first "
            "locks; algorithms/tracking/README.md) [deg]",
            params::inRange(0, 180));
    v.field("select_wait_overlap", select_wait_overlap,
            "selection (beyond the paper): the box the gate chose becomes a hypothesis only when its columns do not "
            "overlap another person's box in the same frame (one body partly hides the other: the bearing cannot "
            "tell them apart and the first mass may be the occluder); otherwise it waits for a later frame");
    v.field("monitor_while_coasting", monitor_while_coasting,
            "false (beyond the paper): while the track coasts (the latest LiDAR scan it was predicted to gave no fused "
            "measurement) a cycle whose bearings all disagree adds nothing to the divergence time (it holds): the "
            "hidden leader's bearing passes through its occluder and may land near another person's box, and no "
            "measurement contradicts the track then; the switch still runs and max_coast_s still gives a coasting "
            "track up. true: the paper's monitor, every bearing counts (paper, seeds 1-20 / 1-10: tracking_occlusion "
            "walk_around 0.977 with true (measured on 5bf148f), 1.000 with false; tracking_indoor 0.728 / 0.748; "
            "algorithms/tracking/README.md)");
    v.field("switch_clear_path", switch_clear_path,
            "true (beyond the paper): a cycle whose first bearing lies only beside another person's box (within "
            "switch_margin_deg, not inside it) counts for the switch (switch_time_s) only while no person blocks the "
            "track's line of sight: blocked when a person box contains the track's projection and the LiDAR scan "
            "nearest in time has blocked_min_points points above selection.ground_band_m and below "
            "blocked_max_height_m, at least blocked_gap_m nearer to the array than the track and within "
            "blocked_half_width_m of the line from the array to it; a blocked cycle ends the switch's run. A body "
            "between the track and the array blocks the beacon's direct path and the bearing goes where the multipath "
            "goes, near anyone's box: in tracking_occlusion walk_around seeds 9 and 17 the leader, tracked while hidden "
            "behind a bystander, was switched to the other bystander 2.2 m away on such bearings. A bearing inside a box "
            "still counts (the person is there), and so does any bearing for a track no person box contains (a track "
            "run away behind a wall: applying the rule there and to bearings inside boxes cost tracking_indoor seeds "
            "1-5 0.018 and seeds 1-17 0.134). false: every cycle counts (algorithms/tracking/README.md)");
    v.field("blocked_gap_m", blocked_gap_m,
            "switch_clear_path: only scan points at least this much nearer to the array (along the line of sight) than "
            "the track's centre can block it. 0.75, not 0.5: the track's own front surface lies a radius (0.25 m) nearer "
            "than its centre plus the centre's lag behind a walking body, and with 0.5 it blocked switches off wrong "
            "tracks on passers-by (tracking_indoor, paper_candidates, seeds 14 and 16: 0.93 / 0.95 with 0.75 and before "
            "the rule, 0.77 / 0.79 with 0.5); the occluder 0.7 m in front of the leader in tracking_occlusion "
            "walk_around still blocks [m]",
            params::inRange(0, 100));
    v.field("blocked_half_width_m", blocked_half_width_m,
            "switch_clear_path: scan points within this horizontal distance of the line from the array to the track "
            "block it (a person's radius: the beacon is carried beside the body) [m]",
            params::inHalfOpenRange(0, 10));
    v.field("blocked_max_height_m", blocked_max_height_m,
            "switch_clear_path: only scan points at most this high above the ground (z = 0 of O) block the line of sight "
            "(a person's height; a ceiling does not) [m]",
            params::inHalfOpenRange(0, 100));
    v.field("blocked_min_points", blocked_min_points,
            "switch_clear_path: the line of sight is blocked by at least this many scan points (min_points' default: "
            "what the association calls a body)",
            params::inRange(1, 100000));
  }
  /// Field bounds, then init_min_gap_s < init_max_gap_s and association_radius_m <= max_association_radius_m.
  void validate() const;
};

/// The `no_aoa` ablation's Params: the paper tracker's, with aoa_after_first_lock off by default.
struct NoAoaTrackerParams : FusionTrackerParams {
  NoAoaTrackerParams() { aoa_after_first_lock = false; }
};

/// `tracker: {type: paper_candidates, paper_candidates: {...}}` (beyond the paper; issue 12): the paper
/// tracker's fields, the `candidates` estimator by default, and how its bearing candidates are used.
///
/// The bearings of a cycle: the median of the first candidates (as in `paper`), with relative power 1,
/// then candidates 2 .. max_candidates of that same cycle as the estimator gave them (their own raw
/// bearings, unfiltered), those with relative power below min_relative_power dropped. The raw first
/// candidate is not kept beside its median.
///
/// Gate: a box is accepted when its bearing interval comes within gate_deg of ANY of these bearings.
/// Its score is min over those accepting candidates k of
///   |bearing_k - box centre bearing| [deg] + candidate_penalty_deg * (1 - relative_power_k);
/// the accepted box with the smallest score wins (ties: the first). With one candidate this is the
/// paper's gate. Re-acquisition gates its boxes by any of them too.
///
/// Monitor: the track's bearing is compared with the NEAREST of them. A cycle whose first (median)
/// bearing is within divergence_deg agrees and resets the disagreement time, as in `paper`; one where
/// none is within it adds the interval since the previous monitored cycle; one where only a later
/// candidate is within it holds the time (adds nothing), or resets it with later_agreement_resets.
/// The track is given up when the disagreement time exceeds divergence_time_s. Holding, not
/// resetting, because a later candidate lies within 20 deg of a wrong track almost as often as it
/// rescues a right one (tracking_indoor: 19 % against 16 % of the cycles, algorithms/tracking/README.md).
struct PaperCandidatesTrackerParams : FusionTrackerParams {
  PaperCandidatesTrackerParams() { estimator = ComponentChoice<aoa::Estimator>("candidates"); }
  int max_candidates = 2;              ///< candidates of a cycle used, the median first included
  double min_relative_power = 0.2;     ///< weaker candidates (relative to the first) are ignored
  double candidate_penalty_deg = 20.0; ///< the score's penalty per unit of relative power below 1 [deg]
  bool later_agreement_resets = false; ///< a cycle where only a later candidate agrees resets the disagreement
  bool lidar_walls = true;             ///< pass the walls of the latest scan to an estimator that uses a map
  double wall_range_margin_m = 1.0;    ///< with walls and a track: its range +- this is where the beacon can be [m]
  LidarWallParams walls;               ///< how walls are found in the scan

  template <class V>
  void visit(V& v) {
    FusionTrackerParams::visit(v);
    v.field("max_candidates", max_candidates,
            "bearing candidates of each cycle used by the gate and the monitor, the first (median-filtered) one "
            "included; 1 = the paper's tracker; 2 because more let more bystanders through the gate and agree with "
            "wrong tracks (tracking_indoor, algorithms/tracking/README.md)",
            params::inRange(1, aoa::kMaxBearingCandidates));
    v.field("min_relative_power", min_relative_power,
            "candidates after the first whose relative power (the estimator's, first = 1) is below this are ignored",
            params::inRange(0, 1));
    v.field("candidate_penalty_deg", candidate_penalty_deg,
            "a box's score is its angle to a candidate plus this times (1 - the candidate's relative power); the "
            "lowest score wins [deg]: with 20, a box exactly on a candidate of relative power 0.5 ties with one 10 "
            "deg off the first",
            params::inRange(0, 360));
    v.field("later_agreement_resets", later_agreement_resets,
            "monitor: a cycle where only a candidate after the first agrees with the track resets the disagreement "
            "time like an agreeing first (true), or holds it: that cycle's interval does not count, but the time "
            "gathered so far stays (false)");
    v.field("lidar_walls", lidar_walls,
            "find walls in the latest LiDAR scan and pass them to the estimator as its map of reflectors, when the "
            "estimator uses one (candidates; the others ignore walls and none are searched), as beacon_only does");
    v.field("wall_range_margin_m", wall_range_margin_m,
            "lidar_walls: while a track exists, the estimator judges what lies behind a wall for a beacon within "
            "this of the track's range from the array [m]",
            params::inHalfOpenRange(0, 100));
    v.field("walls", walls, "the wall search in the LiDAR scan (lidar_walls)");
  }
  /// The paper tracker's checks, then these fields' bounds (the wall search's checks included). Throws ParamError.
  void validate() const;
};

/// One bearing the candidate gate tests boxes against.
struct GateBearing {
  double bearing_R_rad = 0.0;   ///< direction in frame R, CCW from +x_R [rad]
  double relative_power = 1.0;  ///< the candidate's power relative to the first, in [0, 1]
};

/// The box the candidate gate chose in one detection frame.
struct CandidateBoxChoice {
  std::size_t detection = 0;  ///< index into the frame's detections
  std::size_t candidate = 0;  ///< index into the bearings of the candidate whose score it won with
  double score_rad = 0.0;     ///< its score [rad] (see PaperCandidatesTrackerParams)
};

/// The candidate gate (PaperCandidatesTrackerParams' doc) on the valid person boxes with score >=
/// min_score of `frame` (camera of `suite`): nullopt if the camera is unknown, `bearings` is empty or no
/// box comes within gate_rad of any bearing. penalty_rad is candidate_penalty_deg in radians.
std::optional<CandidateBoxChoice> selectBoxByCandidates(const DetectionFrame& frame, const SensorSuite& suite,
                                                        const std::vector<GateBearing>& bearings, double gate_rad,
                                                        double min_score, double penalty_rad);

/// Counters of what the tracker did, for tests and logs.
struct FusionTrackerStats {
  int hypotheses = 0;      ///< leader hypotheses extracted
  int locks = 0;           ///< filter starts
  int measurements = 0;    ///< scans whose measurement was fused
  int coasted = 0;         ///< scans with prediction only
  int reacquired = 0;      ///< coasting tracks re-seeded from a gated box
  int restarts = 0;        ///< tracks given up (divergence or coasting)
  int divergence_restarts = 0;  ///< of which by AoA divergence
  int later_candidate_selections = 0;  ///< hypotheses whose box won with a candidate after the first
  int later_candidate_agreements = 0;  ///< monitored cycles where only a candidate after the first agreed
  int coasting_disagreements = 0;  ///< monitored cycles whose bearings all disagreed while the track coasted (not counted)
  int switches = 0;        ///< tracks moved to another person without being given up (switch_time_s; also in locks)
  int blocked_switch_cycles = 0;  ///< cycles that would have counted for the switch but a person blocked the track's line of sight
};

/// The tracker. `estimator` may be null only if the suite has no AoA sensor.
class FusionTracker final : public LeaderTracker {
 public:
  /// Throws ParamError for invalid params, std::invalid_argument for a null estimator with an AoA
  /// sensor in the suite.
  FusionTracker(const FusionTrackerParams& params, const SensorSuite& suite, std::unique_ptr<aoa::Estimator> estimator);
  /// `paper_candidates`: the same, with the estimator's bearing candidates in the gate and the monitor.
  FusionTracker(const PaperCandidatesTrackerParams& params, const SensorSuite& suite,
                std::unique_ptr<aoa::Estimator> estimator);
  LeaderEstimate update(const SensorFrame& messages) override;
  const std::vector<AoaBearing>& lastBearings() const override { return bearings_; }

  const FusionTrackerStats& stats() const { return stats_; }  ///< counters since construction
  /// The leader's current point set in O (empty unless locked).
  const perception::Cloud& leaderPoints() const { return points_; }

 private:
  struct ScanEntry {
    TimeNs t_ns;
    Pose3 X_OL;
    std::shared_ptr<const LidarScan> scan;
    mutable std::shared_ptr<perception::Cloud> cloud;  // the scan in O, built on first use
  };
  const perception::Cloud& cloudOf(const ScanEntry& e) const;
  struct CandidateUse {
    int max_candidates = 1;
    double min_relative_power = 0.0;
    double penalty_rad = 0.0;
    bool later_agreement_resets = false;
    bool lidar_walls = false;
    double wall_range_margin_m = 1.0;
    LidarWallParams walls;
  };
  FusionTracker(const FusionTrackerParams& params, const CandidateUse& use, const SensorSuite& suite,
                std::unique_ptr<aoa::Estimator> estimator);
  bool useAoa() const;
  // The hypothesis of `frame`'s boxes: the AoA-gated box closest in bearing while the AoA is in use, else
  // the nearest person; with `reacquire`, of the boxes the gate lets through (all without a bearing), the
  // one with the smallest NIS against the filter's prediction.
  std::optional<perception::LeaderHypothesis> hypothesisOf(const DetectionFrame& frame, bool reacquire);
  // The people of a scan as hypotheses in O (select_from_scan), nearest first; with the AoA in use only
  // those within the gate of a current bearing, nearest in bearing first (none without a bearing unless
  // select_without_aoa or `reacquire`).
  std::vector<perception::LeaderHypothesis> scanHypotheses(const ScanEntry& entry, bool reacquire);
  bool consistentPair(const perception::LeaderHypothesis& a, const perception::LeaderHypothesis& b) const;
  void startTrack(const perception::LeaderHypothesis& first, perception::LeaderHypothesis second);
  void trySelect(const DetectionFrame& frame);
  void trySelectScan(const ScanEntry& entry);
  // True if `second` lies farther than init_position_tol_m from the tentative hypothesis and either the
  // tentative body still stands where it was in `second`'s scan or `second`'s body already stood there
  // in the tentative's scan (init_max_occupied_share): two people, not one who walked.
  bool twoPeople(const perception::LeaderHypothesis& first, const perception::Cloud* first_scan,
                 const perception::LeaderHypothesis& second) const;
  // The buffered scan nearest in time to t_ns within max_box_scan_dt_s, or null.
  const ScanEntry* scanNear(TimeNs t_ns) const;
  // switch_time_s: while the first bearing points at another person, the hypothesis of the box it points
  // at in `frame` (unless it is the track's own body) joins the switch hypotheses.
  void trySwitchFrame(const DetectionFrame& frame);
  // Once the switch is due: re-seeds the track from the newest switch hypothesis and a consistent earlier
  // one; true if it did.
  bool trySwitch();
  void clearSwitch();
  // switch_clear_path: true if the LiDAR scan nearest to t_ns has blocked_min_points points between the
  // array (at its pose at t_ns) and track_O (O), as switch_clear_path's doc says; false without a scan.
  // (The person box around the track is the caller's test.)
  bool lineOfSightBlocked(TimeNs t_ns, const Eigen::Vector2d& track_O) const;
  void tryReacquire(const DetectionFrame& frame);
  // Re-seeds a coasting track from `h` if it lies within reacquire_max_distance_m and the NIS gate.
  void reacquireWith(perception::LeaderHypothesis h);
  void associate(const ScanEntry& scan);
  void monitor(TimeNs t_ns, const std::vector<GateBearing>& bearings_R);
  // The person box of frame `f` whose (margin-grown) columns contain the projection of p_O, nearest
  // centre column first; null when the camera is unknown, the point is behind it or outside its image,
  // or no box contains it. X_OC is set to the camera's pose at the frame's time whenever it is known.
  const Detection2D* boxAround(const DetectionFrame& f, const Eigen::Vector3d& p_O, Pose3& X_OC) const;
  // Where an AoA bearing (R) points among the person boxes of the frames within 0.2 s of it: its angle
  // to the box around the track at track_O (O) and to the nearest other person's box (angleToBox, 0
  // inside; infinite when there is none), and whether another's box lies within gate_deg.
  struct BearingEvidence {
    double own_off_rad = std::numeric_limits<double>::infinity();
    double other_off_rad = std::numeric_limits<double>::infinity();
    bool near_other = false;  // always true without cameras
  };
  BearingEvidence evidenceOf(TimeNs t_ns, double bearing_R, const Eigen::Vector2d& track_O) const;
  void giveUp(TimeNs t_ns, bool divergence);
  // The latest cycle's bearings (first: the median) turned into R at t_ns; empty when there are none or
  // they are older than aoa_max_age_s.
  const std::vector<GateBearing>& bearingsAt(TimeNs t_ns);

  FusionTrackerParams p_;
  SensorSuite suite_;
  std::unique_ptr<aoa::Estimator> estimator_;
  aoa::CircularMedianFilter median_;
  std::vector<AoaBearing> bearings_;
  perception::PoseHistory poses_;
  std::deque<ScanEntry> scans_;
  CandidateUse use_;
  std::vector<GateBearing> bearings_O_;  // latest cycle's bearings (first filtered), in O at its time [rad]
  std::vector<GateBearing> bearings_R_;  // bearingsAt's result
  TimeNs bearing_t_ns_ = 0;
  std::optional<perception::LeaderHypothesis> tentative_;
  std::vector<perception::LeaderHypothesis> scan_candidates_;  // select_from_scan: the earlier scan's people
  TimeNs selected_scan_ns_ = -1;      // select_from_scan: the last scan selection or tracking has seen
  std::shared_ptr<const perception::Cloud> tentative_scan_;  // the tentative hypothesis's scan in O
  ConstantVelocityFilter filter_;
  perception::Cloud points_;
  std::vector<Eigen::Vector4f> last_planes_;
  std::vector<DetectionFrame> recent_boxes_;  // detection frames of the last update, for the box bound
  TimeNs last_measured_ns_ = 0;
  Eigen::Vector2d last_measured_p_ = Eigen::Vector2d::Zero();  // the filter's position after its last measurement
  std::optional<TimeNs> diverging_since_;  // first cycle of the current disagreement
  TimeNs diverged_ns_ = 0;                 // disagreement time since then, held intervals left out
  TimeNs last_monitored_ns_ = 0;           // the previous monitored cycle while disagreeing
  std::optional<TimeNs> switch_since_;     // first cycle of the current run of bearings at another person
  bool switch_due_ = false;                // that run has lasted switch_time_s
  struct SwitchHypothesis {
    perception::LeaderHypothesis h;
    std::shared_ptr<const perception::Cloud> scan;  // its scan in O
  };
  std::vector<SwitchHypothesis> switch_hyps_;  // oldest first, at most init_max_gap_s older than the newest
  bool ever_locked_ = false;
  std::optional<Eigen::Vector2d> lost_p_;
  TimeNs lost_since_ns_ = 0;
  Rng wall_rng_{0, "tracking/paper_candidates/lidar_walls"};  // RANSAC pairs: same draws in every run
  FusionTrackerStats stats_;
  LeaderEstimate estimate_;
};

}  // namespace leash::tracking
