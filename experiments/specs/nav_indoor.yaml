# The paper's "Dynamic Indoor Scenes" as a navigation benchmark: the furnished 12 m x 7 m room of
# scenes/indoor_passersby.yaml (walls, a cabinet, a sofa, a table on 2 cm legs, a pillar), the leader
# walking a loop around the table, one person crossing between leader and robot every 6 s, one stepping
# into the robot's way at t = 15 s, seven social-force passers-by. Every planner is fed the true leader
# (oracle_leader) and plans on its own sensors.
#
# Variants (the same tracker, set-point and seeds): rmp (the paper's planner on its multi-resolution map),
# rmp_flat (the single-resolution query), beacon_only (no avoidance), ompl (the sampling baseline). A
# variant is three lines under `variants:` (name, description, set).
#
#   nice -n 10 leash run experiments/specs/nav_indoor.yaml --jobs 1
experiment: nav_indoor
kind: follow
description: >-
  Leader following around a furnished room with a crosser, a blocker and seven social-force passers-by;
  RMP, its flat-map ablation and the no-avoidance follower on the same seeds.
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
  passersby:
    description: the room's ten people (leader, crosser, blocker, seven passers-by), 40 s
    set: {scene_file: scenes/indoor_passersby.yaml}

pipeline:
  tracker: {type: oracle_leader}
  follow:
    type: paper
    paper: {distance_m: 1.5, angle_deg: 180}
  rates: {tracker_hz: 10, planner_hz: 50}

output:
  write_logs: true
