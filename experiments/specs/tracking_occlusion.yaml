# Temporary occlusion of the leader (issue 9), in the cases a demanding user would try; every other person
# walks a scripted `path`, so the contacts happen as written, and `vary` (sim::PersonVariationParams) gives
# each seed its own geometry and timing around it (up to commit 2699c57 every seed saw one fixed contact):
# - `crossing`: the leader walks away along x at 0.7 m/s; a passer-by zigzags across its path between the
#   leader and the robot five times, every 4 s, and leaves to the right, keeping pace with the leader in x so
#   that it stays in the 0.8 m between the leader's back and the robot's front (the oracle trails 1.5 m).
#   Per seed its start time moves by up to +-0.15 s and each zigzag corner by up to +-0.08 m per axis, so
#   each crossing happens 0.47-0.83 m behind the leader's centre (nominal 0.65: bodies 0.15 m apart; from
#   touching to 0.33 m apart) at its own angle; before, every crossing of every seed was 0.6 m behind;
# - `walk_beside`: a passer-by joins the leader from the left and walks beside it for 5 s, 0.3 m behind and
#   0.5 m to its left (bodies 0.08 m apart), then leaves forward-left: a tracker that slid onto it leaves
#   with it (no variation);
# - `walk_around`: the paper's three people side by side 3 m ahead (scenes/leader_selection.yaml), each
#   standing within +-0.1 m per axis of its place per seed; the leader walks around the one on its left,
#   waits right behind it (on the robot's line of sight to it: fully hidden, the beacon's direct path
#   blocked) for 2-8 s per seed (nominal 5; before, 5 s in every seed), steps out on its far side and stands
#   0-6 s (nominal 3) 0.8 m from it at about the same range (12 deg apart from the robot), then walks away;
#   its start moves by up to +-1 s and its corners by up to +-0.05 m. A hide longer than the tracker's
#   coasting (`max_coast_s` 6 s from the last fused scan) cannot be bridged by the prediction: who
#   re-emerges must then be told by something else. The robot trails 3 m here (it stands until the leader
#   has walked 3 m, so it watches the walk-around from where it started).
# The robot is moved by the oracle follower (pipeline.planner oracle_follower, mode trail: trail_distance_m
# behind the TRUE leader along the leader's own path, so it passes people where the leader did), so every
# tracker sees the same robot motion: the tracker must keep or regain the leader (recovery_time_s, the
# paper's "a few seconds"; leader_id_accuracy; wrong_lock_*), and leader_pos_rmse_m gives the position error
# beside it.
#
# Variants: paper (the paper's fusion tracker), nearest_person (vision + LiDAR, no beacon), no_aoa (the
# paper's tracker without the AoA check after the first lock), beacon_only (AoA bearing + LiDAR range, no
# identity) and oracle_leader (the truth: the metrics' reference). Adding a tracker is a 3-line variant
# (description, set: {pipeline.tracker.type: NAME}); the planner and every case stay as they are.
experiment: tracking_occlusion
kind: follow
description: >-
  A passer-by crossing between the leader and the robot, and the leader walking around another person;
  the robot follows the true leader (oracle_follower), so only the trackers differ.
seeds: {start: 1, count: 20}

variants:
  paper:
    description: the paper's fusion tracker (AoA-gated box, LiDAR cluster, EKF, re-selection on persistent disagreement)
    set: {pipeline.tracker.type: paper}
  nearest_person:
    description: the nearest detected person at every update (vision + LiDAR, no beacon, no identity)
    set: {pipeline.tracker.type: nearest_person}
  no_aoa:
    description: the paper's tracker with the AoA check switched off after the first lock (ablation)
    set: {pipeline.tracker.type: no_aoa}
  paper_candidates:
    description: the paper's tracker on the bearing candidates of the candidates estimator (gate on any candidate, weighted by power; monitor on the nearest)
    set: {pipeline.tracker.type: paper_candidates}
  beacon_only:
    description: the beacon-only tracker (plain MUSIC bearing + LiDAR sector range), no identity
    set: {pipeline.tracker.type: beacon_only}
  oracle_leader:
    description: the true leader (reference of the metrics)
    set: {pipeline.tracker.type: oracle_leader}

cases:
  crossing:
    description: >-
      open space, the leader walks away along x at 0.7 m/s; a passer-by zigzags across its path between it
      and the robot every 4 s, five times, keeping pace in x: per seed each crossing 0.47-0.83 m behind the
      leader's centre (bodies touching to 0.33 m apart), at its own angle and time
    set:
      scene_file: scenes/open_field.yaml
      scene.duration_s: 30
      scene.people.people:
        - {id: 1, behaviour: path, x_m: 3.0, y_m: 0.0, start_s: 2.0,
           waypoints: [{x_m: 20.0, y_m: 0.0, speed_mps: 0.7}]}
        - {id: 2, behaviour: path, x_m: 3.72, y_m: 2.0, start_s: 4.0,
           vary: {start_s: 0.15, position_m: 0.05},
           waypoints: [{x_m: 6.52, y_m: -2.0, speed_mps: 1.2207}, {x_m: 9.32, y_m: 2.0, speed_mps: 1.2207},
                       {x_m: 12.12, y_m: -2.0, speed_mps: 1.2207}, {x_m: 14.92, y_m: 2.0, speed_mps: 1.2207},
                       {x_m: 17.72, y_m: -2.0, speed_mps: 1.2207}, {x_m: 18.42, y_m: -4.0, speed_mps: 1.2}]}
  walk_beside:
    description: >-
      open space, the leader walks away along x at 0.7 m/s; a passer-by joins it from the left, walks beside
      it for 5 s (0.3 m behind, 0.5 m to its left: bodies 0.08 m apart) and leaves forward-left
    set:
      scene_file: scenes/open_field.yaml
      scene.duration_s: 25
      scene.people.people:
        - {id: 1, behaviour: path, x_m: 3.0, y_m: 0.0, start_s: 2.0,
           waypoints: [{x_m: 20.0, y_m: 0.0, speed_mps: 0.7}]}
        - {id: 2, behaviour: path, x_m: 5.0, y_m: 2.5, start_s: 5.0,
           waypoints: [{x_m: 6.9, y_m: 0.5, speed_mps: 0.92}, {x_m: 10.4, y_m: 0.5, speed_mps: 0.7},
                       {x_m: 12.7, y_m: 3.65, speed_mps: 1.2}]}
  walk_around:
    description: >-
      the paper's three people 3 m ahead (1 m apart, +-0.1 m per seed); the leader walks around the one on its
      left, waits 2-8 s per seed right behind it (hidden from the robot), steps out on its far side and stands
      there 0-6 s, 0.8 m from it at about the same range, then walks away; the robot trails 3 m behind (it
      stands until the leader has walked 3 m, so it watches the whole walk-around from the start)
    set:
      scene_file: scenes/leader_selection.yaml
      scene.duration_s: 25
      pipeline.planner.oracle_follower.trail_distance_m: 3.0
      scene.people.people:
        - {id: 1, behaviour: path, x_m: 3.0, y_m: 0.0, start_s: 5.0,
           vary: {start_s: 1.0, stop_s: 3.0, position_m: 0.05},
           waypoints: [{x_m: 3.7, y_m: 0.1, speed_mps: 0.7}, {x_m: 3.66, y_m: 1.22, speed_mps: 0.7, stop_s: 5.0},
                       {x_m: 3.7, y_m: 1.8, speed_mps: 0.7}, {x_m: 3.1, y_m: 1.8, speed_mps: 0.7, stop_s: 3.0},
                       {x_m: 8.0, y_m: 1.8, speed_mps: 0.9}]}
        - {id: 2, behaviour: stand, x_m: 3.0, y_m: 1.0, vary: {position_m: 0.1}}
        - {id: 3, behaviour: stand, x_m: 3.0, y_m: -1.0, vary: {position_m: 0.1}}

pipeline:
  follow:
    type: paper
    paper: {distance_m: 1.5, angle_deg: 180}
  planner:
    type: oracle_follower
    oracle_follower: {mode: trail, trail_distance_m: 1.5}
  rates: {tracker_hz: 10, planner_hz: 50}

output:
  write_logs: true
