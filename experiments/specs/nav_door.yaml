# A door frame (paper: waverider "avoiding static obstacles, such as benches and door frames"; the
# pipeline is meant for "narrow gaps such as doors"): a wall 5 m ahead with a 0.9 m doorway (0.7 m in
# `narrow`, 8.5 cm beside the 0.53 m wide footprint on each side); the leader walks through it, turns
# slightly and stops 5 m beyond; in `turn_behind_door` it turns left right behind the frame. Every planner is fed the true leader (oracle_leader).
#
# Variants (the same tracker, set-point and seeds): rmp (the paper's planner on its multi-resolution map),
# rmp_flat (the single-resolution query), beacon_only (no avoidance), ompl (the sampling baseline: OMPL
# RRTConnect in SE(2) with FCL footprint checks on the same map and people boxes, pure pursuit).
#
#   leash run experiments/specs/nav_door.yaml --jobs 2
experiment: nav_door
kind: follow
description: >-
  Leader following through a 0.9 m and a 0.7 m doorway, and through the 0.9 m one with a sharp turn behind
  it; RMP, its flat-map ablation, the no-avoidance follower and the OMPL baseline on the same seeds.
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
  doorway:
    description: a 0.9 m doorway in a 15 cm wall, the leader walks through it off its axis and on
    set: {scene_file: scenes/door.yaml}
  narrow:
    description: a 0.7 m gap
    set: {scene_file: scenes/door.yaml, scene_case: narrow}
  turn_behind_door:
    description: >-
      the 0.9 m doorway; the leader walks through it and turns left at once, so the line from the robot to
      the leader cuts the door frame
    set:
      scene_file: scenes/door.yaml
      scene.people.people:
        - {id: 1, behaviour: path, x_m: 2.0, y_m: 0.3, start_s: 1.0,
           waypoints: [{x_m: 4.0, y_m: 0.0, speed_mps: 0.8}, {x_m: 5.6, y_m: 0.0, speed_mps: 0.5},
                       {x_m: 6.0, y_m: 2.5, speed_mps: 0.6}, {x_m: 8.0, y_m: 3.0, speed_mps: 0.8, stop_s: 30.0}]}

pipeline:
  tracker: {type: oracle_leader}
  follow:
    type: paper
    paper: {distance_m: 1.5, angle_deg: 180}
  rates: {tracker_hz: 10, planner_hz: 50}

output:
  write_logs: true
