# Tracking in the furnished room with passers-by (issue 9; the paper's "Dynamic Indoor Scenes",
# scenes/indoor_passersby.yaml): ten people, one crossing between the leader and the robot every 6 s, one
# stepping into the robot's way, seven social-force passers-by; the walls give the AoA bearing confident
# wrong directions while bodies block the direct path. The robot is moved by the oracle follower
# (pipeline.planner oracle_follower, mode trail: 1.5 m behind the TRUE leader along the leader's own path, so
# it passes people where the leader did), so every tracker sees the same robot motion: leader_id_accuracy,
# wrong_lock_*, recovery_time_s and leader_pos_rmse_m say how each rides through the bad bearings.
#
# Variants: paper (the paper's fusion tracker), nearest_person (vision + LiDAR, no beacon), no_aoa (the
# paper's tracker without the AoA check after the first lock), paper_candidates (the paper's tracker on
# the candidates estimator's bearing candidates, issue 12), beacon_only (AoA bearing + LiDAR range, no
# identity) and oracle_leader (the truth: the metrics' reference). Adding a tracker is a 3-line variant
# (description, set: {pipeline.tracker.type: NAME}); the planner and the case stay as they are.
experiment: tracking_indoor
kind: follow
description: >-
  The furnished room with ten people (a crosser, a blocker, seven passers-by); the robot follows the true
  leader (oracle_follower), so only the trackers differ.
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
  passersby:
    description: the leader's loop around the table among nine other people

scene_file: scenes/indoor_passersby.yaml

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
