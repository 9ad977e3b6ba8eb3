# A real crowd: the busiest minute of the UCY "zara01" street (scenes/crowd_ethucy.yaml; about 8
# pedestrians at once, replayed from ../shared/datasets/ethucy/, not shipped with leash) while the leader
# walks 10.5 m along the pavement, stops and turns back. Replayed people do not react to the robot, so
# every contact is the planner's. Every planner is fed the true leader (oracle_leader).
# Without ../shared/datasets this spec does not validate (the replay file is missing).
#
# Variants (the same tracker, set-point and seeds): rmp, rmp_flat, beacon_only, ompl. A variant is three lines
# under `variants:` (name, description, set).
#
#   nice -n 10 leash run experiments/specs/nav_crowd.yaml --jobs 1
experiment: nav_crowd
kind: follow
description: >-
  Leader following along a street among pedestrians replayed from UCY zara01; RMP, its flat-map ablation
  and the no-avoidance follower on the same seeds.
seeds: {start: 1, count: 20}

variants:
  rmp:
    description: the paper's RMP planner on the multi-resolution occupancy map
    set: {pipeline.planner.type: rmp}
  rmp_flat:
    description: the RMP planner with the single-resolution (flat) obstacle query
    set: {pipeline.planner.type: rmp_flat}
  rmp_guard:
    description: the paper's RMP planner with the clearance guard (leash's addition, not in the paper; clearance_guard.h)
    set: {pipeline.planner.type: rmp, pipeline.planner.rmp.guard.enabled: true}
  rmp_flat_guard:
    description: rmp_flat with the clearance guard
    set: {pipeline.planner.type: rmp_flat, pipeline.planner.rmp_flat.guard.enabled: true}
  beacon_only:
    description: the no-avoidance follower (turn to the leader, hold the distance)
    set: {pipeline.planner.type: beacon_only}
  ompl:
    description: the sampling baseline (OMPL RRTConnect in SE(2), FCL checks, pure pursuit) on the same map and people boxes
    set: {pipeline.planner.type: ompl}

cases:
  zara01:
    description: UCY zara01, file time 180-240 s, 30 s of it
    set: {scene_file: scenes/crowd_ethucy.yaml, scene.duration_s: 30}

pipeline:
  tracker: {type: oracle_leader}
  follow:
    type: paper
    paper: {distance_m: 1.5, angle_deg: 180}
  rates: {tracker_hz: 10, planner_hz: 50}

output:
  write_logs: true
