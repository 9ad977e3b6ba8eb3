# Temporary occlusion of the leader (issue 9), in the cases a demanding user would try; every other person
# walks a scripted `path`, so the contacts happen exactly as written:
# - `crossing`: the leader walks away along x at 0.7 m/s; a passer-by zigzags across its path 0.6 m behind it
#   (between the leader and the robot, the two bodies 0.1 m apart: the two point sets touch in the scan)
#   five times, every 4 s, and leaves to the right;
# - `walk_beside`: a passer-by joins the leader from the left and walks beside it for 5 s, 0.3 m behind and
#   0.5 m to its left (bodies 0.08 m apart), then leaves forward-left: a tracker that slid onto it leaves
#   with it;
# - `walk_around`: the paper's three people side by side 3 m ahead (scenes/leader_selection.yaml); the
#   leader walks around the one on its left, waits 5 s right behind it (on the robot's line of sight to it:
#   fully hidden, the beacon's direct path blocked), steps out on its far side and stands 3 s 0.8 m from
#   it at about the same range (12 deg apart from the robot), then walks away. Here the robot trails 3 m
#   (it stands until the leader has walked 3 m, so it watches the walk-around from where it started).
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
      open space, the leader walks away along x at 0.7 m/s; a passer-by zigzags across its path 0.6 m behind
      it (between it and the robot, bodies 0.1 m apart) every 4 s, five times
    set:
      scene_file: scenes/open_field.yaml
      scene.duration_s: 30
      scene.people.people:
        - {id: 1, behaviour: path, x_m: 3.0, y_m: 0.0, start_s: 2.0,
           waypoints: [{x_m: 20.0, y_m: 0.0, speed_mps: 0.7}]}
        - {id: 2, behaviour: path, x_m: 3.8, y_m: 2.0, start_s: 4.0,
           waypoints: [{x_m: 6.6, y_m: -2.0, speed_mps: 1.2207}, {x_m: 9.4, y_m: 2.0, speed_mps: 1.2207},
                       {x_m: 12.2, y_m: -2.0, speed_mps: 1.2207}, {x_m: 15.0, y_m: 2.0, speed_mps: 1.2207},
                       {x_m: 17.8, y_m: -2.0, speed_mps: 1.2207}, {x_m: 18.5, y_m: -4.0, speed_mps: 1.2}]}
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
      the paper's three people 3 m ahead (1 m apart); at 5 s the leader walks around the one on its left, waits
      5 s right behind it (hidden from the robot), steps out on its far side and stands there 3 s, 0.8 m from
      it at about the same range, then walks away; the robot trails 3 m behind (it stands until the leader
      has walked 3 m, so it watches the whole walk-around from the start)
    set:
      scene_file: scenes/leader_selection.yaml
      scene.duration_s: 25
      pipeline.planner.oracle_follower.trail_distance_m: 3.0
      scene.people.people:
        - {id: 1, behaviour: path, x_m: 3.0, y_m: 0.0, start_s: 5.0,
           waypoints: [{x_m: 3.7, y_m: 0.1, speed_mps: 0.7}, {x_m: 3.66, y_m: 1.22, speed_mps: 0.7, stop_s: 5.0},
                       {x_m: 3.7, y_m: 1.8, speed_mps: 0.7}, {x_m: 3.1, y_m: 1.8, speed_mps: 0.7, stop_s: 3.0},
                       {x_m: 8.0, y_m: 1.8, speed_mps: 0.9}]}
        - {id: 2, behaviour: stand, x_m: 3.0, y_m: 1.0}
        - {id: 3, behaviour: stand, x_m: 3.0, y_m: -1.0}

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
