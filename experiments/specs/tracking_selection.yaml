# Leader selection (issue 9; the paper's Results, "Leader Following", its figure of people side by side):
# two to five people stand in a row 2.5-4 m in front of the robot, 1.0-1.5 m apart; only the leader carries
# the beacon, and in every case a bystander stands nearer to the robot than the leader (so picking the
# nearest person is wrong). At t = 5 s the leader walks straight away. The robot is moved by the oracle follower
# (pipeline.planner oracle_follower, mode trail: 1.5 m behind the TRUE leader along the leader's own path, so
# it passes people where the leader did), so every tracker sees the same robot motion and only the
# identity of its estimate differs: leader_id_accuracy, wrong_lock_events, time_to_lock_s (the paper: the
# right person every time).
#
# Variants: paper (the paper's fusion tracker), nearest_person (vision + LiDAR, no beacon), no_aoa (the
# paper's tracker without the AoA check after the first lock), paper_candidates (the paper's tracker on
# the candidates estimator's bearing candidates, issue 12), beacon_only (AoA bearing + LiDAR range, no
# identity) and oracle_leader (the truth: the metrics' reference). Adding a tracker is a 3-line variant
# (description, set: {pipeline.tracker.type: NAME}); the planner and every case stay as they are.
experiment: tracking_selection
kind: follow
description: >-
  Leader selection among two to five people standing side by side in front of the robot; the leader walks
  away at 5 s; the robot follows the true leader (oracle_follower), so only the trackers differ.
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
  people_2:
    description: the leader 3.3 m ahead, one bystander 1.4 m to its right and nearer to the robot (2.7 m)
    set:
      scene.people.people:
        - {id: 1, behaviour: path, x_m: 3.2, y_m: 0.6, start_s: 5.0,
           waypoints: [{x_m: 9.0, y_m: 0.6, speed_mps: 0.8, stop_s: 20.0}]}
        - {id: 2, behaviour: stand, x_m: 2.6, y_m: -0.7}
  people_3:
    description: the leader in the middle 3 m ahead, bystanders 1.4 m on either side, nearer to the robot (2.9 m)
    set:
      scene.people.people:
        - {id: 1, behaviour: path, x_m: 3.0, y_m: 0.0, start_s: 5.0,
           waypoints: [{x_m: 9.0, y_m: 0.0, speed_mps: 0.8, stop_s: 20.0}]}
        - {id: 2, behaviour: stand, x_m: 2.6, y_m: 1.3}
        - {id: 3, behaviour: stand, x_m: 2.6, y_m: -1.3}
  people_4:
    description: four people 1.1-1.2 m apart, the leader second from the left 3.25 m ahead, one bystander at 2.8 m
    set:
      scene.people.people:
        - {id: 1, behaviour: path, x_m: 3.2, y_m: 0.55, start_s: 5.0,
           waypoints: [{x_m: 9.0, y_m: 0.55, speed_mps: 0.8, stop_s: 20.0}]}
        - {id: 2, behaviour: stand, x_m: 2.7, y_m: 1.65}
        - {id: 3, behaviour: stand, x_m: 2.7, y_m: -0.55}
        - {id: 4, behaviour: stand, x_m: 2.7, y_m: -1.65}
  people_5:
    description: five people 1.1-1.2 m apart, the leader in the middle 3.2 m ahead, the others 3.1-3.6 m away
    set:
      scene.people.people:
        - {id: 1, behaviour: path, x_m: 3.2, y_m: 0.0, start_s: 5.0,
           waypoints: [{x_m: 9.0, y_m: 0.0, speed_mps: 0.8, stop_s: 20.0}]}
        - {id: 2, behaviour: stand, x_m: 2.9, y_m: 1.1}
        - {id: 3, behaviour: stand, x_m: 2.9, y_m: -1.1}
        - {id: 4, behaviour: stand, x_m: 2.7, y_m: 2.3}
        - {id: 5, behaviour: stand, x_m: 2.7, y_m: -2.3}

scene_file: scenes/leader_selection.yaml
scene:
  duration_s: 20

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
