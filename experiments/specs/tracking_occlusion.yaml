# Temporary occlusion of the leader (issue 9): in `crossing` a passer-by keeps crossing between the leader
# and the robot in open space (the cross_between behaviour, every 2.5 s); in `walk_around` the leader
# walks around (behind) the person standing on its left, out of the robot's sight for a moment (the
# paper's leader-selection scene, scenes/leader_selection.yaml). The robot is moved by the oracle follower
# (pipeline.planner oracle_follower, mode trail: 1.5 m behind the TRUE leader along the leader's own path, so
# it passes people where the leader did), so every tracker sees the same robot motion: the tracker must keep or
# regain the leader (recovery_time_s, the paper's "a few seconds"; leader_id_accuracy; wrong_lock_*), and
# leader_pos_rmse_m gives the position error beside it.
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
    description: open space, the leader walks away along x, a passer-by crosses between it and the robot every 2.5 s
    set:
      scene_file: scenes/open_field.yaml
      scene.duration_s: 30
      scene.people.people:
        - {id: 1, behaviour: path, x_m: 3.0, y_m: 0.0, start_s: 2.0,
           waypoints: [{x_m: 20.0, y_m: 0.0, speed_mps: 0.7}]}
        - {id: 2, behaviour: cross_between, x_m: 2.0, y_m: 2.0, start_s: 3.0, period_s: 5.0, span_m: 3.0}
  walk_around:
    description: three people side by side 3 m ahead; the leader walks around (behind) the one on its left
    set:
      scene_file: scenes/leader_selection.yaml
      scene.duration_s: 25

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
