# Tracking in a real crowd (issue 9): pedestrians of an ETH/UCY recording replayed around the leader and
# the robot (scenes/crowd_ethucy.yaml: UCY zara01, its busiest minute, about 8 people at once). The
# recording is the spec field scene.people.replay.path (resolved against this spec's folder; with --set,
# against the current folder), so any ETH/UCY file can be swapped in:
#   leash run experiments/specs/tracking_crowd.yaml \
#     --set scene.people.replay.path=/path/to/biwi_hotel.txt --set scene.people.replay.file.frame_period_s=0.4
# (the file's frame period, time window and placement are the scene.people.replay.file fields; the
# window must lie inside the file). The robot is moved by the oracle follower
# (pipeline.planner oracle_follower, mode trail: 1.5 m behind the TRUE leader along the leader's own path, so
# it passes people where the leader did), so every tracker sees the same robot motion; leader_id_accuracy's
# spread over seeds is the report's headline here. Needs ../shared/datasets (not shipped with leash).
#
# Variants: paper (the paper's fusion tracker), nearest_person (vision + LiDAR, no beacon), no_aoa (the
# paper's tracker without the AoA check after the first lock), paper_candidates (the paper's tracker on
# the candidates estimator's bearing candidates, issue 12), beacon_only (AoA bearing + LiDAR range, no
# identity) and oracle_leader (the truth: the metrics' reference). Adding a tracker is a 3-line variant
# (description, set: {pipeline.tracker.type: NAME}); the planner and the case stay as they are.
experiment: tracking_crowd
kind: follow
description: >-
  The leader walks along a street among pedestrians replayed from an ETH/UCY recording
  (scene.people.replay.path, as shipped UCY zara01); the robot follows the true leader (oracle_follower),
  so only the trackers differ.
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
  replay:
    description: the recording at scene.people.replay.path (as shipped UCY zara01, file time 180-240 s)

scene_file: scenes/crowd_ethucy.yaml
scene:
  people:
    replay:
      path: ../../../shared/datasets/ethucy/crowds_zara01.txt
      file: {frame_period_s: 0.4, time_window_start_s: 180, time_window_end_s: 240}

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
